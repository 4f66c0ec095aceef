"""The compiled kernel against the plain numpy reference: same trajectories, same weights."""

import math

import numpy as np
import pytest

from rbfnav import Config, TDLearner, load_map, reference

TOL = 1e-9

CASES = {
    "basic": ("paper-fig3", {}),
    "negative+stuck": ("paper-fig4", {"negative_reward": 1e-3, "stuck_check": 30}),
    "bypass-random": ("paper-fig5", {"bypass": "random"}),
    "bypass-fixed": ("paper-fig6", {"bypass": "fixed", "bypass_steps": 120}),
    "bypass-stops-learning": ("paper-fig5", {"bypass": "random", "bypass_learning": "stop"}),
    "random-init": ("paper-fig5", {"init": "random"}),
}


@pytest.mark.slow
@pytest.mark.parametrize("case", sorted(CASES))
def test_kernel_matches_reference(case):
    name, extra = CASES[case]
    world = load_map(name)
    config = Config(max_steps=1500, **extra)
    compiled = TDLearner(world, config, seed=3)
    oracle = TDLearner(world, config, seed=3)
    rng_c, rng_r = np.random.default_rng(21), np.random.default_rng(21)
    starts = np.random.default_rng(5)
    for _ in range(4):
        start = compiled.free.sample(starts)
        heading = float(starts.uniform(0, 2 * math.pi))
        got = compiled.sim.episode(start, heading, rng_c, learn=True)
        steps, length, success, path = got.steps, got.path_length, got.success, got.path
        counters = [got.learning_steps, got.reflexes, got.bypasses, got.escapes]
        r_steps, r_length, r_success, r_counters, r_path = reference.run_episode(
            world, oracle.prbf, config, start, heading, rng_r, learn=True
        )
        assert (steps, success) == (r_steps, r_success)
        np.testing.assert_array_equal(counters, r_counters)
        np.testing.assert_allclose(path, r_path, rtol=0, atol=TOL)
        assert length == pytest.approx(r_length, abs=TOL)
        np.testing.assert_allclose(compiled.prbf.weights, oracle.prbf.weights, rtol=0, atol=TOL)
    assert compiled.prbf.weights.tolist() != TDLearner(world, config, seed=3).prbf.weights.tolist()


def test_reference_value_and_cast_agree_with_the_kernel(wall_world):
    from rbfnav.core import sensors

    learner = TDLearner(wall_world, Config(init="random"), seed=0)
    rng = np.random.default_rng(1)
    for x, y in rng.uniform(0.1, 9.9, size=(200, 2)):
        assert reference.value(learner.prbf, x, y) == pytest.approx(learner.prbf(x, y), abs=1e-12)
        psi = rng.uniform(0, 2 * math.pi)
        u = np.array([math.cos(psi), math.sin(psi)])
        if wall_world.clearance(x, y)[0] > 0.1:
            full = sensors.cast_disc(x, y, u[0], u[1], 0.1, wall_world.segments, wall_world.circles)
            assert reference.cast(wall_world, np.array([x, y]), u, 0.1) == pytest.approx(
                full, abs=1e-12
            )
