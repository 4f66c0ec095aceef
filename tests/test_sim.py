"""The Simulation seam: its calls into the compiled loop."""

import numpy as np

from rbfnav import Config, TDLearner, load_map
from rbfnav.config import load_preset
from rbfnav.core.loop import run_episode
from rbfnav.sim import Simulation, entry_point


def _runs(sim, n=6):
    out = []
    for k in range(n):
        r = sim.episode((1.0 + k, 1.5), 0.3 * k, np.random.default_rng([2, k]), learn=True)
        out.append((r.steps, r.success, r.reflexes, r.path.tobytes()))
    return out, sim.prbf.weights.copy()


def test_episodes_after_the_first_run_through_the_entry_point_with_the_same_bits():
    world = load_map("paper-fig3")
    prbf = TDLearner(world, Config(), seed=0).prbf
    sim = Simulation(world, Config(), prbf.copy())
    runs, weights = _runs(sim)
    kit, entry = sim._entries[run_episode]
    assert kit is sim.kit and entry is not run_episode  # the dispatcher once, then its entry
    # the dispatcher every time: a fresh Simulation per episode, each from the weights before
    plain = prbf.copy()
    again = []
    for k in range(6):
        fresh = Simulation(world, Config(), plain)
        r = fresh.episode((1.0 + k, 1.5), 0.3 * k, np.random.default_rng([2, k]), learn=True)
        again.append((r.steps, r.success, r.reflexes, r.path.tobytes()))
    assert again == runs and np.array_equal(plain.weights, weights)


def test_the_entry_point_is_the_signature_of_the_kits_own_marks():
    world = load_map("paper-fig3")
    paper = TDLearner(world, Config(), seed=0)
    fast = TDLearner(world, load_preset("fast"), seed=0)
    paper.learn(1)
    fast.learn(1)
    a = entry_point(run_episode, paper.sim.kit)
    b = entry_point(run_episode, fast.sim.kit)
    assert a is not None and b is not None and a is not b
    assert a is run_episode.overloads[_signature(paper.sim.kit)].entry_point


def _signature(kit):
    """run_episode's signature for an episode of ``kit``, as its dispatcher types it."""
    args = (0.0, 0.0, 0.0, kit, True, np.random.default_rng(0), np.zeros((2, 2)))
    args += (np.zeros(4, dtype=np.int64), 0.0, np.zeros(26))
    return tuple(run_episode.typeof_pyval(a) for a in args)
