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
        assert f"resume with rbfnav sweep {spec} --resume {out}" in err
        assert "Traceback" not in err and "leaked" not in err and "Warning" not in err
    assert main(["sweep", str(spec), "--resume", str(out), "--jobs", "2"]) == 0
    assert results_table(out) == results_table(whole)
    finished = [json.loads(x) for x in (out / NAME).read_text().splitlines()[1:]]
    assert len(finished) == JOBS


@pytest.mark.slow
def test_ablate_resumes_too(tmp_path):
    spec = tmp_path / "ab.yaml"
    spec.write_text(
        "maps: [paper-fig3]\nseeds: 2\ncriterion: {max_episodes: 4, eval_every: 2, eval_starts: 4}\n"
        "variants:\n  paper: {max_steps: 1500}\n  bypass: {bypass: random, max_steps: 1500}\n"
    )
    whole, out = tmp_path / "whole", tmp_path / "part"
    assert main(["ablate", str(spec), "--out", str(whole), "--jobs", "1"]) == 0
    # a study that stopped after its first job
    assert main(["ablate", str(spec), "--out", str(out), "--jobs", "1"]) == 0
    cut_journal(out, 1)
    assert main(["ablate", str(spec), "--resume", str(out), "--jobs", "1"]) == 0
    assert results_table(out) == results_table(whole)
    assert len((out / NAME).read_text().splitlines()) == 1 + 4
