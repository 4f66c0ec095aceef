"""Progress bars that suit where they are read: a live bar on a terminal, and on a log file or a
pipe one plain line every few seconds.

tqdm redraws its bar in place with carriage returns, which a log file keeps as one ever longer
line, and shows nothing before the end when its updates are throttled for a file. :func:`bar`
gives tqdm's bar on a terminal (and in a notebook), and elsewhere writes a line of the same text
every :data:`LOG_INTERVAL` seconds, starting only once the work has lasted that long, so that a
short command prints nothing extra.
"""

from __future__ import annotations

import sys
import threading
import time
from typing import Any

from tqdm import tqdm as _plain_tqdm
from tqdm.auto import tqdm

#: Seconds between two progress lines on a non-terminal.
LOG_INTERVAL = 5.0


class _Lines:
    """A stream for tqdm that turns its redraws into whole lines, one per LOG_INTERVAL."""

    def __init__(self, stream):
        self.stream = stream
        self.start = time.monotonic()
        self.broken = False

    def write(self, text: str) -> None:
        line = text.replace("\r", "").strip()
        if line and not self.broken and time.monotonic() - self.start >= LOG_INTERVAL:
            try:
                self.stream.write(line + "\n")
            except (OSError, ValueError):  # a closed pipe (`... 2>&1 | head`) ends the report,
                self.broken = True  # never the work

    def flush(self) -> None:
        if not self.broken:
            try:
                self.stream.flush()
            except (OSError, ValueError):
                self.broken = True


def _in_notebook() -> bool:
    return tqdm.__module__.startswith("tqdm.notebook")


def thread_lock() -> None:
    """Give both kinds of bar (tqdm's and tqdm.auto's) a thread lock in this process instead of
    tqdm's default multiprocessing semaphore, which a worker process stopped by a signal could
    not release (Python then warns of "leaked semaphore objects"); a disabled bar takes the lock
    too."""
    lock = threading.RLock()
    for kind in (_plain_tqdm, tqdm):
        kind.set_lock(lock)


def bar(iterable: Any = None, *, disable: bool = False, **kwargs: Any) -> tqdm:
    """``tqdm(iterable, **kwargs)`` on a terminal or in a notebook; a line every
    :data:`LOG_INTERVAL` seconds on any other standard error (nothing for work shorter than
    that); nothing at all with ``disable``."""
    if disable:
        return _plain_tqdm(iterable, disable=True, **kwargs)
    stream = sys.stderr
    if _in_notebook() or (hasattr(stream, "isatty") and stream.isatty()):
        return tqdm(iterable, **kwargs)
    return _plain_tqdm(
        iterable,
        file=_Lines(stream),
        mininterval=LOG_INTERVAL,
        ncols=110,
        ascii=True,
        dynamic_ncols=False,
        **kwargs,
    )
