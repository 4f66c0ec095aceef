"""The paper's own quantities (protocol.py): what each measures, on hand-made data and runs,
and the claims judged by them."""

import math

import numpy as np
import pytest

from rbfnav import Config, load_map
from rbfnav.experiments import protocol
from rbfnav.experiments.claims import judge_claims
from rbfnav.experiments.effects import quantities_of
from rbfnav.experiments.protocol import (
    TRAP,
    TrapTest,
    band_success,
    circling,
    door_values,
    knows_obstacle,
    tail_contacts,
    traps,
)
from rbfnav.learning.learner import TDLearner
from rbfnav.learning.prbf import PRBF
from rbfnav.policy.evaluation import Evaluation, Rollout, evaluate, replay_rollout


def test_knows_the_obstacle_after_the_last_window_above_one_reflex():
    assert knows_obstacle([0] * 30) == 0
    # windows of 10 episodes from episode 8 on hold at most 10 reflexes
    assert knows_obstacle([5] * 10 + [0] * 20) == 8
    # a relapse later counts: the robot knows it only after the last window above
    assert knows_obstacle([0] * 10 + [12] + [0] * 20) == 11
    assert knows_obstacle([0] * 25 + [5] * 5) is None  # the run's last window is above
    assert knows_obstacle([0] * 9) is None  # no full window
    assert knows_obstacle([1] * 20) == 0  # exactly one reflex an episode is <= 1


def _circle(centre, radius, n):
    a = np.linspace(0, 40 * np.pi, n)
    return np.column_stack([centre[0] + radius * np.cos(a), centre[1] + radius * np.sin(a)])


def _rollout(success, contacts):
    return Rollout((0.0, 0.0), success, 0, 1.0, 1.0, 1.0 if success else math.nan, 0.1, contacts)


def test_a_trap_circles_a_local_maximum_of_v_with_few_contacts(monkeypatch):
    world = load_map("paper-fig3")
    config = Config(init="constant", init_scale=0.0)
    prbf = PRBF.for_world(world, config, np.random.default_rng(0))
    bump = prbf.nearest(2.0, 2.0)
    prbf.weights[bump] = 1.0  # a local maximum of V at (2, 2)
    test = TrapTest(tail_steps=500)
    travel = np.column_stack([np.linspace(1.0, 2.0, 300), np.full(300, 2.0)])
    circle = _circle((2.0, 2.0), 0.15, 600)
    trapped = np.vstack([travel, circle])
    assert circling(trapped, test) and not circling(travel, test)
    # an escape of 60 steps (12% of the tail) away and back does not end the circling; 150 do
    out_and_back = np.column_stack([np.linspace(2.0, 3.2, 30), np.full(30, 2.0)])
    escape = np.vstack([travel, circle[:300], out_and_back, out_and_back[::-1], circle[300:]])
    assert circling(escape, test)
    far = np.vstack([travel, circle[:200], np.repeat(out_and_back, 5, axis=0), circle[200:]])
    assert not circling(far, test)
    wide = _circle((2.0, 2.0), 0.8, 600)  # travels round at 0.8 m: not circling one point
    away = _circle((7.0, 8.0), 0.15, 600)  # circles where V is flat: no local maximum
    ev = Evaluation(
        [_rollout(s, c) for s, c in ((True, 0), (False, 0), (False, 3), (False, 0), (False, 1))],
        [travel, trapped, trapped, wide, away],
    )
    # the rollout with 3 contacts: a trap when they came before its tail, not when in it
    monkeypatch.setattr(protocol, "tail_contacts", lambda *a, **k: 2)
    assert traps(ev, prbf, world, config, 0, test) == {
        "rollouts": 5, "failures": 4, "circling": 3, "traps": 1,
    }  # fmt: skip
    monkeypatch.setattr(protocol, "tail_contacts", lambda *a, **k: 0)
    assert traps(ev, prbf, world, config, 0, test)["traps"] == 2
    with pytest.raises(ValueError, match="paths"):
        traps(Evaluation(ev.rollouts, []), prbf, world, config, 0, test)


def test_tail_contacts_are_the_rollouts_contacts_less_those_before_its_tail():
    world = load_map("paper-fig4")
    config = Config(init_scale=1e-5, negative_reward=1e-4, sigma=0.25)
    learner = TDLearner(world, config, seed=0)
    learner.learn(30)
    starts = [(2.0, 6.5), (2.0, 1.5), (1.0, 7.5), (3.0, 2.0)]
    ev = evaluate(world, learner.prbf, config, starts=starts, seed=0)
    checked = 0
    for k, (r, path) in enumerate(zip(ev.rollouts, ev.paths, strict=True)):
        # the rollout replayed in full is the rollout
        full = replay_rollout(world, learner.prbf, config, starts[k], 0, k, math.inf)
        assert full.steps == r.steps and full.reflexes + full.bypasses == r.contacts
        if path.shape[0] > TRAP.tail_steps:
            n = tail_contacts(world, learner.prbf, config, starts[k], 0, k, path, r.contacts)
            assert 0 <= n <= r.contacts
            checked += 1
    assert checked > 0


def test_door_values_read_v_at_doors_and_centres():
    world = load_map("paper-fig4")
    prbf = PRBF.for_world(world, Config(), np.random.default_rng(0))
    rooms = {"A": ((0.7, 4.65), (2.0, 6.35))}
    (door, centre) = door_values(prbf, rooms)["A"]
    assert door == pytest.approx(float(prbf(0.7, 4.65))) and centre == float(prbf(2.0, 6.35))


def test_band_success_counts_the_window_of_episodes_by_path_third():
    starts = [(float(k % 3), 0.0) for k in range(600)]  # distances 0, 1, 2 in turn
    wins = [k % 2 == 0 for k in range(600)]
    out = band_success(starts, wins, lambda x, y: x, 3.0)
    # episodes 450..549: 100 episodes, a third of them in each band (distance / 3)
    assert sum(n for _, n in out.values()) == 100
    assert out["near"][1] == 34 and out["middle"][1] == 33 and out["far"][1] == 33
    short = band_success(starts[:120], wins[:120], lambda x, y: x, 3.0)
    assert sum(n for _, n in short.values()) == 100  # the run's last 100 episodes
    assert sum(n for _, n in band_success(starts[:40], wins[:40], lambda x, y: x, 3).values()) == 40


def test_the_learning_robots_rollouts_learn_from_the_same_weights_and_change_none():
    world = load_map("paper-fig3")
    config = Config(init_scale=0.001)
    learner = TDLearner(world, config, seed=0)
    learner.learn(3)
    before = learner.prbf.weights.copy()
    starts = [(1.5, 5.0), (1.5, 5.0), (2.0, 2.0)]
    a = evaluate(world, learner.prbf, config, starts=starts, seed=3, learning=True)
    b = evaluate(world, learner.prbf, config, starts=starts, seed=3, learning=True)
    frozen = evaluate(world, learner.prbf, config, starts=starts, seed=3)
    assert np.array_equal(learner.prbf.weights, before)
    assert [r.steps for r in a.rollouts] == [r.steps for r in b.rollouts]
    # each rollout starts from the given weights, whatever the one before it learnt: rollout 1
    # (the same start as rollout 0) is the same after a different rollout 0
    other = evaluate(world, learner.prbf, config, starts=[(2.0, 2.0), (1.5, 5.0)], seed=3,
                     learning=True)  # fmt: skip
    assert other.rollouts[1].steps == a.rollouts[1].steps
    assert np.array_equal(other.paths[1], a.paths[1])
    assert [r.steps for r in a.rollouts] != [r.steps for r in frozen.rollouts]


def _exp(figure, variant, quantities, reading="paper"):
    return {
        "reading": reading,
        "figure": figure,
        "map": "paper-" + figure,
        "variant": variant,
        "median_episodes": None,
        "reached_fraction": 0.0,
        "met_before_learning": 0,
        "final": None,
        "episodes_to_criterion": [None] * len(quantities),
        "final_success_rates": [],
        "quantities": quantities,
    }


def _claim(claims, name):
    return next(c for c in claims if c["claim"] == name)


def test_fig3_is_judged_by_when_the_robot_knows_the_obstacle():
    fast = [_exp("fig3", "basic", [{"knows_obstacle": 60}] * 4),
            _exp("fig3", "negative", [{"knows_obstacle": 5}] * 4)]  # fmt: skip
    claim = _claim(judge_claims(fast, {}, ["paper"]), "fig3")
    assert claim["readings"]["paper"]["quantity"]["holds"] is True
    ratio = claim["readings"]["paper"]["quantity"]["effects"][0]
    assert ratio["value"] == 12.0 and ratio["paper"] == 10.0
    slow = [fast[0], _exp("fig3", "negative", [{"knows_obstacle": 30}] * 4)]
    assert (
        _claim(judge_claims(slow, {}, ["paper"]), "fig3")["readings"]["paper"]["quantity"]["holds"]
        is False
    )
    # neither robot ever meets the obstacle (knows it at 0): no speed-up, not a yes
    zero = [_exp("fig3", v, [{"knows_obstacle": 0}] * 4) for v in ("basic", "negative")]
    judged = _claim(judge_claims(zero, {}, ["paper"]), "fig3")["readings"]["paper"]["quantity"]
    assert judged["holds"] is False and judged["effects"][0]["value"] == 0.0
    # half the seeds of negative never know it: its median is inf, which is no speed-up even
    # over a basic that never knows it either
    half = [_exp("fig3", "basic", [{"knows_obstacle": None}] * 4),
            _exp("fig3", "negative", [{"knows_obstacle": 3}] * 2 + [{"knows_obstacle": None}] * 2)]  # fmt: skip
    judged = _claim(judge_claims(half, {}, ["paper"]), "fig3")["readings"]["paper"]["quantity"]
    assert judged["holds"] is False
    never = [fast[0], _exp("fig3", "negative", [{"knows_obstacle": None}] * 4)]
    assert "verdict_quantity" in _claim(judge_claims(never, {}, ["paper"]), "fig3")
    assert (
        _claim(judge_claims(never, {}, ["paper"]), "fig3")["readings"]["paper"]["quantity"]["holds"]
        is False
    )


def _fig4(rate, failures, doors=(1.0, 2.0)):
    return {"traps": {"rollouts": 100, "failures": failures, "circling": rate, "traps": rate},
            "doors": {"A": list(doors), "B": list(doors), "C": list(doors)}}  # fmt: skip


def test_fig4_is_judged_by_the_traps():
    def runs(neg, stuck):
        return [
            _exp("fig4", "basic", [_fig4(5, 30)] * 3),
            _exp("fig4", "negative", [_fig4(neg, 60)] * 3),
            _exp("fig4", "negative+stuck", [_fig4(stuck, 60)] * 3),
        ]

    holds = _claim(judge_claims(runs(40, 35), {}, ["paper"]), "fig4")["readings"]["paper"]
    assert holds["quantity"]["holds"] is True
    # the stuck check clears the traps: the claim's second half fails
    assert not _claim(judge_claims(runs(40, 10), {}, ["paper"]), "fig4")["readings"]["paper"][
        "quantity"
    ]["holds"]
    effects = {e["name"]: e for e in quantities_of("fig4", {(e["figure"], e["variant"]): e
                                                            for e in runs(40, 35)})}  # fmt: skip
    assert effects["trap rate of negative minus basic's"]["value"] == pytest.approx(0.35)
    assert effects["room A's door below its centre, negative"]["value"] == 1.0


def _fig5(success, ratio):
    at = {"success_rate": success, "path_ratio_median": ratio, "path_ratio_p90": None}
    traps_ = {"rollouts": 100, "failures": 0, "circling": 0, "traps": 0}
    return {"traps": traps_, "episodes": 40, "learning": at, "frozen": {**at, "traps": traps_}}


def test_fig5_is_judged_by_the_learning_robot_at_episode_40():
    def runs(ratio):
        return [_exp("fig5", "bypass-random", [_fig5(1.0, None)] * 3),
                _exp("fig5", "bypass-fixed", [_fig5(0.95, ratio)] * 3)]  # fmt: skip

    assert _claim(judge_claims(runs(1.3), {}, ["paper"]), "fig5")["readings"]["paper"]["quantity"][
        "holds"
    ]
    assert not _claim(judge_claims(runs(1.7), {}, ["paper"]), "fig5")["readings"]["paper"][
        "quantity"
    ]["holds"]


def test_fig6_is_judged_by_far_starts_after_about_500_episodes():
    def q(far):
        return {"bands": {"near": [10, 10], "middle": [5, 10], "far": far}}

    def runs(gradual_far, basic_far):
        return [_exp("fig6", "basic", [q(basic_far)] * 3),
                _exp("fig6", "gradual", [q(gradual_far)] * 3)]  # fmt: skip

    assert _claim(judge_claims(runs([8, 10], [0, 10]), {}, ["paper"]), "fig6")["readings"]["paper"][
        "quantity"
    ]["holds"]
    assert not _claim(judge_claims(runs([8, 10], [3, 10]), {}, ["paper"]), "fig6")["readings"][
        "paper"
    ]["quantity"]["holds"]
    # gradual never started far: not a yes
    assert not _claim(judge_claims(runs([0, 0], [0, 10]), {}, ["paper"]), "fig6")["readings"][
        "paper"
    ]["quantity"]["holds"]


def test_summary_markdown_counts_the_traps_over_seeds():
    from rbfnav.experiments.reproduce import _traps_table

    counts = {"rollouts": 100, "failures": 40, "circling": 30, "traps": 20}
    exps = [_exp("fig4", "negative", [_fig4(20, 40), _fig4(10, 20)], reading="small-init")]
    exps[0]["quantities"][1]["traps"] = {**counts, "failures": 20, "circling": 15, "traps": 10}
    exps[0]["quantities"][0]["traps"] = counts
    (row,) = [line for line in _traps_table(exps) if line.startswith("| small-init")]
    assert row == "| small-init | fig4 | negative | end | 200 | 60 | 45 | 30 |"


def test_a_local_maximum_is_judged_by_what_the_robot_can_reach_not_beyond_a_wall():
    from rbfnav import Rectangle, World
    from rbfnav.experiments.protocol import local_maximum

    wall = [Rectangle((3.0, 0.5), (3.1, 5.5))]
    walled = World((0.0, 0.0, 6.0, 6.0), (5.5, 3.0), 0.3, wall)
    open_ = World((0.0, 0.0, 6.0, 6.0), (5.5, 3.0), 0.3, [])
    config = Config(init="constant", init_scale=0.0, sigma=0.25)
    for world, expected in ((walled, True), (open_, False)):
        prbf = PRBF.for_world(world, config, np.random.default_rng(0))
        prbf.weights[prbf.nearest(2.5, 3.0)] = 1.0  # where the robot circles
        prbf.weights[prbf.nearest(3.5, 3.0)] = 2.0  # higher, 1 m on: beyond the wall in one
        points = _circle((2.5, 3.0), 0.1, 200)
        assert local_maximum(prbf, world, 0.1, points) is expected
