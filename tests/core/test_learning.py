"""The learning-step kernels: the paper's step, the sensed TD step and the lookahead backup."""

import math

import numpy as np
import pytest

from rbfnav import Config, World
from rbfnav.core import learning, policy
from rbfnav.prbf import PRBF
from rbfnav.sim import Simulation


def _sim(world, **changes) -> Simulation:
    c = Config(init="random", **changes)
    return Simulation(world, c, PRBF.for_world(world, c, np.random.default_rng(4)), remember=True)


def _greedy_by_value(sim, x, y, psi):
    """The paper's greedy search, from the value function itself (Python, every candidate)."""
    c, prbf = sim.config, sim.prbf
    best, best_v = psi, None
    for k in range(c.n_candidates):
        a = psi + 2 * math.pi * k / c.n_candidates
        v = float(prbf(x + c.step_length * math.cos(a), y + c.step_length * math.sin(a)))
        if best_v is None or v > best_v + 1e-12 * abs(best_v):
            best, best_v = a, v
    return best


def test_paper_step_updates_the_previous_neuron_by_eq6_then_chooses(empty_world):
    sim = _sim(empty_world)
    prbf, c = sim.prbf, sim.config
    x, y, prev = 2.0, 1.5, prbf.nearest(1.8, 1.5)
    before = prbf.weights.copy()
    v = float(prbf(x, y))
    heading, k = learning.learning_step(x, y, 0.3, True, prev, -0.5, sim.kit)
    expected = (1 - c.eta) * before[prev] + c.eta * (-0.5 + c.gamma * v)  # eq. (6)
    assert prbf.weights[prev] == pytest.approx(expected, rel=1e-14)
    assert np.flatnonzero(prbf.weights != before).tolist() == [prev]
    assert k == prbf.nearest(x, y)
    assert heading == pytest.approx(_greedy_by_value(sim, x, y, 0.3))  # chosen after the update
    # learning off: the same heading, nothing changes
    again = prbf.weights.copy()
    assert learning.learning_step(x, y, 0.3, False, prev, -0.5, sim.kit)[0] == heading
    np.testing.assert_array_equal(prbf.weights, again)


def test_sensed_step_falls_back_to_the_paper_step_when_every_way_is_blocked():
    # a 0.5 m box: from its centre no candidate's way (0.2 m, body grown to 0.2 m) is free
    box = World((0.0, 0.0, 0.5, 0.5), (0.4, 0.4), 0.05)
    ring, paper = _sim(box, candidate_filter="ring"), _sim(box)
    assert ring.parts["step"] == "sensed-td" and paper.parts["step"] == "paper"
    prev = ring.prbf.nearest(0.1, 0.1)
    a = learning.learning_step(0.25, 0.25, 1.0, True, prev, 0.0, ring.kit)
    b = learning.learning_step(0.25, 0.25, 1.0, True, prev, 0.0, paper.kit)
    assert not ring.memory.work.any()  # the ring saw every way blocked
    assert a == b
    np.testing.assert_array_equal(ring.prbf.weights, paper.prbf.weights)


def test_sensed_step_takes_the_best_free_candidate_by_its_backup(wall_world):
    sim = _sim(wall_world, candidate_filter="ring")
    x, y = 4.65, 5.0  # 0.15 m in front of the thin wall at x = 4.9
    heading, _ = learning.learning_step(x, y, 0.0, False, -1, 0.0, sim.kit)
    free = sim.memory.work.copy()
    assert 0 < free.sum() < sim.config.n_candidates
    k = round((heading % (2 * math.pi)) / (2 * math.pi) * sim.config.n_candidates)
    assert free[k % sim.config.n_candidates] == 1
    a, _, found = policy.best_candidate(
        x, y, 0.0, sim.kit.weights, sim.kit.net, sim.prm, free, sim.kit.scratch, policy.SCORE_BACKUP
    )
    assert found and a == heading


def test_lookahead_backs_up_the_best_candidate_into_the_current_state(empty_world):
    sim = _sim(empty_world, update="lookahead", eta=1.0, replay_sweeps=1)
    prbf = sim.prbf
    x, y = 1.0, 2.0
    free = np.ones(sim.config.n_candidates, dtype=np.uint8)
    a, q, _ = policy.best_candidate(
        x, y, 0.7, sim.kit.weights, sim.kit.net, sim.prm, free, sim.kit.scratch, policy.SCORE_BACKUP
    )
    heading, k = learning.learning_step(x, y, 0.7, True, 5, -0.25, sim.kit)
    assert k == -1  # nothing waits for the next step's update
    assert prbf.weights[prbf.nearest(x, y)] == pytest.approx(q - 0.25)  # eta = 1: V <- backup
    assert sim.memory.count[0] == 1 and tuple(sim.memory.xy[0]) == (x, y, 0.7)
    assert heading == a  # chosen before the update
