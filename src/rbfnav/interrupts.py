"""Ctrl-C that always ends: the first SIGINT (or SIGTERM) interrupts, the ones after it are ignored.

A terminal's Ctrl-C reaches the whole process group, and ``timeout`` sends its signal both to its
child and to the child's group, so one key press or one time-out often delivers the signal twice
within microseconds. Python's default handler raises ``KeyboardInterrupt`` at each: the second
one lands inside the clean-up that the first started (stopping worker processes, writing a
checkpoint), which can leave a pool half stopped and the program hung. :func:`once` makes the
first signal raise ``KeyboardInterrupt`` and every later one a no-op, so the clean-up always runs
to its end.
"""

from __future__ import annotations

import signal
import threading
from collections.abc import Iterator
from contextlib import contextmanager

#: The signals that end a command as Ctrl-C does.
SIGNALS = (signal.SIGINT, signal.SIGTERM)
_fired = False


def _interrupt(signum, frame) -> None:
    global _fired
    if _fired:
        return  # the clean-up of the first signal is running: let it finish
    _fired = True
    raise KeyboardInterrupt


def fired() -> bool:
    """True once a signal has interrupted the code under :func:`once`."""
    return _fired


@contextmanager
def once(*, to_the_end: bool = False) -> Iterator[None]:
    """Within the block, the first SIGINT or SIGTERM raises ``KeyboardInterrupt``, later ones
    are ignored. Nested blocks share the outer block's state; outside the main thread (where
    signals cannot be handled) this does nothing.

    The block restores the handlers it found, but with ``to_the_end`` (a command line program
    on its way out) a block that was interrupted keeps ignoring the signals after it, so that
    one more Ctrl-C cannot kill the process between its clean-up and its exit status.
    """
    global _fired
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    if signal.getsignal(signal.SIGINT) is _interrupt:  # an outer block is in charge
        yield
        return
    previous = {s: signal.getsignal(s) for s in SIGNALS}
    _fired = False
    for s in SIGNALS:
        signal.signal(s, _interrupt)
    try:
        yield
    finally:
        for s, handler in previous.items():
            # SIG_IGN, not a Python handler: the interpreter resets those to the default (death
            # by the signal) while it shuts down
            signal.signal(s, signal.SIG_IGN if to_the_end and _fired else handler)


@contextmanager
def deferred() -> Iterator[None]:
    """Hold SIGINT and SIGTERM back within the block and deliver them after it.

    Processes started within the block inherit SIGINT ignored (a disposition survives
    ``exec``), so that a Ctrl-C to the whole group during their start-up reaches only this
    process; a signal that arrives meanwhile stays pending and is delivered when the block ends.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    # the resource tracker, started by the first child process, unblocks these signals itself
    from multiprocessing import resource_tracker

    resource_tracker.ensure_running()
    mask = signal.pthread_sigmask(signal.SIG_BLOCK, SIGNALS)
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
        signal.pthread_sigmask(signal.SIG_SETMASK, mask)
