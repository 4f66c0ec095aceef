"""Where jobs run: a process pool on this machine, or a Ray cluster.

``run_jobs(fn, jobs)`` calls ``fn(job)`` for every job and returns the
results in the jobs' order, whichever backend ran them, with a progress bar
that counts finished jobs. ``fn`` must be a module-level function and jobs
plain data, so that both can be sent to other processes.
"""

from __future__ import annotations

import multiprocessing
import os
import signal
import time
import traceback
from collections.abc import Callable, Sequence
from multiprocessing import connection as mp_connection
from typing import Any

from .. import interrupts, progress
from ..errors import ConfigError

BACKENDS = ("local", "ray")


def default_jobs() -> int:
    """Worker processes by default: the cores this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not on Linux
        return os.cpu_count() or 1


def run_jobs(
    fn: Callable[[Any], Any],
    jobs: Sequence[Any],
    *,
    backend: str = "local",
    n_jobs: int | None = None,
    address: str | None = None,
    desc: str = "jobs",
    progress_bar: bool = True,
    on_result: Callable[[int, Any], None] | None = None,
) -> list[Any]:
    """Run ``fn`` on every job, in parallel; results come back in the jobs' order.

    ``on_result(k, result)`` runs in this process as each job finishes (to write it down).
    """
    if backend not in BACKENDS:
        raise ConfigError(
            f"unknown backend {backend!r}: choose one of {', '.join(BACKENDS)}", field="backend"
        )
    if n_jobs is not None and n_jobs < 1:
        raise ConfigError(f"must be >= 1, got {n_jobs}", field="jobs")
    bar = progress.bar(total=len(jobs), desc=desc, unit="job", disable=not progress_bar)
    try:
        with interrupts.once():
            if backend == "ray":
                return _run_ray(fn, jobs, n_jobs, address, bar, on_result)
            return _run_local(fn, jobs, n_jobs or default_jobs(), bar, on_result)
    finally:
        bar.close()


def _landed(results: list[Any], k: int, result: Any, bar, on_result) -> None:
    results[k] = result
    if on_result is not None:
        on_result(k, result)
    bar.update()


#: Seconds a worker has to exit after SIGTERM before it is killed.
STOP_GRACE = 2.0


def _run_local(fn, jobs, n_jobs: int, bar, on_result=None) -> list[Any]:
    """Jobs in worker processes, each with a pipe of its own, so that no lock is shared.

    A pool whose workers share a queue (``multiprocessing.Pool``) can hang for good when a
    worker is killed while it holds the queue's lock, or when a second Ctrl-C interrupts the
    pool's own clean-up; here a stop is SIGTERM to each worker, then SIGKILL to those still
    alive after :data:`STOP_GRACE` seconds, and it always ends.
    """
    results: list[Any] = [None] * len(jobs)
    if n_jobs == 1 or len(jobs) <= 1:
        for k, job in enumerate(jobs):
            _landed(results, k, fn(job), bar, on_result)
        return results
    # spawn: workers start clean (no inherited threads or locks) and load the numba cache
    ctx = multiprocessing.get_context("spawn")
    workers: list[tuple[Any, Any]] = []
    try:
        with interrupts.deferred():  # a Ctrl-C while they start waits: it is for us
            for _ in range(min(n_jobs, len(jobs))):
                ours, theirs = ctx.Pipe()
                proc = ctx.Process(target=_worker, args=(theirs, fn), daemon=True)
                proc.start()
                theirs.close()
                workers.append((proc, ours))
        _drive(workers, jobs, results, bar, on_result)
    finally:
        with interrupts.held():  # a Ctrl-C now waits until every worker is stopped
            _stop(workers)
    return results


class RemoteTraceback(Exception):
    """The traceback of an exception raised in a worker process (the cause of the one raised
    here), so that a crash log shows where in the job it happened."""

    def __str__(self) -> str:
        return "\n" + str(self.args[0])


def _drive(workers, jobs, results, bar, on_result) -> None:
    """Hand out the jobs one at a time to idle workers until every result is in."""
    todo = iter(enumerate(jobs))
    busy: dict[Any, int] = {}  # connection -> index of the job it runs

    def hand_out(conn) -> None:
        item = next(todo, None)
        if item is not None:
            try:
                conn.send(item)
            except OSError:  # the worker died after its last reply
                raise RuntimeError("a worker process died between two jobs") from None
            busy[conn] = item[0]

    for _, conn in workers:
        hand_out(conn)
    sentinels = {proc.sentinel: proc for proc, _ in workers}
    while busy:
        ready = mp_connection.wait([*busy, *sentinels])
        for r in ready:
            if r not in busy:
                continue
            try:
                status, k, payload, text = r.recv()
            except EOFError:
                continue  # the worker died: its sentinel says so below
            except Exception as exc:  # a result or an error that pickles but does not unpickle
                raise RuntimeError(
                    f"job {busy[r]}: its result could not be read back: {type(exc).__name__}: {exc}"
                ) from None
            del busy[r]
            if status == "error":
                raise payload from RemoteTraceback(text)
            _landed(results, k, payload, bar, on_result)
            hand_out(r)
        for r in ready:
            if r in sentinels:  # no worker ends on its own while there is work
                proc = sentinels[r]
                raise RuntimeError(f"a worker process died (exit status {proc.exitcode})")


def _stop(workers) -> None:
    """End every worker: a polite word to the idle, SIGTERM, then SIGKILL after the grace."""
    for _, conn in workers:
        try:
            conn.send(None)
        except (OSError, ValueError):
            pass
    deadline = time.monotonic() + 0.5
    for proc, _ in workers:
        proc.join(max(0.0, deadline - time.monotonic()))
    for proc, _ in workers:
        if proc.is_alive():
            proc.terminate()
    deadline = time.monotonic() + STOP_GRACE
    for proc, _ in workers:
        proc.join(max(0.0, deadline - time.monotonic()))
    for proc, conn in workers:
        if proc.is_alive():
            proc.kill()
            proc.join()
        conn.close()


def _worker(conn, fn) -> None:
    """A worker's life: run the jobs that come down the pipe until ``None`` or the pipe closes.

    SIGINT is for the parent, which stops the workers; the bars a job makes take a thread lock
    (:func:`rbfnav.progress.thread_lock`), which a stopped worker cannot leak.
    """
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    signal.pthread_sigmask(signal.SIG_UNBLOCK, interrupts.SIGNALS)
    progress.thread_lock()
    while True:
        try:
            item = conn.recv()
        except (EOFError, OSError):
            return
        if item is None:
            return
        k, job = item
        try:
            reply = ("ok", k, fn(job), "")
        except Exception as exc:
            reply = ("error", k, exc, traceback.format_exc())
        try:
            conn.send(reply)
        except Exception as exc:  # a result or an error that does not pickle
            text = reply[3] or traceback.format_exc()
            conn.send(("error", k, RuntimeError(f"{type(exc).__name__}: {exc}"), text))


def _run_ray(fn, jobs, n_jobs: int | None, address: str | None, bar, on_result=None) -> list[Any]:
    try:
        import ray
    except ImportError:
        raise ConfigError(
            "the ray backend needs Ray: pip install 'rbfnav[ray]'", field="backend"
        ) from None
    started = not ray.is_initialized()
    if started:
        kwargs: dict[str, Any] = {"include_dashboard": False, "log_to_driver": False}
        if address:
            kwargs["address"] = address
        elif n_jobs:
            kwargs["num_cpus"] = n_jobs
        ray.init(**kwargs)
    try:
        remote = ray.remote(num_cpus=1)(fn)
        refs = [remote.remote(job) for job in jobs]
        index = {ref: k for k, ref in enumerate(refs)}
        results: list[Any] = [None] * len(jobs)
        pending = list(refs)
        while pending:
            done, pending = ray.wait(pending, num_returns=1)
            for ref in done:
                _landed(results, index[ref], ray.get(ref), bar, on_result)
        return results
    finally:
        if started:
            ray.shutdown()
