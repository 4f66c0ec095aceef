"""Effect sizes with bootstrap intervals: the paper's effects measured, not only judged."""

import json
import math

import numpy as np

from rbfnav.experiments.effects import RESAMPLES, bootstrap, effects_of, format_effect


def _exp(episodes, success=None):
    return {"episodes_to_criterion": episodes, "final_success_rates": success or []}


def test_the_speed_up_is_the_ratio_of_median_episodes():
    exps = {("fig3", "basic"): _exp([500] * 5), ("fig3", "negative"): _exp([50] * 5)}
    (e,) = effects_of("fig3", exps)
    assert e["value"] == 10.0 and e["ci95"] == [10.0, 10.0] and e["paper"] == 10.0
    json.dumps(e, allow_nan=False)  # plain JSON


def test_unreached_runs_count_as_infinite_and_two_infinities_are_undefined():
    exps = {("fig3", "basic"): _exp([None] * 4), ("fig3", "negative"): _exp([40, 60, 50, 55])}
    (e,) = effects_of("fig3", exps)
    assert e["value"] == "inf" and e["ci95"] == ["inf", "inf"]
    exps[("fig3", "negative")] = _exp([None] * 4)
    (e,) = effects_of("fig3", exps)
    assert e["value"] == "undefined" and format_effect(e).startswith("undefined")


def test_the_interval_holds_the_point_and_comes_from_the_seeds():
    rng = np.random.default_rng(1)
    basic = rng.integers(200, 800, 20).astype(float)
    negative = rng.integers(150, 400, 20).astype(float)

    def ratio(a, b):
        return np.median(a, axis=-1) / np.median(b, axis=-1)

    point, lo, hi = bootstrap(ratio, [basic, negative])
    assert lo <= point <= hi and lo < hi
    assert bootstrap(ratio, [basic, negative]) == (point, lo, hi)  # seeded
    assert math.isclose(point, np.median(basic) / np.median(negative))
    assert RESAMPLES >= 1000


def test_the_rooms_gap_and_gradual_against_basic():
    exps = {
        ("fig4", "basic"): _exp([None] * 3, [0.9, 0.8, 1.0]),
        ("fig4", "negative"): _exp([None] * 3, [0.1, 0.2, 0.0]),
        ("fig4", "negative+stuck"): _exp([None] * 3, [0.9, 0.8, 1.0]),
    }
    gap, gap_stuck = effects_of("fig4", exps)
    assert math.isclose(gap["value"], 0.8) and gap_stuck["value"] == 0.0
    g = {
        ("fig6", "basic"): _exp([None, None, None, 900]),
        ("fig6", "gradual"): _exp([400, 500, 600, None]),
    }
    reached, episodes = effects_of("fig6", g)
    assert math.isclose(reached["value"], 0.5) and reached["paper"] == 1.0
    assert episodes["value"] == 550.0 and episodes["paper"] == 500.0
    assert effects_of("fig6", {}) == [] and effects_of("safe", g) == []
