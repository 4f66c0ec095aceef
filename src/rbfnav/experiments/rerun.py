"""Replay a model's training, episode by episode, for the learning animation.

Training is deterministic, so re-running it from the model's map,
configuration and seed gives the same episodes and, at the end, the same
weights; :func:`rerun_training` checks that it does.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ModelError
from ..learning.learner import Episode, TDLearner
from ..learning.model import Model


@dataclass
class Frame:
    """One episode of the rerun and the value function after it."""

    record: Episode
    path: np.ndarray
    value: np.ndarray
    """V(x) on the frame grid, after the episode."""


def rerun_training(
    model: Model, *, every: int = 1, grid: int = 90, progress_bar: bool = False
) -> tuple[list[Frame], np.ndarray, np.ndarray]:
    """Re-run the model's training; a frame every ``every`` episodes. Returns frames and the grid's X, Y."""
    seed = model.meta.get("seed")
    episodes = model.meta.get("episodes")
    if not isinstance(seed, int) or not isinstance(episodes, int):
        raise ModelError("the model does not record the seed and episodes it was trained with")
    learner = TDLearner(model.world, model.config, seed=seed)
    xmin, ymin, xmax, ymax = model.world.view_bounds()
    X, Y = np.meshgrid(np.linspace(xmin, xmax, grid), np.linspace(ymin, ymax, grid))
    frames: list[Frame] = []

    def keep(record: Episode, path: np.ndarray) -> None:
        if record.episode % every == 0 or record.episode == episodes - 1:
            frames.append(Frame(record, path[:: max(1, len(path) // 2000)], learner.prbf(X, Y)))

    learner.learn(episodes, callback=keep, progress_bar=progress_bar)
    # within rounding, not bit for bit: a model trained on another machine differs in the last
    # bits (docs/reliability.md), a tampered or foreign one by far more
    if not np.allclose(learner.prbf.weights, model.prbf.weights, rtol=1e-9, atol=1e-12):
        raise ModelError(
            "rerunning the training did not reproduce the model's weights "
            "(trained by another version of rbfnav?)"
        )
    return frames, X, Y
