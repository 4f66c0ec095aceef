"""An agent with Stable-Baselines3's shape over the paper's learner: learn, predict, save, load.

``PRBFAgent("paper-fig3").learn(100)`` trains the PRBF value function exactly
as ``rbfnav train`` does (the same :class:`rbfnav.TDLearner`), and
``predict(obs)`` gives the greedy heading as an action of the Gymnasium
environment, so the agent and deep-RL agents can be run on the same task.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from . import kernels, robot
from .config import Config, from_mapping
from .envs import observed_position
from .errors import ModelError
from .learner import Episode, TDLearner
from .maps import load_map
from .model import Model, load_model, save_model
from .world import World


class PRBFAgent:
    """The paper's learner (Pluciński, section 3, eq. 6) behind an SB3-like API.

    ``env_or_map`` is a built-in map name, a map file, a :class:`rbfnav.World`,
    or an ``rbfnav`` Gymnasium environment (whose map, parameters and action
    space it then uses). ``config`` are fields of :class:`rbfnav.Config`.
    """

    def __init__(self, env_or_map: Any, seed: int | None = None, **config: Any):
        env = getattr(env_or_map, "unwrapped", None)
        if env is not None and hasattr(env, "world"):
            world, base = env.world, env.config
            discrete, n_headings = bool(env.discrete), int(env.n_headings)
        else:
            world = env_or_map if isinstance(env_or_map, World) else load_map(env_or_map)
            base, discrete, n_headings = Config(), False, 8
        learner = TDLearner(world, from_mapping(config, base, source="agent"), seed=seed)
        self._attach(learner, discrete, n_headings)

    def _attach(self, learner: TDLearner, discrete: bool, n_headings: int) -> None:
        self.learner = learner
        self.discrete, self.n_headings = discrete, n_headings
        self._prm = robot.params(learner.world, learner.config)
        self._geo = robot.geometry(learner.world, learner.config)
        self._near = kernels.gather_buffer(self._geo)
        self._memory = kernels.new_memory(0, learner.config.n_candidates)
        self._scratch = np.empty((3, 2 * learner.prbf.window + 1))

    @property
    def world(self) -> World:
        return self.learner.world

    @property
    def config(self) -> Config:
        return self.learner.config

    def learn(
        self,
        total_episodes: int,
        progress_bar: bool = True,
        callback: Callable[[Episode, np.ndarray], bool | None] | None = None,
    ) -> PRBFAgent:
        """Train for ``total_episodes`` more episodes; ``callback(record, path)`` returning False stops."""
        self.learner.learn(total_episodes, progress_bar=progress_bar, callback=callback)
        return self

    def _position(self, obs: np.ndarray) -> tuple[float, float]:
        x, y = observed_position(self.world, obs)
        return float(x), float(y)

    def _action(self, heading: float):
        if self.discrete:
            return round(heading / (2 * math.pi) * self.n_headings) % self.n_headings
        a = math.remainder(heading, 2 * math.pi) / math.pi
        return np.array([min(1.0, max(-1.0, a))], dtype=np.float32)

    def predict(self, obs: np.ndarray, deterministic: bool = True):
        """The greedy action for an observation (or a batch of them); returns (action, None)."""
        obs = np.asarray(obs)
        if obs.ndim == 2:
            actions = [self.predict(o, deterministic)[0] for o in obs]
            return np.stack(actions) if not self.discrete else np.array(actions), None
        x, y = self._position(obs)
        prbf = self.learner.prbf
        heading = kernels.choose_heading(
            x, y, 0.0, prbf.weights, prbf.net, self._geo, self._prm, self._scratch, self._near,
            self._memory,
        )  # fmt: skip
        return self._action(heading), None

    def save(self, path: str | Path) -> None:
        """Write the agent (weights, configuration, map and training state) to ``path`` (.npz)."""
        meta = {
            "episodes": self.learner.episodes_done, "seed": self.learner.seed,
            "agent": {"discrete": self.discrete, "n_headings": self.n_headings},
            "training": {**self.learner.training_state(), "planned": self.learner.episodes_done},
        }  # fmt: skip
        save_model(Model(self.world, self.config, self.learner.prbf, meta), path)

    @classmethod
    def load(cls, path: str | Path) -> PRBFAgent:
        """Read an agent written by :meth:`save` (or any model file with a training state)."""
        model = load_model(path)
        state = model.meta.get("training")
        if not isinstance(state, dict):
            raise ModelError("the file holds no training state to continue from", source=str(path))
        spec = model.meta.get("agent", {})
        agent = cls.__new__(cls)
        agent._attach(
            TDLearner.resume(model.world, model.config, model.prbf, state),
            bool(spec.get("discrete", False)), int(spec.get("n_headings", 8)),
        )  # fmt: skip
        return agent
