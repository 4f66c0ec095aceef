"""The peers benchmark on tiny budgets: result shapes, step units, summary arithmetic, cache, bad input."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time

import matplotlib
import numpy as np
import pytest

import rbfnav
from rbfnav import Config, TDLearner, load_map
from rbfnav.cli import main
from rbfnav.experiments import peers
from rbfnav.experiments.protocol import Criterion, criterion_from, criterion_starts
from rbfnav.viz.peers_plot import plot_checkpoints, plot_success
from tests.helpers import benchmark_script

matplotlib.use("Agg")

TINY = peers.PeerSettings(
    criterion=Criterion(eval_every=5, eval_starts=6),
    sb3_eval_every=256,
    progress_bar=False,
    checkpoints=(1, 3),
)


@pytest.fixture(scope="module")
def fig3():
    return load_map("paper-fig3")


def script():
    return benchmark_script("peers")


def assert_well_formed(run: peers.PeerRun, every: int, settings=TINY):
    assert run.curve, "at least one evaluation"
    steps = [p[0] for p in run.curve]
    assert steps == sorted(steps) and steps[-1] <= run.steps
    for point in run.curve[:-1]:
        assert point[0] % every == 0 and not point[4]
    for _, rate, ratio, complete, met in run.curve:
        assert 0.0 <= rate <= 1.0 and (ratio is None or ratio > 0.5)
        assert not met or (complete and rate >= 0.95 and ratio <= 1.2)
    last = run.curve[-1]
    assert (run.success_rate, run.path_ratio_median, run.complete) == tuple(last[1:4])
    if run.reached:  # judged no more once met, trained on to the last checkpoint
        assert last[4] and run.steps_to_criterion == last[0] <= run.steps
        assert run.episodes >= max(settings.checkpoints) or run.steps >= run.budget
        assert run.episodes_to_criterion <= run.episodes
    else:  # SB3 stops at the budget exactly, our learner at the end of the episode that spends it
        assert not last[4] and run.steps >= run.budget and run.episodes_to_criterion is None
        assert run.kind != "sb3" or run.steps == run.budget
    assert run.seconds >= run.eval_seconds > 0 and run.episodes >= 1
    # ten simulation steps per environment step, or more (counted until the criterion)
    assert run.sim_steps >= 9 * (run.steps_to_criterion if run.reached else run.steps)
    # a full evaluation after each checkpoint's episodes that training got to
    episodes = [p[0] for p in run.checkpoints]
    assert episodes == [e for e in settings.checkpoints if e <= run.episodes][: len(episodes)]
    assert all(0.0 <= p[2] <= 1.0 for p in run.checkpoints)
    _, metres, geo = run.first_trip
    assert geo > 0 and metres > 0
    assert run.decision_seconds > 0


@pytest.mark.slow
def test_ppo_tiny_run_is_well_formed_and_repeats_exactly(fig3):
    c = peers.SB3Peer(
        "ppo", "PPO", "rbfnav/Navigation-v0", 600, {"n_steps": 128, "batch_size": 32, "n_epochs": 1}
    )
    a, b = c.run(fig3, 0, TINY), c.run(fig3, 0, TINY)
    assert_well_formed(a, 256)
    assert [p[0] for p in a.curve][:2] == [256, 512]
    assert a.curve == b.curve and a.steps == b.steps and a.episodes == b.episodes
    assert a.checkpoints == b.checkpoints and a.first_trip == b.first_trip


@pytest.mark.parametrize(
    ("algo", "env_id"), [("DQN", "rbfnav/NavigationDiscrete-v0"), ("SAC", "rbfnav/Navigation-v0")]
)
@pytest.mark.slow
def test_dqn_and_sac_tiny_runs(fig3, algo, env_id):
    run = peers.SB3Peer(algo.lower(), algo, env_id, 300, {"learning_starts": 50}).run(fig3, 1, TINY)
    assert_well_formed(run, 256)


@pytest.mark.slow
def test_sac_ring_tiny_run_sees_the_ring_and_is_named_in_the_contenders(fig3):
    ring = peers.ring_view()
    zoo = {**peers.ZOO_SAC_MOUNTAINCAR, "buffer_size": 2_000}  # its policy_kwargs shared
    contender = peers.SB3Peer("sac-ring-zoo", "SAC", "rbfnav/Navigation-v0", 300, zoo, ring)
    spec = json.dumps(contender.spec())
    run = contender.run(fig3, 0, TINY)
    assert_well_formed(run, 256)
    # SB3 writes use_sde into the policy_kwargs it is given: the run must pass a copy, or the
    # contender's spec (the cache key) would change after its first run
    assert json.dumps(contender.spec()) == spec
    assert peers.ZOO_SAC_MOUNTAINCAR["policy_kwargs"] == {
        "log_std_init": -3.67,
        "net_arch": [64, 64],
    }
    names = {c.name: c for c in peers.default_contenders()}
    assert names["sac-ring"].env_kwargs["observation"] == "ring"
    assert names["sac-ring-zoo"].hyperparameters == peers.ZOO_SAC_MOUNTAINCAR


@pytest.mark.parametrize(("name", "budget"), [("paper-fig3", 1500), ("paper-fig5", 300)])
def test_our_learner_counts_learning_steps(name, budget):
    world = load_map(name)
    run = peers.OurLearner("basic", {}, budget=budget).run(world, 3, TINY)
    assert_well_formed(run, 1)
    # the same learner, seed and episodes, without the evaluations in between: the first episode
    # from the criterion's start number 3 (the seed), as for every contender
    learner = TDLearner(world, Config(), seed=3)
    first = criterion_starts(world, Config(), TINY.criterion)[3]
    records = [learner.episode(first)[0], *learner.learn(run.episodes - 1)]
    assert run.first_trip == [
        records[0].success,
        records[0].path_length,
        pytest.approx(run.first_trip[2]),
    ]
    cumulative = np.cumsum([r.learning_steps for r in records])
    assert run.steps == cumulative[-1]
    assert run.sim_steps == sum(r.steps for r in records) > 5 * run.steps
    # the check before training (criterion v2), then one every 5 episodes
    assert run.curve[0][0] == 0
    after = run.curve[1:]
    expected = [int(cumulative[min(5 * (i + 1), run.episodes) - 1]) for i in range(len(after))]
    assert [p[0] for p in after] == expected
    reached = [e for e in (1, 3) if e <= run.episodes]
    assert [p[:2] for p in run.checkpoints] == [[e, int(cumulative[e - 1])] for e in reached]
    if not run.reached:  # training stopped at the episode that spent the budget
        assert (cumulative[:-1] < budget).all() and budget <= cumulative[-1]


def test_untrained_is_the_initial_policy_on_every_start(fig3):
    for crit in (Criterion(eval_starts=8), criterion_from({"name": "v1", "eval_starts": 8})):
        run = peers.Untrained("untrained").run(fig3, 0, peers.PeerSettings(criterion=crit))
        ev = rbfnav.evaluate(
            fig3,
            TDLearner(fig3, Config(), seed=0).prbf,
            Config(),
            n_starts=8,
            start_set=crit.starts,
            optimum=crit.optimum,
        )
        assert run.success_rate == ev.success_rate and run.complete and run.steps == 0
        assert run.reached == crit.judge(ev).met
    # under v1 the untrained learner meets the criterion on these 8 uniform starts, under v2 not
    assert [
        peers.Untrained("u").run(fig3, 0, peers.PeerSettings(criterion=c)).reached
        for c in (criterion_from({"name": "v1", "eval_starts": 8}), Criterion(eval_starts=8))
    ] == [True, False]


def test_evaluator_early_stop_does_not_depend_on_the_chunk(fig3):
    # every rollout is "slow" under v1's median rule
    crit = criterion_from({"name": "v1", "eval_starts": 12, "path_ratio_median": 1.0})
    policy = peers.planner_policy(fig3, "GeodesicDescent")
    results = []

    def outcomes(e):
        return [(r.success, r.path_length, r.decisions) for r in e.rollouts], e.complete

    for chunk in (1, 5, 12):
        ev = peers.EnvEvaluator(fig3, "rbfnav/Navigation-v0", crit, chunk=chunk)
        results.append(outcomes(ev.evaluation(policy)))
    assert results[0] == results[1] == results[2]
    done, complete = results[0]
    assert not complete and len(done) == crit.max_slow + 1 and all(s for s, _, _ in done)
    full, complete = outcomes(ev.evaluation(policy, early_stop=False))
    assert complete and len(full) == 12 and full[: len(done)] == done


def hand_made(contender, kind, seed, steps, budget, map_="m", success=1.0, seconds=10.0):
    reached = steps is not None
    last = steps if reached else budget
    return peers.PeerRun(
        contender,
        kind,
        map_,
        seed,
        budget,
        steps,
        last,
        3,
        seconds,
        1.0,
        success,
        1.1,
        True,
        [[last // 2, 0.5, 1.3, True, False], [last, success, 1.1, True, reached]],
        sim_steps=10 * last,
        metres=last / 2,
        episodes_to_criterion=None if steps is None else 3,
        first_trip=[seed != 1, 12.0, 4.0],
        checkpoints=[[1, 10, 0.25, None, None, 2.0], [3, 30, success, 1.1, 1.4, 1.1]],
        decision_seconds=seconds / max(last, 1),
    )


CONTENDERS = [
    peers.MapBaseline("geodesic", "GeodesicDescent"),
    peers.OurLearner("basic", {}),
    peers.OurLearner("bypass-random", {"bypass": "random"}),
    peers.SB3Peer("dqn", "DQN", "rbfnav/NavigationDiscrete-v0", 300_000),
    peers.SB3Peer("ppo", "PPO", "rbfnav/Navigation-v0", 300_000),
    peers.SB3Peer("sac", "SAC", "rbfnav/Navigation-v0", 100_000),
]


def test_summary_and_ratios_on_hand_made_results(tmp_path):
    table = {
        "basic": ("ours", [1000, 2000, None], 300_000),
        "bypass-random": ("ours", [500, 700, 600], 300_000),
        "ppo": ("sb3", [30_000, 10_000, 20_000], 300_000),
        "sac": ("sb3", [None, None, None], 100_000),
        "dqn": ("sb3", [None, None, 5000], 300_000),
    }
    runs = [hand_made("geodesic", "baseline", 0, 0, 0, seconds=2.0)]
    for name, (kind, steps, budget) in table.items():
        runs += [
            hand_made(name, kind, s, v, budget, seconds=10.0 * (s + 1)) for s, v in enumerate(steps)
        ]
    runs += [
        hand_made("basic", "ours", 0, None, 300_000, map_="n", success=0.5),
        hand_made("ppo", "sb3", 0, 4000, 300_000, map_="n"),
    ]
    s = peers.summarise_peers(runs, CONTENDERS, ["m", "n"], 3)
    rows = {(r["map"], r["contender"]): r for r in s["rows"]}
    assert s["best_ours"] == {"m": "bypass-random", "n": None}
    assert rows["m", "basic"]["median_steps"] == 2000 and rows["m", "basic"]["reached"] == 2
    assert rows["m", "bypass-random"]["median_steps"] == 600
    assert rows["m", "dqn"]["median_steps"] is None and rows["m", "dqn"]["reached"] == 1
    assert rows["m", "ppo"]["median_seconds"] == 20.0
    assert rows["m", "ppo"]["median_train_seconds"] == 19.0
    assert s["ratios"]["m"]["ppo"] == {
        "ours": "bypass-random",
        "ratio": pytest.approx(20_000 / 600),
        "at_least": None,
    }
    assert s["ratios"]["m"]["sac"]["at_least"] == pytest.approx(100_000 / 600)
    assert s["ratios"]["m"]["dqn"]["at_least"] == pytest.approx(300_000 / 600)
    assert s["ratios"]["n"]["ppo"] == {"ours": None, "ratio": None, "at_least": None}
    vs_basic = s["ratios_vs_reference"]
    assert vs_basic["m"]["ppo"]["ratio"] == pytest.approx(10.0)
    assert vs_basic["m"]["dqn"]["at_least"] == pytest.approx(150.0)
    assert vs_basic["n"]["ppo"] == {"ours": "basic", "ratio": None, "at_least": None}
    assert rows["n", "basic"]["final_success"] == 0.5 and ("m", "geodesic") in rows
    # metres to criterion: 5,000 / 10,000 / 15,000 for ppo; first trips 3, inf, 3 -> 3
    assert rows["m", "ppo"]["median_metres"] == 10_000 and rows["m", "ppo"]["first_trip"] == 3.0
    assert rows["m", "ppo"]["median_episodes"] == 3 and rows["m", "sac"]["median_episodes"] is None
    assert rows["m", "ppo"]["checkpoints"]["1"] == {"runs": 3, "success": 0.25, "path_ratio": None}
    assert rows["m", "ppo"]["checkpoints"]["3"]["path_ratio"] == 1.1
    s["checkpoints"] = [1, 3]
    md = peers.summary_markdown(s)
    assert "| ppo | 3 / 3 | 3 | 20,000 | 10,000 | 3.00 | 1.5 | 19 / 20 | 1.00 | 33.3 | 10.0 |" in md
    assert "| sac | 0 / 3 | not reached | not reached in 100,000 |" in md
    assert "| > 167 | > 50.0 |" in md
    # a missing value reads n/a (experiments.report): no ratio for a contender that is not a peer
    assert (
        "| geodesic | met | 0 | 0 (no learning) | 0 | 3.00 | 2,000 | 2.0 | 1.00 | n/a | n/a |" in md
    )
    assert "|  |" not in md
    assert "| ppo | 0.25 | 1.00 | inf | 1.10 |" in md
    assert (
        "*ours* = bypass-random" in md
        and "n/a (ours did not reach) | n/a (basic did not reach) |" in md
    )
    assert all("curve" not in r for r in s["runs"]) and len(s["runs"]) == len(runs)
    plot_success(s, [r.to_dict() for r in runs], tmp_path / "s.png")
    assert (tmp_path / "s.png").stat().st_size > 10_000
    plot_checkpoints(s, tmp_path / "c.png")
    assert (tmp_path / "c.png").stat().st_size > 10_000


def test_only_reuses_cached_results_and_reruns_changed_ones(tmp_path):
    geo = peers.MapBaseline("geodesic", "GeodesicDescent")
    basic = peers.OurLearner("basic", {}, budget=400)
    out = tmp_path / "o"
    first = peers.run_peers(["paper-fig3"], 2, out, [geo, basic], settings=TINY)
    files = sorted(p.name for p in (out / "runs").iterdir())
    assert files == [
        "paper-fig3__basic__seed0.json",
        "paper-fig3__basic__seed1.json",
        "paper-fig3__geodesic__seed0.json",
        "paper-fig3__geodesic__seed1.json",  # the same evaluation, the first trip from start 1
    ]
    geo_file = out / "runs" / "paper-fig3__geodesic__seed0.json"
    stamp = geo_file.stat().st_mtime_ns, geo_file.read_text()
    basic_file = out / "runs" / "paper-fig3__basic__seed0.json"
    basic_before = basic_file.stat().st_mtime_ns
    again = peers.run_peers(
        ["paper-fig3"], 2, out, [geo, basic], only=["basic"], settings=TINY, force=True
    )
    assert (geo_file.stat().st_mtime_ns, geo_file.read_text()) == stamp
    assert basic_file.stat().st_mtime_ns != basic_before
    before = next(r for r in first["runs"] if r["contender"] == "basic" and r["seed"] == 0)
    after = json.loads(basic_file.read_text())
    assert {k: after[k] for k in before if "seconds" not in k} == {  # rerun, same numbers
        k: v for k, v in before.items() if "seconds" not in k
    }
    assert {r["contender"] for r in again["rows"]} == {"geodesic", "basic"}
    # nothing to do: everything is cached, no file is rewritten
    stamp_basic = basic_file.stat().st_mtime_ns
    peers.run_peers(["paper-fig3"], 2, out, [geo, basic], settings=TINY)
    assert basic_file.stat().st_mtime_ns == stamp_basic
    # a changed contender does not match its cache: rerun when selected, left out otherwise
    longer = peers.OurLearner("basic", {}, budget=800)
    left = peers.run_peers(["paper-fig3"], 2, out, [geo, longer], only=["geodesic"], settings=TINY)
    assert {r["contender"] for r in left["rows"]} == {"geodesic"}
    assert basic_file.stat().st_mtime_ns == stamp_basic
    redone = peers.run_peers(["paper-fig3"], 2, out, [geo, longer], settings=TINY)
    assert json.loads(basic_file.read_text())["budget"] == 800
    assert {r["contender"] for r in redone["rows"]} == {"geodesic", "basic"}
    on_disk = json.loads((out / "summary.json").read_text())
    assert on_disk["rows"] == json.loads(json.dumps(redone["rows"]))
    assert "| basic | " in (out / "summary.md").read_text()


def test_a_run_made_before_an_option_existed_still_matches_its_cache(tmp_path):
    """A stored key that lacks a Config field (the option came later) matches with the field at
    its default, and only then."""
    basic = peers.OurLearner("basic", {}, budget=400)
    out = tmp_path / "o"
    peers.run_peers(["paper-fig3"], 1, out, [basic], settings=TINY)
    path = out / "runs" / "paper-fig3__basic__seed0.json"
    data = json.loads(path.read_text())
    del data["key"]["contender"]["config"]["greedy_planning"]  # as written before the option
    path.write_text(json.dumps(data))
    key = peers.runner._key(basic, peers.resolve_maps(["paper-fig3"])[0], 0, TINY)
    assert peers.runner._cached(path, key) is not None
    data["key"]["contender"]["config"]["eta"] = 0.5  # a field that differs: no match
    path.write_text(json.dumps(data))
    assert peers.runner._cached(path, key) is None


def test_ours_spec_adds_a_contender(tmp_path):
    cfg = tmp_path / "fast.yaml"
    cfg.write_text("bypass: random\neta: 0.2\n")
    c = peers.parse_ours(f"fast={cfg}")
    assert c.name == "fast" and c.config == {"bypass": "random", "eta": 0.2}
    assert c.spec()["config"]["eta"] == 0.2 and c.budget == peers.PPO_DQN_BUDGET


def bad_inputs(tmp_path):
    good, bad = tmp_path / "good.yaml", tmp_path / "bad.yaml"
    good.write_text("eta: 0.2\n")
    bad.write_text("etaa: 0.2\n")
    return [
        (["--maps", "no-such-map"], "no-such-map"),
        (["--ours", "fast"], "NAME=CONFIG.yaml"),
        (["--ours", f"fast={tmp_path / 'missing.yaml'}"], "cannot read"),
        (["--ours", f"fast={bad}"], "unknown parameter"),
        (["--ours", f"bad/name={good}"], "bad name"),
        (["--ours", f"basic={good}"], "two contenders are called 'basic'"),
        (["--only", "nobody"], "unknown contender 'nobody'"),
        (["--seeds", "0"], "--seeds"),
    ]


def test_bad_input_is_one_line_and_writes_nothing(tmp_path, capsys):
    out = tmp_path / "out"
    for argv, words in bad_inputs(tmp_path):
        assert main(["peers", *argv, "--out", str(out)]) == 2, argv
        err = capsys.readouterr().err
        assert err.startswith("rbfnav: error:") and words in err, (argv, err)
        assert err.count("\n") == 1 and "Traceback" not in err
        assert not out.exists()
    with pytest.raises(SystemExit) as exit_:  # argparse's own errors
        main(["peers", "--seeds", "many", "--out", str(out)])
    assert exit_.value.code == 2
    err = capsys.readouterr().err
    assert err.startswith("rbfnav peers: error:") and err.count("\n") == 1
    afile = tmp_path / "afile"
    afile.write_text("")
    assert main(["peers", "--out", str(afile)]) == 2
    assert "is not a folder" in capsys.readouterr().err


def test_peers_is_a_command_and_the_benchmark_script_forwards_to_it(tmp_path, capsys):
    with pytest.raises(SystemExit) as exit_:
        main(["peers", "--help"])
    assert exit_.value.code == 0
    help_text = capsys.readouterr().out
    assert help_text.startswith("usage: rbfnav peers") and "docs/peers.md" in help_text
    for flag in ("--maps", "--seeds", "--out", "--only", "--ours", "--report", "--force"):
        assert flag in help_text
    assert script().main(["--only", "nobody", "--out", str(tmp_path / "o")]) == 2
    assert capsys.readouterr().err.startswith("rbfnav: error: --only: unknown contender")


def test_ctrl_c_exits_130_and_says_how_to_go_on(tmp_path, monkeypatch, capsys):
    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(peers, "run_peers", interrupted)
    out = tmp_path / "o"
    assert main(["peers", "--maps", "paper-fig3", "--out", str(out), "--no-progress"]) == 130
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "the same command goes on" in err and str(out) in err


@pytest.mark.slow
def test_the_replanner_contender_drives_until_the_criterion_or_the_budget(fig3):
    crit = Criterion(eval_every=2, eval_starts=6)
    settings = peers.PeerSettings(criterion=crit, progress_bar=False, checkpoints=(1, 3))
    run = peers.MapFreePlanner("replanner", budget=400).run(fig3, 0, settings)
    assert run.kind == "planner" and run.curve[0][0] == 0  # judged before any driving
    assert_well_formed(run, 1, settings)
    assert run.reached or run.episodes % 2 == 0 or run.steps >= 400
    again = peers.MapFreePlanner("replanner", budget=400).run(fig3, 0, settings)
    assert again.curve == run.curve and again.metres == run.metres  # seeded


def test_eval_every_one_checks_after_every_episode(fig3):
    run = peers.OurLearner(
        "fast", peers.contenders._preset_changes("fast"), 3000, eval_every=1
    ).run(fig3, 0, TINY)
    # a check per episode until met, one before
    assert run.reached and run.episodes_to_criterion == len(run.curve) - 1
    assert "eval_every" in peers.OurLearner("x", {}, eval_every=1).spec()
    assert "eval_every" not in peers.OurLearner("x", {}).spec()  # old cache keys still match


def test_fast_online_is_judged_with_its_planner_on_and_meets_the_criterion_before_learning():
    """The contender evaluated as the replanner is: on paper-fig5 the untrained frozen preset
    fails the criterion (6 blocked starts), the same preset planning in its rollouts meets it."""
    fig5 = load_map("paper-fig5")
    names = {c.name: c for c in peers.default_contenders()}
    online = names["fast-online"]
    assert online.config == {**names["fast"].config, "greedy_planning": "dyna", "dyna_every": 5}
    run = peers.OurLearner("fast-online", online.config, 1, eval_every=1).run(fig5, 0, TINY)
    assert_well_formed(run, 1)
    assert run.reached and run.steps_to_criterion == 0 and run.metres == 0
    frozen = peers.OurLearner("fast", names["fast"].config, 1, eval_every=1).run(fig5, 0, TINY)
    assert run.curve[0][4] and not frozen.curve[0][4]  # met before learning; frozen, not


def test_tangentbug_is_one_full_evaluation_and_its_first_trip_is_the_seeds_start(fig3):
    settings = peers.PeerSettings(criterion=Criterion(eval_starts=6), progress_bar=False)
    runs = [peers.MemorylessPlanner("tangentbug").run(fig3, seed, settings) for seed in (0, 1)]
    for run in runs:
        assert run.kind == "planner" and run.budget == 0 and run.steps == 0
        assert run.complete and len(run.checkpoints) == 1 and run.checkpoints[0][:2] == [0, 0]
        assert run.decision_seconds > 0 and run.first_trip[0]
        assert run.reached == (run.steps_to_criterion == 0)
    # the same evaluation for every seed, the first trip from start number seed
    assert runs[0].checkpoints == runs[1].checkpoints
    assert runs[0].first_trip != runs[1].first_trip
    assert "tangentbug" in [c.name for c in peers.default_contenders()]


def test_report_runs_nothing_and_rewrites_the_summary(tmp_path):
    out = tmp_path / "o"
    geo = peers.MapBaseline("geodesic", "GeodesicDescent")
    peers.run_peers(["paper-fig3"], 1, out, [geo], settings=peers.PeerSettings(progress_bar=False))
    run_file = out / "runs" / "paper-fig3__geodesic__seed0.json"
    stamp = run_file.stat().st_mtime_ns
    (out / "summary.md").unlink()
    argv = ["--maps", "paper-fig3", "--seeds", "1", "--out", str(out), "--report", "--no-progress"]
    assert script().main(argv) == 0
    assert run_file.stat().st_mtime_ns == stamp  # nothing ran
    md = (out / "summary.md").read_text()
    assert "| geodesic | met |" in md and "| basic |" not in md  # only what DIR holds
    assert (out / "checkpoints.png").stat().st_size > 10_000
    summary = json.loads((out / "summary.json").read_text())
    assert {"replanner", "tangentbug", "sac-ring", "sac-ring-zoo"} <= {
        c["name"] for c in summary["contenders"]
    }


def test_a_torn_or_foreign_run_file_is_not_taken_as_a_result(tmp_path):
    key = {"format": peers.FORMAT, "seed": 0}
    run = hand_made("basic", "ours", 0, 1000, 300_000)
    run.key = key
    path = tmp_path / "run.json"
    text = json.dumps(run.to_dict(), indent=1)
    path.write_text(text)
    assert peers.runner._cached(path, key) == run
    partial = {k: v for k, v in run.to_dict().items() if k != "success_rate"}
    for bad in (text[: len(text) // 2], "", "[]", "null", '{"key": 1}', json.dumps(partial)):
        path.write_text(bad)
        assert peers.runner._cached(path, key) is None, bad


#: A benchmark of cheap contenders: 6 runs of about a second each (and the pictures after each).
CHEAP = ["--maps", "paper-fig3", "--seeds", "2", "--no-progress"]
CHEAP += ["--only", "geodesic", "untrained", "fast"]


def _timeless(value):
    """``value`` without its wall times (seconds, milliseconds per decision)."""
    if isinstance(value, dict):
        return {k: _timeless(v) for k, v in value.items() if "seconds" not in k and "_ms" not in k}
    if isinstance(value, list):
        return [_timeless(v) for v in value]
    return value


@pytest.mark.slow
def test_a_benchmark_killed_with_sigkill_resumes_to_the_uninterrupted_summary(tmp_path):
    """The run files are the benchmark's journal: each is written whole or not at all, a torn one
    is run again, and the same command after a kill -9 writes the uninterrupted summary."""
    whole = tmp_path / "whole"
    assert main(["peers", *CHEAP, "--out", str(whole)]) == 0
    out = tmp_path / "cut"
    proc = subprocess.Popen(
        [sys.executable, "-m", "rbfnav.cli", "peers", *CHEAP, "--out", str(out)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
    )
    runs = out / "runs"
    t0 = time.monotonic()
    while len(list(runs.glob("*.json"))) < 2:  # two finished runs
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() - t0 < 120
        time.sleep(0.02)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.communicate(timeout=60)
    files = sorted(runs.glob("*.json"))
    assert proc.returncode == -signal.SIGKILL and 2 <= len(files) < 6
    assert all(json.loads(f.read_text())["key"] for f in files)  # none torn
    # what a kill in the middle of a plain write would leave: a torn file, and a stray temporary
    torn = runs / "paper-fig3__geodesic__seed1.json"
    torn.write_text(torn.read_text()[:200])
    (runs / ".paper-fig3__fast__seed0.json.x.tmp").write_text('{"contender": "fast", ')
    assert main(["peers", *CHEAP, "--out", str(out)]) == 0
    assert json.loads(torn.read_text())["contender"] == "geodesic"  # run again
    assert sorted(p.name for p in runs.glob("*.json")) == sorted(
        p.name for p in (whole / "runs").glob("*.json")
    )
    summary, expected = (json.loads((d / "summary.json").read_text()) for d in (out, whole))
    assert len(summary["runs"]) == 6
    assert _timeless(summary) == _timeless(expected)


def test_a_map_where_every_run_met_the_criterion_untrained_is_called_uninformative(tmp_path):
    runs = [hand_made(n, k, s, 0, 300_000) for n, k in (("basic", "ours"), ("ppo", "sb3"))
            for s in range(2)]  # fmt: skip
    runs += [hand_made("basic", "ours", 0, 4000, 300_000, map_="n")]
    s = peers.summarise_peers(runs, CONTENDERS, ["m", "n"], 2)
    md = peers.summary_markdown(s)
    assert "**m tells the contenders apart by nothing:**" in md
    assert "**n tells" not in md
    plot_success(s, [r.to_dict() for r in runs], tmp_path / "s.png")
    assert (tmp_path / "s.png").stat().st_size > 10_000


def test_an_ablation_map_where_every_variant_met_the_criterion_untrained_says_so():
    from rbfnav.experiments.ablation import uninformative_maps

    cells = [
        {"map": "tb3-world", "variant": v, "seeds": 3, "met_before_learning": 3} for v in "ab"
    ] + [{"map": "paper-fig3", "variant": "a", "seeds": 3, "met_before_learning": 1}]
    text = " ".join(uninformative_maps(cells))
    assert "**tb3-world tells the variants apart by nothing:**" in text
    assert "paper-fig3" not in text
    assert uninformative_maps(cells[2:]) == []
