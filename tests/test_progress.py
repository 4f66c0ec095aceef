"""Progress on a log file: nothing for short work, then whole lines every few seconds."""

import io

from rbfnav import progress


class _Clock:
    def __init__(self):
        self.now = 0.0

    def __call__(self):
        return self.now


def test_a_log_gets_whole_lines_and_only_after_a_while(monkeypatch):
    clock = _Clock()
    monkeypatch.setattr(progress.time, "monotonic", clock)
    log = io.StringIO()
    monkeypatch.setattr(progress.sys, "stderr", log)
    bar = progress.bar(total=10, desc="jobs")
    bar.update(1)
    assert log.getvalue() == ""  # short work prints nothing
    clock.now = progress.LOG_INTERVAL + 1
    bar.update(9)
    bar.close()
    lines = log.getvalue().splitlines()
    assert lines and all(line.startswith("jobs:") for line in lines)
    assert "\r" not in log.getvalue() and "10/10" in lines[-1]


def test_disabled_prints_nothing(monkeypatch):
    log = io.StringIO()
    monkeypatch.setattr(progress.sys, "stderr", log)
    for _ in progress.bar(range(3), disable=True):
        pass
    assert log.getvalue() == ""


def test_a_closed_pipe_ends_the_report_not_the_work(monkeypatch):
    class Closed:
        def write(self, text):
            raise BrokenPipeError(32, "Broken pipe")

        def flush(self):
            raise BrokenPipeError(32, "Broken pipe")

    monkeypatch.setattr(progress, "LOG_INTERVAL", 0.0)
    monkeypatch.setattr(progress.sys, "stderr", Closed())
    done = sum(1 for _ in progress.bar(range(50), desc="work"))
    assert done == 50
