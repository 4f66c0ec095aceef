"""Checkpoint and resume: a learner's whole training state in one model file.

A checkpoint is a model file (:mod:`rbfnav.learning.model`) whose metadata also holds
the learner's training state (:meth:`rbfnav.TDLearner.training_state`: the
generator's state, the episode records and the robot's memory) and the number
of episodes planned. Resuming from it continues bit for bit where it was
taken. ``rbfnav train`` and :class:`rbfnav.PRBFAgent` both save and resume
through here.
"""

from __future__ import annotations

import csv
import io
from dataclasses import fields
from pathlib import Path
from typing import Any, NamedTuple

from ..errors import ModelError
from ..files import atomic_write
from .learner import Episode, TDLearner
from .model import Model, load_model, planning_memory, save_model

#: The columns of ``episodes.csv``, one row per training episode: the fields of :class:`Episode`.
EPISODE_COLUMNS = tuple(f.name for f in fields(Episode))


class Resumed(NamedTuple):
    """A learner read back from a checkpoint."""

    learner: TDLearner
    planned: int
    """Episodes the run was planned for (at least those done)."""
    meta: dict[str, Any]
    """The checkpoint's metadata (its training state included)."""


def save_checkpoint(
    learner: TDLearner, path: str | Path, *, planned: int, meta: dict[str, Any] | None = None
) -> None:
    """Write ``learner`` with its training state to ``path`` (atomically); ``meta`` is kept beside it."""
    m = {**(meta or {}), "episodes": learner.episodes_done, "seed": learner.seed}
    m["training"] = {**learner.training_state(), "planned": planned}
    save_model(
        Model(learner.world, learner.config, learner.prbf, m, planning_memory(learner)), path
    )


def load_checkpoint(path: str | Path) -> Resumed:
    """The learner of a checkpoint written by :func:`save_checkpoint`; a bad file is a :class:`ModelError`."""
    model = load_model(path)
    state = model.meta.get("training")
    if not isinstance(state, dict):
        raise ModelError("not a checkpoint: the file holds no training state", source=str(path))
    try:
        learner = TDLearner.resume(model.world, model.config, model.prbf, state)
        planned = max(int(state.get("planned", learner.episodes_done)), learner.episodes_done)
    except (KeyError, TypeError, ValueError, IndexError) as exc:
        raise ModelError(f"corrupt checkpoint: {exc}", source=str(path)) from None
    return Resumed(learner, planned, model.meta)


def episodes_csv(records: list[Episode]) -> bytes:
    """The episode records as CSV text (:data:`EPISODE_COLUMNS`; success as 0/1)."""
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(EPISODE_COLUMNS)
    for r in records:
        row = r.as_row()
        row["success"] = int(row["success"])
        writer.writerow([row[c] for c in EPISODE_COLUMNS])
    return buf.getvalue().encode()


def write_episodes(path: str | Path, records: list[Episode]) -> None:
    """Write ``episodes.csv`` atomically."""
    text = episodes_csv(records)
    atomic_write(path, lambda f: f.write(text))
