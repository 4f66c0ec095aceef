"""Any number of Ctrl-Cs, at any gap, end a study: exit 130, the journal intact, no process left.

A terminal's Ctrl-C and ``timeout`` both reach the whole process group, and ``timeout`` signals
its child twice (directly and through the group): the second signal once landed inside the
clean-up of the first and hung the pool for good.
"""

import json
import os
import signal
import subprocess
import sys
import time

import pytest

from rbfnav.experiments.journal import NAME

pytestmark = pytest.mark.slow

#: Jobs long enough that the signals land while both workers run one.
SWEEP = """maps: [paper-fig3]
seeds: 6
episodes: 5000
config: {max_steps: 1500}
eval_starts: 4
"""
ABLATION = """maps: [paper-fig3]
seeds: 4
criterion: {max_episodes: 5000, eval_every: 1000, eval_starts: 4}
variants:
  paper: {max_steps: 1500}
"""


def _start(args: list[str], cwd) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "-m", "rbfnav.cli", *args],
        cwd=cwd,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,  # its own group, as a shell job is
        # as from a terminal: a test run started in the background (`pytest &`) ignores SIGINT,
        # and a child that inherits SIG_IGN never sees the Ctrl-C
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )


def _children(pid: int) -> list[int]:
    out = subprocess.run(["pgrep", "-P", str(pid)], capture_output=True, text=True)
    return [int(p) for p in out.stdout.split()]


def _wait_for_workers(proc: subprocess.Popen, n: int = 2) -> None:
    t0 = time.monotonic()
    # the resource tracker is a child too: wait for it and the workers
    while len(_children(proc.pid)) < n + 1:
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() - t0 < 120, "the workers did not start"
        time.sleep(0.05)
    time.sleep(0.5)  # the workers are inside their first job


def _group_is_gone(pgid: int, within: float = 5.0) -> bool:
    t0 = time.monotonic()
    while time.monotonic() - t0 < within:
        try:
            os.killpg(pgid, 0)
        except ProcessLookupError:
            return True
        time.sleep(0.05)
    return False


def _interrupt(proc: subprocess.Popen, signals: int, gap: float, *, group: bool = True) -> str:
    for k in range(signals):
        if k:
            time.sleep(gap)
        if group:
            os.killpg(proc.pid, signal.SIGINT)
        else:
            proc.send_signal(signal.SIGINT)
    t0 = time.monotonic()
    try:
        _, err = proc.communicate(timeout=30)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.communicate()
        pytest.fail(f"{signals} signals {gap} s apart: still running 30 s later")
    assert time.monotonic() - t0 < 10
    assert proc.returncode == 130, err
    assert "Traceback" not in err and "leaked" not in err, err
    assert _group_is_gone(proc.pid), "a process of the study outlived it"
    return err


def _journal_is_intact(out) -> int:
    lines = (out / NAME).read_text().splitlines()
    header, *done = (json.loads(x) for x in lines)  # every line parses
    assert header["jobs"] > len(done)
    return len(done)


@pytest.mark.parametrize("gap", [0.0, 0.05, 0.3])
@pytest.mark.parametrize("signals", [2, 3])
def test_repeated_ctrl_c_ends_a_sweep(tmp_path, signals, gap):
    (tmp_path / "spec.yaml").write_text(SWEEP)
    proc = _start(["sweep", "spec.yaml", "--out", "out", "--jobs", "2"], tmp_path)
    _wait_for_workers(proc)
    err = _interrupt(proc, signals, gap)
    assert "resume with rbfnav sweep --resume out" in err
    _journal_is_intact(tmp_path / "out")
    assert not (tmp_path / "out" / "results.csv").exists()


def test_repeated_ctrl_c_to_the_process_alone_ends_an_ablation(tmp_path):
    (tmp_path / "ab.yaml").write_text(ABLATION)
    proc = _start(["ablate", "ab.yaml", "--out", "out", "--jobs", "2"], tmp_path)
    _wait_for_workers(proc)
    _interrupt(proc, 3, 0.0, group=False)
    _journal_is_intact(tmp_path / "out")


def test_repeated_ctrl_c_ends_a_reproduction(tmp_path):
    proc = _start(["reproduce", "fig6", "--out", "out", "--seeds", "2", "--jobs", "2"], tmp_path)
    _wait_for_workers(proc)
    _interrupt(proc, 2, 0.05)
    assert not (tmp_path / "out" / "summary.json").exists()
