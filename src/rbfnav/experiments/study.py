"""The one pipeline every study runs on: spec → jobs → backend with a journal → rows → report.

A study (a sweep, an ablation, the reproduction) is a :class:`Study`: its name, its jobs (plain
JSON data: names, numbers and hashes, never arrays) and the module-level function that runs one
job into one row of plain data. :func:`run_study` runs the jobs that its folder's journal lacks
on a backend (local processes or Ray, :mod:`~rbfnav.experiments.backends`), the longest first
when the study says how long each takes, writes each row to the journal as it lands
(:mod:`~rbfnav.experiments.journal`), and returns every row in the jobs' order, read back as the
journal holds it. So a study killed at any moment (Ctrl-C, ``kill -9``) resumes with
``resume=True`` to the tables an uninterrupted run writes; the study then makes its report from
the rows.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .backends import run_jobs
from .journal import Journal


@dataclass(frozen=True)
class Study:
    """A study's jobs and how to run one."""

    name: str
    """What the journal's header calls it (``sweep``, ``ablation``, ``reproduction``)."""
    jobs: list[dict[str, Any]]
    """The jobs, in the order of the rows: plain JSON data (keys starting with ``_`` are where
    things are, left out of a job's identity and off the disk)."""
    run: Callable[[dict[str, Any]], Any]
    """Runs one job into its row (JSON-safe data); a module-level function, so that it can be
    sent to worker processes."""
    desc: str = "jobs"
    """The progress bar's label."""
    cost: Callable[[dict[str, Any]], float] | None = None
    """A rough guess of a job's length: the longest start first, so that the workers are not left
    waiting for one at the end (None: in the jobs' order)."""
    options: dict[str, Any] | None = None
    """The options of the command that runs it, kept in the journal's header so that a resume
    needs none (:func:`rbfnav.experiments.journal.stored_options`)."""


def run_study(
    study: Study,
    out: str | Path,
    *,
    resume: bool = False,
    backend: str = "local",
    n_jobs: int | None = None,
    address: str | None = None,
    progress_bar: bool = True,
) -> list[Any]:
    """Run the jobs of ``study`` that ``out``'s journal lacks; every row, in the jobs' order.

    Without ``resume`` a new journal is started in ``out`` (made if need be); with it, the jobs
    an earlier run finished are taken from the journal, which must be of the same study and jobs.
    """
    out = Path(out)
    if not resume:  # a resumed study's folder must hold its journal: none is made for it
        out.mkdir(parents=True, exist_ok=True)
    journal = Journal(out, study.name, study.jobs, resume=resume, options=study.options)
    todo = journal.pending()
    if study.cost is not None:
        todo.sort(key=lambda k: study.cost(study.jobs[k]), reverse=True)  # stable: ties in order
    run_jobs(
        study.run,
        [study.jobs[k] for k in todo],
        on_result=lambda i, row: journal.record(todo[i], row),
        backend=backend,
        n_jobs=n_jobs,
        address=address,
        desc=study.desc,
        progress_bar=progress_bar,
    )
    return journal.results()
