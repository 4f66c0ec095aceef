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
#: While True (within :func:`held`), a first signal is recorded instead of raised.
_holding = False
_held = False


def _interrupt(signum, frame) -> None:
    global _fired, _held
    if _fired:
        return  # the clean-up of the first signal is running: let it finish
    if _holding:
        _held = True  # raised when the held block ends
        return
    _fired = True
    raise KeyboardInterrupt


def fired() -> bool:
    """True once a signal has interrupted the code under :func:`once`."""
    return _fired


def _in_charge() -> bool:
    """Whether a :func:`once` block handles the signals now: either of them, since one inherited
    as ignored (SIGINT, in a job a shell started in the background) stays ignored."""
    return any(signal.getsignal(s) is _interrupt for s in SIGNALS)


@contextmanager
def once(*, to_the_end: bool = False) -> Iterator[None]:
    """Within the block, the first SIGINT or SIGTERM raises ``KeyboardInterrupt``, later ones
    are ignored. Nested blocks share the outer block's state; outside the main thread (where
    signals cannot be handled) this does nothing, and a SIGINT that the process inherited as
    ignored (a job started in the background by a shell) stays ignored.

    The block restores the handlers it found, but with ``to_the_end`` (a command line program
    on its way out) a block that was interrupted keeps ignoring the signals after it, so that
    one more Ctrl-C cannot kill the process between its clean-up and its exit status.
    """
    global _fired
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    if _in_charge():  # an outer block is
        yield
        return
    previous = {s: signal.getsignal(s) for s in SIGNALS}
    _fired = False
    for s in SIGNALS:
        if previous[s] is not signal.SIG_IGN:
            signal.signal(s, _interrupt)
    try:
        yield
    finally:
        for s, handler in previous.items():
            # SIG_IGN, not a Python handler: the interpreter resets those to the default (death
            # by the signal) while it shuts down
            signal.signal(s, signal.SIG_IGN if to_the_end and _fired else handler)


@contextmanager
def held() -> Iterator[None]:
    """Within a :func:`once` block: a signal that arrives in this block is held, and raised as
    ``KeyboardInterrupt`` when the block ends, so that the block (starting or stopping worker
    processes) is never cut in the middle. Any thread may receive a signal sent to the process
    (numpy's BLAS and tqdm start threads), so a mask alone would not hold it."""
    global _holding, _held, _fired
    if _holding or not _in_charge():
        yield
        return
    _holding, _held = True, False
    try:
        yield
    finally:
        _holding = False
        if _held and not _fired:
            _held = False
            _fired = True
            raise KeyboardInterrupt


@contextmanager
def deferred() -> Iterator[None]:
    """:func:`held`, with SIGINT and SIGTERM blocked in this thread: processes started within the
    block inherit the blocked mask (spawn's fork and exec keep it), so a Ctrl-C to the whole
    group during their start-up stays pending in them until they choose to ignore it."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    # the resource tracker, started by the first child process, unblocks these signals itself
    from multiprocessing import resource_tracker

    resource_tracker.ensure_running()
    with held():
        mask = signal.pthread_sigmask(signal.SIG_BLOCK, SIGNALS)
        try:
            yield
        finally:
            signal.pthread_sigmask(signal.SIG_SETMASK, mask)
