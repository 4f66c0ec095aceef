"""TangentBug with the ring's range: it reaches the target from blocked starts, with no memory."""

import numpy as np
import pytest

from rbfnav import load_map
from rbfnav.config import load_preset
from rbfnav.experiments.protocol import Criterion, criterion_starts
from rbfnav.planners.tangentbug import TangentBug
from rbfnav.policy.evaluation import drive_planner, evaluate_planner
from rbfnav.sim import Simulation


@pytest.mark.slow
@pytest.mark.parametrize("name", ["paper-fig3", "paper-fig4", "paper-fig6", "depot"])
def test_reaches_the_target_from_blocked_starts_without_touching(name):
    world = load_map(name)
    config = load_preset("fast")
    crit = Criterion(eval_starts=20)
    starts = criterion_starts(world, config, crit)
    ev = evaluate_planner(world, config, TangentBug(world, config), starts, crit.eval_seed)
    assert ev.success_rate == 1.0, [r.start for r in ev.rollouts if not r.success]
    assert ev.contacts_per_rollout == 0.0  # never the reflex: it steers by the ring
    assert min(r.min_clearance for r in ev.rollouts) > 0.0  # the body never touched
    assert all(r.path_ratio >= 1.0 - 1e-9 for r in ev.rollouts)


def test_a_blocked_start_needs_boundary_following_and_nothing_is_remembered():
    world = load_map("paper-fig3")
    config = load_preset("fast")
    start = criterion_starts(world, config, Criterion(eval_starts=5))[0]
    bug = TangentBug(world, config)
    sim = Simulation(world, config)
    first = drive_planner(sim, bug, start, np.random.default_rng(1))
    assert first.success and bug.switches >= 1  # it met the obstacle and went round it
    again = drive_planner(sim, bug, start, np.random.default_rng(1))
    assert np.array_equal(first.path, again.path)  # begin() forgets: the same trip again


def test_the_followed_obstacle_is_the_arc_of_rays_without_a_jump():
    world = load_map("paper-fig3")
    bug = TangentBug(world, load_preset("fast"))
    n = bug.n
    r = np.full(n, bug.reach)
    r[3:8] = [1.0, 0.8, 0.6, 0.7, 0.9]  # one obstacle, nearest at ray 5
    r[8] = 0.9 + 2.5 * bug.step  # a jump: ray 8 meets something farther behind it
    r[20:23] = [0.5, 0.5, 0.5]  # another obstacle, nearer still
    arc = bug._followed(r, r < bug.reach, 2.0 * bug.step)
    assert sorted(arc.tolist()) == [20, 21, 22]  # the arc round the shortest ray, alone
    r[20:23] = bug.reach  # without it: rays 3 to 7, not the one beyond the jump
    arc = bug._followed(r, r < bug.reach, 2.0 * bug.step)
    assert sorted(arc.tolist()) == [3, 4, 5, 6, 7]
