"""V's maximum is at the target (section 3: "function maximum is in the target point"), under
every reading of the paper, at initialisation and after learning.

The grid neurons inside the target disc are never updated (an episode ends there). Scaled down
with the rest of the grid (the paper reading's init_scale of 0.001) they held V at the target
below a ring around it, where failed rollouts then ended: the grid-dip reading keeps that, and
these tests hold that no other reading does.
"""

import numpy as np
import pytest

from rbfnav import TDLearner, load_map
from rbfnav.experiments.readings import load_reading, reading_names
from rbfnav.learning.prbf import PRBF
from rbfnav.maps import builtin_names


def _cells_mostly_in_the_disc(prbf: PRBF, world) -> np.ndarray:
    """Grid neurons whose cell (a spacing square around the centre) lies mostly in the disc,
    by a 21 x 21 sample of each cell."""
    hx, hy = prbf.grid[2], prbf.grid[3]
    tx, ty = world.target
    s = (np.arange(21) + 0.5) / 21 - 0.5
    ox, oy = np.meshgrid(s * hx, s * hy)
    centers = prbf.centers[:-1]
    near = np.hypot(centers[:, 0] - tx, centers[:, 1] - ty) < world.target_radius + hx + hy
    out = np.zeros(len(centers), dtype=bool)
    for k in np.flatnonzero(near):
        cx, cy = centers[k]
        inside = np.hypot(cx + ox - tx, cy + oy - ty) <= world.target_radius
        out[k] = inside.mean() > 0.5
    return out


def _dips(reading: str, map_name: str) -> bool:
    world = load_map(map_name)
    config = load_reading(reading).config()
    prbf = PRBF.for_world(world, config, np.random.default_rng(0))
    mostly = _cells_mostly_in_the_disc(prbf, world)
    return bool((prbf.weights[:-1][mostly] < prbf.weights[-1]).any())


@pytest.mark.parametrize("reading", reading_names())
def test_no_grid_neuron_in_the_target_disc_starts_below_the_target(reading):
    dips = [m for m in builtin_names() if _dips(reading, m)]
    if reading == "grid-dip":
        # the guard sees the dip where the target lies on a grid node
        assert {"paper-fig3", "paper-fig4", "paper-fig5"} <= set(dips)
    else:
        assert dips == []


def _argmax_distance(learner) -> float:
    """How far from the target V's largest value over the free space lies (a 2 cm mesh)."""
    world = learner.world
    xmin, ymin, xmax, ymax = world.bounds
    X, Y = np.meshgrid(np.arange(xmin + 0.01, xmax, 0.02), np.arange(ymin + 0.01, ymax, 0.02))
    V = learner.prbf(X, Y)
    V[world.occupied(X, Y)] = -np.inf
    j, i = np.unravel_index(np.argmax(V), V.shape)
    return float(np.hypot(X[j, i] - world.target[0], Y[j, i] - world.target[1]))


@pytest.mark.slow
def test_v_is_largest_in_the_target_disc_before_and_after_learning_on_paper_fig3():
    world = load_map("paper-fig3")
    learner = TDLearner(world, load_reading("paper").config(), seed=0)
    assert _argmax_distance(learner) <= world.target_radius
    learner.learn(300)
    assert _argmax_distance(learner) <= world.target_radius
    dip = TDLearner(world, load_reading("grid-dip").config(), seed=0)
    dip.learn(300)
    assert _argmax_distance(dip) > world.target_radius  # the dip this reading keeps


@pytest.mark.parametrize("preset", [None, "fast", "fast-online"])
def test_the_correction_leaves_the_defaults_and_the_presets_as_they_were(preset):
    # they start at the obstacle-free world's values at scale 1, r inside the disc already: the
    # rows of docs/beyond.md and docs/peers.md that use them stand unchanged
    from rbfnav import Config
    from rbfnav.config import load_preset

    config = Config() if preset is None else load_preset(preset)
    for name in builtin_names():
        world = load_map(name)
        weights = [
            PRBF.for_world(world, config.replace(disc_init=d), np.random.default_rng(0)).weights
            for d in ("reward", "scaled")
        ]
        assert np.array_equal(weights[0], weights[1]), name
