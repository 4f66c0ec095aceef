"""Checkpoints and exact resume: in one go, in two parts, after Ctrl-C and after kill -9."""

import json
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from rbfnav import load_model
from rbfnav.cli import main

BASE = ["paper-fig6", "--seed", "3", "--quiet"]


def train(*args):
    return main(["train", *map(str, args)])


def same_run(a, b):
    wa, wb = load_model(a / "model.npz").prbf.weights, load_model(b / "model.npz").prbf.weights
    np.testing.assert_array_equal(wa, wb)
    assert (a / "episodes.csv").read_text() == (b / "episodes.csv").read_text()


def test_twenty_then_twenty_more_equals_forty(tmp_path):
    assert train(*BASE, "--max-steps", 1500, "--out", tmp_path / "once", "--episodes", 40) == 0
    assert train(*BASE, "--max-steps", 1500, "--out", tmp_path / "twice", "--episodes", 20) == 0
    assert train("--resume", tmp_path / "twice", "--episodes", 20, "--quiet") == 0
    same_run(tmp_path / "once", tmp_path / "twice")
    assert load_model(tmp_path / "twice" / "model.npz").meta["episodes"] == 40


def test_resume_refuses_new_parameters(tmp_path, capsys):
    assert train(*BASE, "--out", tmp_path / "r", "--episodes", 2) == 0
    assert train("--resume", tmp_path / "r", "--eta", "0.5") == 2
    assert "--resume continues a run as it was" in capsys.readouterr().err
    assert train("--resume", tmp_path / "nothing") == 2


def _start(out, episodes):
    args = [
        sys.executable,
        "-m",
        "rbfnav.cli",
        "train",
        *BASE,
        "--out",
        str(out),
        "--episodes",
        str(episodes),
        "--checkpoint-every",
        "2",
    ]
    return subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def _wait_for(path, proc, timeout=120.0):
    t0 = time.monotonic()
    while not path.exists():
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() - t0 < timeout
        time.sleep(0.05)


def _episodes_done(out):
    return load_model(out / "checkpoint.npz").meta["training"]["episodes_done"]


@pytest.mark.slow
@pytest.mark.parametrize(
    "signals",
    [(signal.SIGINT,), (signal.SIGTERM,), (signal.SIGINT, signal.SIGINT, signal.SIGTERM)],
    ids=["ctrl-c", "sigterm", "three"],
)
def test_ctrl_c_writes_a_checkpoint_and_exits_130(tmp_path, signals):
    """One Ctrl-C, a SIGTERM (a scheduler), or several at once: the episode ends, the checkpoint
    is written, exit 130."""
    out = tmp_path / "int"
    proc = _start(out, 1_000_000)  # never done before the interrupt, however fast the machine
    _wait_for(out / "checkpoint.npz", proc)
    for s in signals:
        proc.send_signal(s)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130
    assert err.strip().count("\n") == 0 and "resume with" in err and "Traceback" not in err
    done = _episodes_done(out)
    assert 2 <= done < 1_000_000 and not (out / "model.npz").exists()
    rows = (out / "episodes.csv").read_text().splitlines()
    assert len(rows) == done + 1
    # the stopped run's policy can be looked at before it is resumed
    assert main(["evaluate", str(out / "checkpoint.npz"), "--starts", "2", "--json"]) == 0


@pytest.mark.slow
def test_kill_9_then_resume_gives_the_uninterrupted_run(tmp_path):
    """Deterministic whatever the machine's speed: the run is planned far longer than the test
    waits, killed once a checkpoint exists, and compared with a run of the length it reaches."""
    out = tmp_path / "killed"
    proc = _start(out, 1_000_000)
    _wait_for(out / "checkpoint.npz", proc)
    proc.kill()
    proc.communicate(timeout=60)
    assert proc.returncode == -signal.SIGKILL
    # whatever moment the kill came at, the files are whole
    done = _episodes_done(out)
    header = (out / "episodes.csv").read_text().splitlines()[0]
    assert header.startswith("episode,") and done >= 2
    total = done + 6
    assert train("--resume", out, "--episodes", 6, "--quiet") == 0
    assert train(*BASE, "--out", tmp_path / "whole", "--episodes", total) == 0
    same_run(tmp_path / "whole", out)
    assert json.loads(json.dumps(load_model(out / "model.npz").meta))["episodes"] == total
