"""Training a learner into a folder: the checkpoint cadence, Ctrl-C and SIGTERM, resuming, and the
model at the end. ``rbfnav train`` is this and its messages.

A :class:`Trainer` owns a :class:`rbfnav.TDLearner`, the folder it writes and the episodes
planned. :meth:`Trainer.run` trains to the plan; a checkpoint (``checkpoint.npz`` with
``episodes.csv`` beside it) is written every ``checkpoint_every`` episodes and at the end, and
``model.npz`` when the plan is done. SIGINT and SIGTERM, any number of them, let the episode in
progress finish, then the checkpoint is written and :meth:`Trainer.run` returns with
``interrupted`` set; :meth:`Trainer.resume` continues such a run bit for bit.
"""

from __future__ import annotations

import signal
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .. import __version__, interrupts
from ..errors import ConfigError
from .learner import Episode, TDLearner
from .model import Model, planning_memory, save_model
from .training import load_checkpoint, save_checkpoint, write_episodes

#: The files a training folder holds.
CHECKPOINT, EPISODES, MODEL = "checkpoint.npz", "episodes.csv", "model.npz"


@dataclass
class Outcome:
    """What one :meth:`Trainer.run` did."""

    records: list[Episode]
    """The episodes it trained."""
    interrupted: bool
    """True when a signal stopped it before the plan (the checkpoint is written)."""


class Trainer:
    """Train ``learner`` into the folder ``out`` until ``planned`` episodes are done in all.

    ``checkpoint_every``: episodes between checkpoints (0: only at the end or on a signal).
    ``map_name``: what the files record as the map (a built-in name or the path given).
    """

    def __init__(
        self,
        learner: TDLearner,
        out: str | Path,
        planned: int,
        *,
        checkpoint_every: int = 0,
        map_name: str | None = None,
    ):
        if planned < learner.episodes_done:
            raise ConfigError(
                f"{planned} episodes planned, {learner.episodes_done} already done",
                field="episodes",
            )
        if checkpoint_every < 0:
            raise ConfigError("must be >= 0", field="checkpoint_every")
        self.learner = learner
        self.out = Path(out)
        self.planned = int(planned)
        self.checkpoint_every = int(checkpoint_every)
        self.map_name = map_name if map_name is not None else learner.world.name

    @classmethod
    def resume(
        cls,
        folder: str | Path,
        *,
        out: str | Path | None = None,
        episodes: int | None = None,
        checkpoint_every: int = 0,
    ) -> Trainer:
        """The run whose checkpoint is in ``folder``, continued into ``out`` (``folder`` by
        default); ``episodes``: this many more than it has done (else its own plan)."""
        learner, planned, meta = load_checkpoint(Path(folder) / CHECKPOINT)
        if episodes is not None:
            planned = learner.episodes_done + episodes
        return cls(
            learner,
            folder if out is None else out,
            planned,
            checkpoint_every=checkpoint_every,
            map_name=meta.get("map", learner.world.name),
        )

    @property
    def complete(self) -> bool:
        """Whether the planned episodes are done."""
        return self.learner.episodes_done >= self.planned

    def checkpoint(self) -> None:
        """Write ``episodes.csv``, then ``checkpoint.npz`` (both atomically): a checkpoint on
        disk always has its table beside it, and a kill between the two leaves the table ahead,
        which a resumed run rewrites whole from the checkpoint's records."""
        self.out.mkdir(parents=True, exist_ok=True)
        write_episodes(self.out / EPISODES, self.learner.history)
        save_checkpoint(
            self.learner,
            self.out / CHECKPOINT,
            planned=self.planned,
            meta={"map": self.map_name, "rbfnav": __version__},
        )

    def save_model(self) -> Path:
        """Write ``model.npz``: the weights, configuration and map, and the obstacle memory when
        the greedy rollouts plan on it."""
        learner = self.learner
        meta = {
            "episodes": learner.episodes_done,
            "seed": learner.seed,
            "map": self.map_name,
            "rbfnav": __version__,
        }
        path = self.out / MODEL
        model = Model(learner.world, learner.config, learner.prbf, meta, planning_memory(learner))
        save_model(model, path)
        return path

    def run(
        self,
        *,
        progress_bar: bool = False,
        callback: Callable[[Episode, np.ndarray], bool | None] | None = None,
    ) -> Outcome:
        """Train to the plan: a checkpoint every ``checkpoint_every`` episodes and at the end,
        then ``model.npz``. ``callback(record, path)`` runs after each episode; False from it
        stops training as a signal does (the checkpoint is written, no model)."""
        self.out.mkdir(parents=True, exist_ok=True)
        learner = self.learner
        stop: list[Any] = []

        def after_episode(record: Episode, path: np.ndarray) -> bool:
            if callback is not None and callback(record, path) is False:
                stop.append("callback")
            if self.checkpoint_every and learner.episodes_done % self.checkpoint_every == 0:
                self.checkpoint()
            return not stop

        # any number of signals: the episode in progress ends, then the checkpoint is written
        previous = {
            s: signal.signal(s, lambda signum, frame: stop.append(signum))
            for s in interrupts.SIGNALS
        }
        try:
            records = learner.learn(
                self.planned - learner.episodes_done,
                progress_bar=progress_bar,
                callback=after_episode,
            )
            self.checkpoint()  # still under the flag handlers: a signal now cannot cut it
        finally:
            for s, handler in previous.items():
                signal.signal(s, handler)
        if not stop:
            self.save_model()
        return Outcome(records, bool(stop))
