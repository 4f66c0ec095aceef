"""Start sampling keeps the allowed cells as flat indices: the same draws as from their centres."""

import math

import numpy as np
import pytest

from rbfnav import load_map
from rbfnav.maps.starts import START_MARGIN, FreeSpace


def _from_centres(free: FreeSpace, rng: np.random.Generator, radius: float) -> tuple:
    """A draw as it was made from the allowed cells' centres and distances (three arrays)."""
    r = free.world.raster
    xs, ys = r.centres()
    j, i = np.nonzero(free.mask)
    cx, cy = xs[i], ys[j]
    tx, ty = free.world.target
    d = np.hypot(cx - tx, cy - ty)
    idx = np.flatnonzero(d <= radius) if math.isfinite(radius) else None
    if idx is not None and idx.size == 0:
        idx = np.flatnonzero(d <= d.min() + 2 * free.world.raster_resolution())
    while True:
        k = int(rng.integers(cx.size)) if idx is None else int(idx[rng.integers(idx.size)])
        x = cx[k] + (rng.random() - 0.5) * r.hx
        y = cy[k] + (rng.random() - 0.5) * r.hy
        if (x - tx) ** 2 + (y - ty) ** 2 <= free.world.target_radius**2:
            continue
        if free.world.clearance(x, y)[0] >= free.robot_radius + START_MARGIN:
            return float(x), float(y)


@pytest.mark.parametrize("name", ["paper-fig6", "depot"])
@pytest.mark.parametrize("radius", [math.inf, 0.2, 2.0])
def test_the_draws_are_those_made_from_the_cells_centres(name, radius):
    free = FreeSpace(load_map(name), 0.1)
    a, b = np.random.default_rng(5), np.random.default_rng(5)
    for _ in range(20):
        assert free.sample(a, radius) == _from_centres(free, b, radius)
    xs, ys = free.world.raster.centres()
    j, i = np.nonzero(free.mask)
    tx, ty = free.world.target
    assert free.max_distance == float(np.hypot(xs[i] - tx, ys[j] - ty).max())


def test_starts_near_the_target_of_a_large_world_come_from_the_rasters_window(tmp_path):
    from rbfnav.maps import generate

    # thin circles keep the raster at 2 cm: 9 M cells, a large world
    world = load_map(generate.circles_yaml(tmp_path, 60.0, radius=(0.02, 0.05)))
    assert world.large
    free = FreeSpace(world, 0.1)
    free.check()
    near = free._local(8.0)
    cells = near.cells()
    assert "mask" not in free.__dict__  # the whole raster's free space was not made
    tx, ty = world.target
    xs, ys = world.raster.centres()
    whole = np.flatnonzero(free.mask)
    far = np.hypot(xs[whole % xs.size] - tx, ys[whole // xs.size] - ty)
    # no pocket here: the window's cells are the whole free space's within 8 m, in raster order
    assert np.array_equal(cells, whole[far <= 8.0])
    assert near.size == cells.size
    for k in (0, 1, cells.size // 3, cells.size - 1):  # a draw's k-th cell, row by row
        assert near.cell(k) == cells[k]
    rng = np.random.default_rng(3)
    drawing = FreeSpace(world, 0.1)
    for _ in range(20):
        x, y = drawing.sample(rng, 8.0)
        assert math.hypot(x - tx, y - ty) <= 8.0 + world.raster.hx
        assert world.clearance(x, y)[0] >= 0.1 + START_MARGIN
    assert "mask" not in drawing.__dict__  # drawing near the target never made the whole one


def test_a_start_disc_measured_by_path_holds_only_starts_that_near_by_path():
    # paper-fig6 is a serpentine: within 8 m of the target straight lie starts two bands away,
    # far more than 8 m by path; a disc measured by path never draws them
    from rbfnav.policy.evaluation import geodesic

    world = load_map("paper-fig6")
    free = FreeSpace(world, 0.1)
    geo = geodesic(world, 0.1)
    cell = 2 * world.raster_resolution()
    euclid, path = np.random.default_rng(1), np.random.default_rng(1)
    by_path = [geo(*free.sample(path, 8.0, "path")) for _ in range(200)]
    straight = [geo(*free.sample(euclid, 8.0)) for _ in range(200)]
    assert max(by_path) <= 8.0 + cell
    assert max(straight) > 12.0
    assert free.farthest("path") > 2.5 * free.farthest("euclid")


def test_the_growth_of_gradual_episodes_reaches_the_farthest_start_then():
    from rbfnav import Config
    from rbfnav.maps.starts import sampler

    world = load_map("paper-fig6")
    config = Config(gradual_r0=1.0, gradual_metric="path", gradual_episodes=100)
    starts = sampler(world, config)
    far = starts.free.farthest("path")
    assert starts.dr == pytest.approx((far - 1.0) / 100)
    assert starts.radius(0) == 1.0 and math.isfinite(starts.radius(98))
    assert starts.radius(101) == math.inf
    # without gradual_episodes the growth is gradual_dr, as before
    assert sampler(world, config.replace(gradual_episodes=None)).dr == config.gradual_dr
