import math

import numpy as np
import pytest

from rbfnav import Config, Rectangle, World, load_map
from rbfnav.experiments.protocol import Criterion, check, run_to_criterion, summarise
from rbfnav.learning.learner import TDLearner
from rbfnav.policy.evaluation import eval_starts, evaluate


@pytest.fixture
def small_world():
    return World((0.0, 0.0, 5.0, 5.0), (4.0, 2.5), 0.3, [Rectangle((2.4, 1.0), (2.6, 4.0))])


def test_summarise_counts_unreached_runs_as_largest():
    s = summarise([10, 20, None, 30, None])
    assert s["reached_fraction"] == 0.6
    assert s["median"] == 30.0 and s["q1"] == 20.0 and s["q3"] is None
    assert summarise([None, None])["median"] is None
    assert summarise([40])["median"] == 40.0


def test_max_failures_follows_the_success_threshold():
    assert Criterion().max_failures == 5
    assert Criterion(eval_starts=20, success_rate=0.9).max_failures == 2
    assert Criterion(success_rate=1.0).max_failures == 0


def test_run_to_criterion_on_a_tiny_run(small_world):
    crit = Criterion(eval_every=2, eval_starts=12, max_episodes=8)
    r = run_to_criterion(small_world, Config(max_steps=3000), seed=0, criterion=crit)
    assert r.curve and all(c.episodes % 2 == 0 for c in r.curve)
    if r.reached:
        # the reported count is the first evaluation that met the criterion
        first = next(c for c in r.curve if c.met)
        assert r.episodes_to_criterion == first.episodes and r.curve[-1] is first
        assert r.steps_to_criterion == first.steps and first.success_rate >= 0.95
        assert first.path_ratio_median <= 1.25 and first.complete
    else:
        assert r.episodes == 8 and not any(c.met for c in r.curve)
    # the steps are the training episodes' steps
    assert r.steps == r.curve[-1].steps > 0


def test_criterion_is_not_met_by_an_unlearned_policy_and_stops_early(small_world):
    """A policy that fails is judged after max_failures + 1 failures, not all the rollouts."""
    crit = Criterion(eval_starts=40)
    learner = TDLearner(small_world, Config(max_steps=400), seed=0)
    # a value function that rises away from the target: the greedy robot flees it
    c = learner.prbf.centers
    learner.prbf.weights[:] = np.hypot(c[:, 0] - 4.0, c[:, 1] - 2.5)
    starts = eval_starts(small_world, learner.config, 40, 0)
    met, rate, ratio, complete, _ = check(learner, crit, starts)
    assert not met and not complete and rate == 0.0 and ratio is None
    ev = evaluate(
        small_world, learner.prbf, learner.config, starts=starts, max_failures=crit.max_failures
    )
    assert ev.n_starts == crit.max_failures + 1 == 3


def test_impossible_criterion_is_never_reached(small_world):
    crit = Criterion(eval_every=2, eval_starts=6, max_episodes=4, path_ratio_median=0.5)
    r = run_to_criterion(small_world, Config(max_steps=2000), seed=1, criterion=crit)
    assert r.episodes_to_criterion is None and r.steps_to_criterion is None and r.episodes == 4


# --- criterion v2 --------------------------------------------------------------------------


def _evaluation(ratios):
    from rbfnav import Evaluation
    from rbfnav.policy.evaluation import Rollout

    return Evaluation(
        [
            Rollout((0.0, 0.0), r is not None, 10, 1.0, 1.0, math.nan if r is None else r, 0.2)
            for r in ratios
        ],
        [],
    )


def test_v2_counts_failures_in_its_quantiles_and_judges_the_90th_percentile():
    from rbfnav.experiments.protocol import CRITERIA

    v1, v2 = CRITERIA["v1"], CRITERIA["v2"]
    good = _evaluation([1.1] * 96 + [None] * 4)
    assert v1.judge(good).met and v2.judge(good).met
    tail = _evaluation([1.1] * 85 + [1.6] * 11 + [None] * 4)  # 15 % above 1.5
    assert v1.judge(tail).met and not v2.judge(tail).met
    assert v2.judge(tail).path_ratio_p90 == 1.6
    # most rollouts failing: v1's median (over successes) is fine, v2's is infinite
    half = _evaluation([1.0] * 49 + [None] * 51)
    assert v1.judge(half).path_ratio_median == 1.0 and v2.judge(half).path_ratio_median is None
    assert v2.early_stop == (1.5, 10) and v1.early_stop == (v1.path_ratio_median, 50)
    assert v2.starts == "blocked" and v2.optimum == "body" and v2.untrained


def test_an_untrained_policy_that_meets_a_criterion_has_met_it_before_learning():
    """The untrained learner meets v1 on paper-fig3; with the episode-0 evaluation that is
    reported as met before learning, and v2's blocked starts do not let it pass."""
    from dataclasses import replace

    from rbfnav.experiments.protocol import CRITERIA

    world = load_map("paper-fig3")
    v1 = replace(CRITERIA["v1"], untrained=True, max_episodes=10)
    r = run_to_criterion(world, Config(), seed=0, criterion=v1)
    assert r.met_before_learning and r.episodes_to_criterion == 0 and r.episodes == 0
    assert r.untrained.met and r.untrained.success_rate >= 0.95
    v2 = replace(CRITERIA["v2"], max_episodes=10, eval_starts=40)
    r2 = run_to_criterion(world, Config(), seed=0, criterion=v2)
    assert not r2.met_before_learning and not r2.untrained.met
    assert r2.untrained.path_ratio_median is None or r2.untrained.path_ratio_median > 1.2
    assert r2.episodes == 10 and len(r2.curve) == 1


def test_learner_evaluation_judges_a_learner_with_its_own_obstacle_memory(small_world):
    """A greedy-planning learner is judged from what it sensed: the rollouts of
    ``full_evaluation`` given its memory by hand; without the memory it is refused."""
    from rbfnav.config import load_preset
    from rbfnav.errors import ConfigError
    from rbfnav.experiments.protocol import full_evaluation, learner_evaluation

    config = load_preset("fast").replace(greedy_planning="dyna", dyna_every=5)
    learner = TDLearner(small_world, config, seed=0)
    learner.learn(1)
    assert learner.sim.memory.evidence.any()
    crit = Criterion()
    starts = eval_starts(small_world, config, 6, 0, "blocked")
    ev = learner_evaluation(learner, crit, starts, clearance=False)
    by_hand = full_evaluation(
        small_world,
        learner.prbf,
        config,
        crit,
        starts,
        clearance=False,
        memory=learner.sim.memory.evidence,
    )
    assert ev.rollouts == by_hand.rollouts and len(ev.rollouts) == 6
    with pytest.raises(ConfigError, match="needs the robot's obstacle memory"):
        full_evaluation(small_world, learner.prbf, config, crit, starts, clearance=False)


def test_the_lenient_criterion_is_checked_beside_without_changing_the_run():
    from rbfnav import Config, load_map
    from rbfnav.experiments.protocol import CRITERIA, LENIENT, lenient_of, run_to_criterion

    crit = Criterion(eval_every=5, eval_starts=10, max_episodes=20)
    lenient = lenient_of(crit)
    assert (lenient.success_rate, lenient.path_ratio_median, lenient.path_ratio_p90) == (
        LENIENT.success_rate,
        LENIENT.path_ratio_median,
        LENIENT.path_ratio_p90,
    )
    assert lenient.eval_starts == 10 and lenient_of(CRITERIA["v1"]) is None
    from rbfnav.config import load_preset

    world = load_map("paper-fig3")
    for config in (Config(max_steps=1500), load_preset("fast")):
        plain = run_to_criterion(world, config, 1, crit)
        both = run_to_criterion(world, config, 1, crit, lenient=lenient)
        # the shared evaluation gives the same verdicts; a check that ran to the end has the
        # same figures, and only the figures of one that stopped early may differ
        assert [c.met for c in plain.curve] == [c.met for c in both.curve]
        assert [c for c in plain.curve if c.complete] == [c for c in both.curve if c.complete]
        assert plain.episodes_to_criterion == both.episodes_to_criterion
        assert (plain.learner.prbf.weights == both.learner.prbf.weights).all()
        assert plain.episodes_to_lenient is None
    # the fast preset meets v2 here, so the lenient criterion is met by then at the latest
    assert both.episodes_to_criterion is not None and both.episodes_to_lenient is not None
    assert both.episodes_to_lenient <= both.episodes_to_criterion


def test_one_evaluation_judges_both_criteria_as_their_own_checks_do():
    from rbfnav import load_map
    from rbfnav.experiments.protocol import check, criterion_starts, judge_both, lenient_of
    from rbfnav.experiments.readings import load_reading
    from rbfnav.learning.learner import TDLearner

    crit = Criterion(eval_starts=30)
    lenient = lenient_of(crit)
    world = load_map("paper-fig3")
    config = load_reading("paper").config()
    learner = TDLearner(world, config, seed=2)
    starts = criterion_starts(world, config, crit)
    seen = set()
    for _ in range(12):
        c, met_lenient = judge_both(learner, crit, lenient, starts)
        own = check(learner, crit, starts)
        assert (c.met, met_lenient) == (own.met, check(learner, lenient, starts).met)
        if own.complete:
            assert c == own
        seen.add((c.met, met_lenient))
        learner.learn(40)
    # the policies judged include one that meets the lenient criterion but not v2, and one that
    # meets neither, so that both ways the verdicts could part were tried
    assert {(False, True), (False, False)} <= seen
