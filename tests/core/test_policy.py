"""The one candidate loop of the greedy search."""

import math

import numpy as np
import pytest

from rbfnav.core import policy
from tests.helpers import beyond


def test_best_candidate_skips_blocked_ways_and_scores_the_target_r(empty_world):
    c, sim = beyond(empty_world)
    prbf, kit, score = sim.prbf, sim.kit, policy.SCORE_BACKUP
    free = np.ones(c.n_candidates, dtype=np.uint8)
    # 0.1 m from the target disc, facing it: the move reaches the target and scores r
    a, q, found = policy.best_candidate(
        4.6, 2.0, 0.0, kit.weights, kit.net, kit.prm, free, kit.scratch, score, kit.ring
    )
    assert found and q == c.reward and math.cos(a) > 0.9
    # far away the best is gamma V(c); blocking it hands the choice to another candidate
    a, q, _ = policy.best_candidate(
        1.0, 2.0, 0.0, kit.weights, kit.net, kit.prm, free, kit.scratch, score, kit.ring
    )
    assert q == pytest.approx(c.gamma * prbf(1.0 + 0.2 * math.cos(a), 2.0 + 0.2 * math.sin(a)))
    free[0] = 0
    a2, _, _ = policy.best_candidate(
        1.0, 2.0, 0.0, kit.weights, kit.net, kit.prm, free, kit.scratch, score, kit.ring
    )
    assert a2 != pytest.approx(a)
    free[:] = 0
    assert not policy.best_candidate(
        1.0, 2.0, 0.0, kit.weights, kit.net, kit.prm, free, kit.scratch, score, kit.ring
    )[2]


# --- the batched search: every candidate's V in one pass over their common block -------------


def _states(world, n, rng):
    xmin, ymin, xmax, ymax = world.bounds
    xs = rng.uniform(xmin - 0.3, xmax + 0.3, n)  # some candidates outside the rectangle
    ys = rng.uniform(ymin - 0.3, ymax + 0.3, n)
    return zip(xs, ys, rng.uniform(-4.0, 4.0, n), strict=True)


def _same_search(sim, rng, n=300):
    """best_candidate with the Simulation's ring and one candidate at a time give the same bits:
    heading, score and whether one was found, for every score, with free masks at random; and
    each batched V is value_into's at that candidate."""
    from rbfnav.core.structs import new_ring
    from rbfnav.core.value import value_into

    kit = sim.kit
    assert kit.ring.ex.shape[0] > 0  # the batched path is the one under test
    alone = new_ring(0, kit.prm.n_candidates)
    weights = kit.weights
    weights[:] = rng.normal(0.0, 1.0, weights.shape[0]) * 10.0 ** rng.uniform(-6, 0)
    radius = kit.prm.speed * kit.prm.learning_interval
    batched_calls = 0
    for x, y, psi in _states(sim.world, n, rng):
        free = (rng.random(kit.prm.n_candidates) < 0.8).astype(np.uint8)
        for score in (policy.SCORE_VALUE, policy.SCORE_BACKUP, policy.SCORE_REWARD):
            args = (x, y, psi, weights, kit.net, kit.prm, free, kit.scratch, score)
            assert policy.best_candidate(*args, kit.ring) == policy.best_candidate(*args, alone)
        if policy.ring_values(x, y, psi, weights, kit.net, kit.prm, free, kit.scratch, kit.ring):
            batched_calls += 1
            for k in np.flatnonzero(free):
                a = psi + 2.0 * math.pi * k / kit.prm.n_candidates
                cx, cy = x + radius * math.cos(a), y + radius * math.sin(a)
                p = kit.prm
                if p.xmin < cx < p.xmax and p.ymin < cy < p.ymax:
                    v = value_into(cx, cy, weights, kit.net, kit.scratch)
                    assert kit.ring.v[k] == v or (np.isnan(v) and np.isnan(kit.ring.v[k]))
    assert batched_calls == n  # the block always fits: ring_block's bound holds


def test_the_batched_search_has_the_bits_of_one_candidate_at_a_time_on_the_papers_grid():
    from rbfnav import Config, TDLearner
    from rbfnav.maps import load_map

    for name in ("paper-fig3", "paper-fig6"):
        sim = TDLearner(load_map(name), Config(), seed=0).sim
        _same_search(sim, np.random.default_rng(1))


def test_the_batched_search_has_the_same_bits_on_a_lazy_network():
    from rbfnav import Config
    from rbfnav.learning.prbf import PRBF
    from rbfnav.maps import load_map
    from rbfnav.sim import Simulation

    world = load_map("depot")
    for config in (Config(), Config(grid_spacing=0.05, sigma=0.05)):  # a block; own windows
        prbf = PRBF.for_world(world, config, np.random.default_rng(0), lazy=True, tile=4)
        prbf.tiles[:] = 1  # every tile set: the whole grid is read
        sim = Simulation(world, config, prbf)
        assert sim.kit.ring.own[0] == (1 if config.grid_spacing < 0.5 else 0)
        _same_search(sim, np.random.default_rng(2))


def test_a_fine_grid_sums_each_candidates_own_window_and_a_forced_block_keeps_the_bits():
    """ring_block: the bench's fine grid (spacing 0.025 m for a 0.2 m step) has no common
    block; its candidates' factors are made side by side and each window summed on its own,
    with the bits of one candidate at a time. A block forced on it is as exact, only slower."""
    from rbfnav import Config, TDLearner
    from rbfnav.core.structs import new_ring
    from rbfnav.maps import load_map

    assert policy.ring_block(7, 0.5, 0.5, 0.2) == 18
    assert policy.ring_block(7, 0.025, 0.025, 0.2) == 0
    config = Config(grid_spacing=0.05, sigma=0.05)
    sim = TDLearner(load_map("paper-fig3"), config, seed=0).sim
    m = sim.kit.net.window
    # 0.2 m is four cells: a block of 24 against 15, so each candidate's own window
    assert sim.kit.ring.own[0] == 1 and sim.kit.ring.ex.shape[0] == 2 * m + 1
    _same_search(sim, np.random.default_rng(4), n=200)
    forced = sim.kit._replace(ring=new_ring(2 * m + 1 + 9, config.n_candidates))
    sim.kit = forced
    _same_search(sim, np.random.default_rng(3), n=100)
    # a block narrower than the candidates' spread: ring_values declines, the search still agrees
    narrow = new_ring(2 * m + 1, config.n_candidates)
    kit = sim.kit
    free = np.ones(config.n_candidates, dtype=np.uint8)
    args = (2.0, 2.0, 0.3, kit.weights, kit.net, kit.prm, free, kit.scratch)
    assert not policy.ring_values(*args, narrow)
    for score in (policy.SCORE_VALUE, policy.SCORE_BACKUP):
        assert policy.best_candidate(*args, score, narrow) == policy.best_candidate(
            *args, score, new_ring(0, config.n_candidates)
        )
