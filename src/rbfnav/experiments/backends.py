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
import threading
from collections.abc import Callable, Sequence
from typing import Any

from tqdm.auto import tqdm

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
    bar = tqdm(total=len(jobs), desc=desc, unit="job", disable=not progress_bar)
    try:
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


def _run_local(fn, jobs, n_jobs: int, bar, on_result=None) -> list[Any]:
    results: list[Any] = [None] * len(jobs)
    if n_jobs == 1 or len(jobs) <= 1:
        for k, job in enumerate(jobs):
            _landed(results, k, fn(job), bar, on_result)
        return results
    # spawn: workers start clean (no inherited threads or locks) and load the numba cache; they
    # ignore Ctrl-C, which reaches the whole process group: this process stops them cleanly
    ctx = multiprocessing.get_context("spawn")
    pool = ctx.Pool(min(n_jobs, len(jobs)), initializer=_worker_start)
    try:
        for k, result in pool.imap_unordered(_call, [(fn, k, job) for k, job in enumerate(jobs)]):
            _landed(results, k, result, bar, on_result)
    except BaseException:
        pool.terminate()  # Ctrl-C, SIGTERM or a failed job: no worker outlives the run
        raise
    else:
        pool.close()
    finally:
        pool.join()
    return results


def _worker_start() -> None:
    """A worker's start: SIGINT is for the parent, which terminates the pool.

    tqdm's default lock is a multiprocessing semaphore, which a terminated worker could not
    release (Python then warns of "leaked semaphore objects" at exit): workers, which show no
    bars, take a thread lock instead.
    """
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    tqdm.set_lock(threading.RLock())


def _call(item: tuple[Callable[[Any], Any], int, Any]) -> tuple[int, Any]:
    """Run one job in a worker: (index, result)."""
    fn, k, job = item
    return k, fn(job)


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
