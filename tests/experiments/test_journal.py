"""Studies survive Ctrl-C and kill -9: each finished job is written down, and --resume runs the rest."""

import json
import os
import signal
import subprocess
import sys
import time

import pytest

from rbfnav import ConfigError
from rbfnav.cli import main
from rbfnav.experiments.journal import NAME, Journal
from tests.helpers import cut_journal, results_table

#: Jobs of SPEC.
JOBS = 12
SPEC = """maps: [paper-fig3]
seeds: 6
episodes: 3
grid:
  eta: [0.05, 0.1]
config: {max_steps: 1500}
eval_starts: 4
"""


def test_the_journal_keeps_finished_jobs_and_ignores_a_torn_line(tmp_path):
    jobs = [{"n": k} for k in range(4)]
    j = Journal(tmp_path, "sweep", jobs, resume=False)
    j.record(2, {"value": 0.1 + 0.2})
    j.record(0, {"value": [1, 2]})
    with open(tmp_path / NAME, "a") as f:
        f.write('{"job": {"n": 3}, "res')  # a kill in the middle of a line
    again = Journal(tmp_path, "sweep", jobs, resume=True)
    assert again.pending() == [1, 3]
    assert again.done == {0: {"value": [1, 2]}, 2: {"value": 0.1 + 0.2}}
    with pytest.raises(ConfigError, match="another study"):
        Journal(tmp_path, "sweep", jobs[:3], resume=True)
    with pytest.raises(ConfigError, match="no journal"):
        Journal(tmp_path / "elsewhere", "sweep", jobs, resume=True)


def _lines(path):
    return len(path.read_text().splitlines()) if path.exists() else 0


@pytest.mark.slow
@pytest.mark.parametrize("how", [signal.SIGINT, signal.SIGKILL], ids=["ctrl-c", "kill-9"])
def test_an_interrupted_sweep_resumes_to_the_uninterrupted_tables(tmp_path, how):
    spec = tmp_path / "spec.yaml"
    spec.write_text(SPEC)
    whole = tmp_path / "whole"
    assert main(["sweep", str(spec), "--out", str(whole), "--jobs", "1"]) == 0
    out = tmp_path / "cut"
    proc = subprocess.Popen(
        [sys.executable, "-m", "rbfnav.cli", "sweep", str(spec), "--out", str(out), "--jobs", "2"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
        # as from a terminal: a test run started in the background (`pytest &`) ignores SIGINT,
        # and a child that inherits SIG_IGN never sees the Ctrl-C (it then finishes every job)
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    t0 = time.monotonic()
    while _lines(out / NAME) < 3:  # the header and two finished jobs
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() - t0 < 300
        time.sleep(0.05)
    os.killpg(proc.pid, how)  # to the whole group, as a terminal's Ctrl-C is
    _, err = proc.communicate(timeout=120)
    done = _lines(out / NAME) - 1
    assert 2 <= done < JOBS and not (out / "results.csv").exists()
    if how == signal.SIGINT:
        assert proc.returncode == 130
        assert f"resume with rbfnav sweep --resume {out}" in err
        assert "Traceback" not in err and "leaked" not in err and "Warning" not in err
    assert main(["sweep", str(spec), "--resume", str(out), "--jobs", "2"]) == 0
    assert results_table(out) == results_table(whole)
    finished = [json.loads(x) for x in (out / NAME).read_text().splitlines()[1:]]
    assert len(finished) == JOBS


def _ablation_spec(tmp_path, seeds: int):
    """A tiny ablation: two variants on paper-fig3, ``seeds`` seeds, 4 episodes at most."""
    spec = tmp_path / "ab.yaml"
    spec.write_text(
        f"maps: [paper-fig3]\nseeds: {seeds}\n"
        "criterion: {max_episodes: 4, eval_every: 2, eval_starts: 4}\n"
        "variants:\n  paper: {max_steps: 1500}\n  bypass: {bypass: random, max_steps: 1500}\n"
    )
    return spec


@pytest.mark.slow
def test_ablate_resumes_too(tmp_path):
    spec = _ablation_spec(tmp_path, 2)
    whole, out = tmp_path / "whole", tmp_path / "part"
    assert main(["ablate", str(spec), "--out", str(whole), "--jobs", "1"]) == 0
    # a study that stopped after its first job
    assert main(["ablate", str(spec), "--out", str(out), "--jobs", "1"]) == 0
    cut_journal(out, 1)
    assert main(["ablate", str(spec), "--resume", str(out), "--jobs", "1"]) == 0
    assert results_table(out) == results_table(whole)
    assert len((out / NAME).read_text().splitlines()) == 1 + 4


def _kill_9_after_two_jobs(args: list[str], out) -> None:
    """Run ``rbfnav ARGS`` in a process group of its own and kill -9 the group once its
    journal in ``out`` holds two finished jobs."""
    proc = subprocess.Popen(
        [sys.executable, "-m", "rbfnav.cli", *args],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
    )
    t0 = time.monotonic()
    while _lines(out / NAME) < 3:  # the header and two finished jobs
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() - t0 < 300
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait(timeout=60)


@pytest.mark.slow
def test_ablate_resumes_after_kill_9(tmp_path):
    spec = _ablation_spec(tmp_path, 6)  # 12 jobs: far more than finish between two polls
    whole, out = tmp_path / "whole", tmp_path / "part"
    assert main(["ablate", str(spec), "--out", str(whole), "--jobs", "1"]) == 0
    _kill_9_after_two_jobs(["ablate", str(spec), "--out", str(out), "--jobs", "2"], out)
    assert 2 <= _lines(out / NAME) - 1 < 12 and not (out / "results.csv").exists()
    assert main(["ablate", str(spec), "--resume", str(out), "--jobs", "2"]) == 0
    assert results_table(out) == results_table(whole)


def _without_seconds(summary: dict) -> dict:
    """A reproduction's summary.json without the seconds (all two runs of it differ in)."""
    if isinstance(summary, dict):
        return {k: _without_seconds(v) for k, v in summary.items() if k != "seconds"}
    if isinstance(summary, list):
        return [_without_seconds(v) for v in summary]
    return summary


@pytest.mark.slow
def test_reproduce_resumes_after_kill_9_to_the_same_summary_and_pictures(tmp_path, capsys):
    import numpy as np
    from PIL import Image

    # 13 jobs (one illustration, 12 runs): far more than finish between two polls of the journal
    tiny = ["--seeds", "6", "--max-episodes", "4", "--eval-every", "2", "--eval-starts", "4"]
    whole, out = tmp_path / "whole", tmp_path / "part"
    assert main(["reproduce", "fig3", *tiny, "--out", str(whole), "--jobs", "1"]) == 0
    _kill_9_after_two_jobs(["reproduce", "fig3", *tiny, "--out", str(out), "--jobs", "2"], out)
    done = _lines(out / NAME) - 1
    assert 2 <= done < 13 and not (out / "summary.json").exists()
    # an option that contradicts the study's is refused by name
    assert main(["reproduce", "fig3", *tiny[:-1], "5", "--resume", str(out)]) == 2
    assert "--eval-starts: 5 contradicts the study" in capsys.readouterr().err
    assert main(["reproduce", "fig3", *tiny, "--resume", str(out), "--jobs", "2"]) == 0
    assert _lines(out / NAME) - 1 == 13  # one illustration and twelve runs
    a, b = (json.loads((d / "summary.json").read_text()) for d in (whole, out))
    assert _without_seconds(a) == _without_seconds(b)
    md = [(d / "summary.md").read_text().splitlines() for d in (whole, out)]
    assert md[0][3:] == md[1][3:]  # all but the command that made it
    for name in ("fig3.png", "learning_curve.png"):
        pa, pb = (np.asarray(Image.open(d / name)) for d in (whole, out))
        assert np.array_equal(pa, pb), name


def _square(job: dict) -> dict:
    return {"n": job["n"], "square": job["n"] ** 2}


def test_run_study_keeps_the_jobs_order_runs_the_longest_first_and_resumes(tmp_path):
    from rbfnav.experiments.study import Study, run_study

    ran: list[int] = []

    def record(job: dict) -> dict:
        ran.append(job["n"])
        return _square(job)

    study = Study("squares", [{"n": k} for k in range(5)], record, cost=lambda j: j["n"] % 3)
    rows = run_study(study, tmp_path / "s", n_jobs=1, progress_bar=False)
    assert [r["n"] for r in rows] == [0, 1, 2, 3, 4]  # the jobs' order
    assert ran == [2, 1, 4, 0, 3]  # the longest guessed first, ties in the jobs' order
    cut_journal(tmp_path / "s", 2)
    ran.clear()
    again = run_study(study, tmp_path / "s", resume=True, n_jobs=1, progress_bar=False)
    assert again == rows and ran == [4, 0, 3]  # only what the journal lacked
    with pytest.raises(ConfigError, match="no journal"):
        run_study(study, tmp_path / "nowhere", resume=True, progress_bar=False)
    assert not (tmp_path / "nowhere").exists()  # nothing made for a mistyped folder
