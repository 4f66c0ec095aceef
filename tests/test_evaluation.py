import math

import numpy as np
import pytest

from rbfnav import Config, Rectangle, TDLearner, World, evaluate
from rbfnav.evaluation import Geodesic, eval_starts


def test_geodesic_in_free_space_is_the_straight_distance(empty_world):
    g = Geodesic(empty_world)
    for x, y in [(1.0, 2.0), (0.5, 0.5), (4.0, 3.5)]:
        expected = math.hypot(x - 5.0, y - 2.0) - 0.3
        assert g(x, y) == pytest.approx(expected, abs=0.02)


def test_geodesic_goes_round_a_wall():
    w = World((0.0, 0.0, 10.0, 10.0), (8.0, 5.0), 0.3, [Rectangle((4.9, 0.0), (5.0, 8.0))])
    g = Geodesic(w)
    # over the wall's top end (4.9..5.0, 8.0): two straight legs
    a = math.hypot(4.9 - 2.0, 8.0 - 5.0)
    b = math.hypot(8.0 - 5.0, 8.0 - 5.0) - 0.3
    assert g(2.0, 5.0) == pytest.approx(a + 0.1 + b, rel=0.01)


def test_same_seed_same_starts_and_results(wall_world):
    c = Config(max_steps=3000)
    assert eval_starts(wall_world, c, 10, 3) == eval_starts(wall_world, c, 10, 3)
    assert eval_starts(wall_world, c, 10, 3) != eval_starts(wall_world, c, 10, 4)
    learner = TDLearner(wall_world, c, seed=0)
    learner.learn(5)
    a = evaluate(wall_world, learner.prbf, c, 12, seed=2)
    b = evaluate(wall_world, learner.prbf, c, 12, seed=2)
    assert a.rollouts == b.rollouts


def test_metrics_and_success_really_end_in_the_target(wall_world):
    c = Config(max_steps=3000)
    learner = TDLearner(wall_world, c, seed=0)
    learner.learn(20)
    before = learner.prbf.weights.copy()
    ev = evaluate(wall_world, learner.prbf, c, 20, seed=0)
    np.testing.assert_array_equal(learner.prbf.weights, before)  # learning is off
    assert ev.n_starts == 20
    for r, p in zip(ev.rollouts, ev.paths, strict=True):
        assert tuple(p[0]) == r.start
        end_in_target = math.hypot(p[-1, 0] - 8.5, p[-1, 1] - 5.0) <= 0.3
        assert r.success == end_in_target
        if r.success:
            # a path can't be shorter than the geodesic (up to the raster's error)
            assert r.path_ratio >= 0.98
            assert r.path_length == pytest.approx(np.hypot(*np.diff(p, axis=0).T).sum())
        else:
            assert math.isnan(r.path_ratio) and r.steps == 3000
        assert r.min_clearance >= c.robot_radius - 1e-7
    s = ev.summary()
    assert set(s) >= {
        "success_rate",
        "path_ratio_median",
        "path_ratio_mean",
        "min_clearance",
        "n_starts",
    }
    assert s["success_rate"] == np.mean([r.success for r in ev.rollouts])
