"""The journal of a study: each finished job written down as it lands, so that a study survives
Ctrl-C or ``kill -9`` and resumes where it stopped.

``DIR/jobs.jsonl`` holds a header line (what the study is, and a digest of its job list), then
one line per finished job: the job and its result, as JSON. Each line is flushed and synced
before the next job's result is taken, so a kill loses at most the line being written; a torn
last line is ignored on resume. A resumed study runs only the jobs the journal lacks and
assembles its tables from the journal, in the jobs' order: the same tables as an uninterrupted
run (but for the seconds each job took).
"""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import ConfigError

NAME = "jobs.jsonl"


def _identity(value: Any) -> Any:
    """A job without its keys that start with ``_``: where things are, not what they are."""
    if isinstance(value, dict):
        return {k: _identity(v) for k, v in value.items() if not str(k).startswith("_")}
    if isinstance(value, list | tuple):
        return [_identity(v) for v in value]
    return value


def _key(job: Any) -> str:
    """A job's identity in the journal: stable JSON (sorted keys) of its plain data.

    A job must be plain JSON data (a map travels as a reference, never as its cells); keys that
    start with ``_`` are left out, so that a study whose map files moved resumes.
    """
    try:
        return json.dumps(_identity(job), sort_keys=True, allow_nan=False)
    except (TypeError, ValueError) as exc:
        raise TypeError(f"a study's job must be plain JSON data: {exc}") from None


def _plain(value: Any) -> Any:
    """numpy's arrays and scalars as JSON's lists and numbers (a row may hold them)."""
    if isinstance(value, np.ndarray | np.generic):
        return value.tolist()
    raise TypeError(f"a study's result must be plain data, not {type(value).__name__}")


def finished(folder: Path) -> int:
    """How many finished jobs the journal in ``folder`` holds (0 without one); a torn last line
    does not count."""
    path = Path(folder) / NAME
    if not path.is_file():
        return 0
    done = 0
    for line in path.read_text().splitlines()[1:]:
        try:
            done += "result" in json.loads(line)
        except (json.JSONDecodeError, TypeError):
            pass  # the torn last line of a killed run
    return done


def _study_of(header: dict) -> dict:
    """What identifies a study in its journal's header: all but the options it was given."""
    return {k: v for k, v in header.items() if k != "options"}


def stored_options(folder: Path) -> dict[str, Any] | None:
    """The options the command that started the study in ``folder`` was given, from its
    journal's header (None: no journal, or one written before options were kept)."""
    path = Path(folder) / NAME
    try:
        with open(path) as f:
            header = json.loads(f.readline())
    except (OSError, json.JSONDecodeError):
        return None
    options = header.get("options") if isinstance(header, dict) else None
    return options if isinstance(options, dict) else None


class Journal:
    """The finished jobs of one study in ``folder``; ``resume`` keeps what an earlier run wrote."""

    def __init__(
        self,
        folder: Path,
        study: str,
        jobs: list[Any],
        *,
        resume: bool,
        options: dict[str, Any] | None = None,
    ):
        self.path = Path(folder) / NAME
        self.jobs = jobs
        self._keys = [_key(j) for j in jobs]
        digest = hashlib.sha256("\n".join(self._keys).encode()).hexdigest()
        self.header: dict[str, Any] = {"study": study, "jobs": len(jobs), "digest": digest}
        if options is not None:  # the command's options, which a resume takes from here
            self.header["options"] = options
        self.done: dict[int, Any] = {}
        if resume:
            self._read()
        else:
            self._write_line(self.header, mode="w")

    def _read(self) -> None:
        if not self.path.is_file():
            raise ConfigError("holds no journal of finished jobs to resume", source=str(self.path))
        lines = self.path.read_text().split("\n")
        try:
            header = json.loads(lines[0])
        except json.JSONDecodeError:
            raise ConfigError("is not a study journal", source=str(self.path)) from None
        if _study_of(header) != _study_of(self.header):
            raise ConfigError(
                f"was written for another study ({header.get('study')}, {header.get('jobs')} "
                f"jobs): resume with the same spec and options",
                source=str(self.path),
            )
        index = {k: i for i, k in enumerate(self._keys)}
        for line in lines[1:]:
            try:
                entry = json.loads(line)
            except json.JSONDecodeError:
                continue  # the torn last line of a killed run (or the final newline)
            k = index.get(_key(entry["job"]))
            if k is not None:
                self.done[k] = entry["result"]

    def _write_line(self, obj: Any, mode: str = "a") -> None:
        self._write_text(json.dumps(obj), mode)

    def _write_text(self, line: str, mode: str = "a") -> None:
        with open(self.path, mode) as f:
            f.write(line + "\n")
            f.flush()
            os.fsync(f.fileno())

    def pending(self) -> list[int]:
        """Indexes of the jobs not finished yet."""
        return [k for k in range(len(self.jobs)) if k not in self.done]

    def record(self, k: int, result: Any) -> None:
        """Write down that job ``k`` finished with ``result`` (JSON-safe data).

        The result is kept as it reads back from JSON, so that a fresh and a resumed run
        assemble their tables from the same data.
        """
        # the job's identity only: where its map file lies (``_path``) stays off the disk, so
        # that a journal holds no path of the machine that wrote it
        line = json.dumps({"job": _identity(self.jobs[k]), "result": result}, default=_plain)
        self._write_text(line)
        self.done[k] = json.loads(line)["result"]

    def results(self) -> list[Any]:
        """Every job's result, in the jobs' order (all must be finished)."""
        return [self.done[k] for k in range(len(self.jobs))]
