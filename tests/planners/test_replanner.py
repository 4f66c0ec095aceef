"""The freespace replanner: memory from its own ring, plans in the grown memory, meets v2."""

import math

import numpy as np
import pytest

from rbfnav import Config, load_map
from rbfnav.config import load_preset
from rbfnav.experiments.protocol import Criterion
from rbfnav.maps.starts import FreeSpace
from rbfnav.planners.replanner import Replanner
from rbfnav.policy.evaluation import drive_planner, eval_starts, evaluate_planner
from rbfnav.sim import Simulation


def test_it_remembers_what_its_rays_hit_and_nothing_else():
    world = load_map("paper-fig3")
    p = Replanner(world, Config(ring_range=1.0))
    assert p.sense(2.5, 5.0) == 0 and not p.occupied.any()  # the block is out of range
    assert p.sense(4.0, 5.0) > 0
    ys, xs = np.nonzero(p.occupied)
    cx = p.origin[0] + (xs + 0.5) * p.cell
    cy = p.origin[1] + (ys + 0.5) * p.cell
    # every remembered cell lies on the block's face (x = 4.5), within the ring's range
    assert np.all(np.abs(cx - 4.5) <= p.cell) and np.all(np.abs(cy - 5.0) <= 1.0)


def test_unseen_space_is_free_and_the_plan_goes_round_what_was_seen():
    world = load_map("paper-fig3")
    p = Replanner(world, Config(ring_range=2.5))
    f = p.field()
    j, i = p._cells(np.array([1.5]), np.array([5.0]))
    # nothing seen: the plan is the straight distance to the target disc
    assert math.isclose(f[j[0], i[0]], 8.5 - 1.5 - 0.3, abs_tol=0.15)
    p.sense(4.0, 5.0)
    # the face seen from (4, 5) spans about 2.8 m: the way round it is longer by about 0.8 m
    assert p.field()[j[0], i[0]] > f[j[0], i[0]] + 0.5


def test_an_evaluation_copy_leaves_the_memory_alone():
    world = load_map("paper-fig3")
    p = Replanner(world, Config(ring_range=2.5))
    frozen = p.frozen()
    frozen.sense(4.0, 5.0)
    assert frozen.occupied.any() and not p.occupied.any()
    frozen.begin(1.0, 1.0)
    assert not frozen.occupied.any()


@pytest.mark.slow
def test_a_few_episodes_of_driving_meet_criterion_v2_on_paper_fig3():
    """The peer to beat: with its memory of ten episodes, the replanner meets criterion v2."""
    world = load_map("paper-fig3")
    config = load_preset("fast")
    p = Replanner(world, config)
    sim = Simulation(world, config)
    free = FreeSpace(world, config.robot_radius)
    rng = np.random.default_rng(1)
    for _ in range(10):
        drive_planner(sim, p, free.sample(rng), rng)
    crit = Criterion()
    starts = eval_starts(world, config, crit.eval_starts, crit.eval_seed, crit.starts)
    ev = evaluate_planner(world, config, p.frozen(), starts, keep_paths=False, clearance=False)
    assert crit.judge(ev).met, (ev.success_rate, ev.path_ratio_quantile(0.5), ev.path_ratio_p90)
