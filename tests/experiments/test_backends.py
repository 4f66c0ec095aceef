"""The local backend's failure paths: a job's error comes back with the worker's traceback, a
result that cannot be read back is named, and signals held while workers start or stop."""

import os
import signal

import pytest

from rbfnav import interrupts
from rbfnav.experiments.backends import RemoteTraceback, run_jobs


def _fails_deep(job):
    def inner():
        raise ValueError(f"job {job} failed inside")

    if job == 1:
        inner()
    return job


class _NeedsTwo:
    def __init__(self, a, b):
        self.a, self.b = a, b

    def __reduce__(self):
        return (_NeedsTwo, (self.a,))  # pickles, but does not unpickle


def _odd_result(job):
    return _NeedsTwo(job, job) if job == 0 else job


def test_a_job_error_carries_the_workers_traceback():
    with pytest.raises(ValueError, match="job 1 failed inside") as info:
        run_jobs(_fails_deep, [0, 1, 2], n_jobs=2, progress_bar=False)
    cause = info.value.__cause__
    assert isinstance(cause, RemoteTraceback) and "inner" in str(cause)


def test_a_result_that_cannot_be_read_back_is_named():
    with pytest.raises(RuntimeError, match="job 0: its result could not be read back"):
        run_jobs(_odd_result, [0, 1], n_jobs=2, progress_bar=False)


def test_held_holds_when_sigint_was_inherited_as_ignored():
    # a suite started in the background by a shell inherits SIGINT ignored: once() then handles
    # SIGTERM alone, and held() must still hold it (it once looked at SIGINT only)
    before = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        reached = []
        with pytest.raises(KeyboardInterrupt), interrupts.once():
            assert signal.getsignal(signal.SIGINT) is signal.SIG_IGN
            with interrupts.held():
                os.kill(os.getpid(), signal.SIGTERM)
                reached.append("the block ran to its end")
            reached.append("not here")
        assert reached == ["the block ran to its end"]
    finally:
        signal.signal(signal.SIGINT, before)


def test_a_signal_within_held_is_raised_at_its_end_and_only_once():
    # SIGTERM: a test run started in the background inherits SIGINT ignored, which once() keeps
    before = signal.getsignal(signal.SIGTERM)
    reached = []
    with pytest.raises(KeyboardInterrupt), interrupts.once():
        with interrupts.held():
            os.kill(os.getpid(), signal.SIGTERM)
            os.kill(os.getpid(), signal.SIGTERM)
            reached.append("the block ran to its end")
        reached.append("not here")
    assert reached == ["the block ran to its end"]
    assert signal.getsignal(signal.SIGTERM) is before
