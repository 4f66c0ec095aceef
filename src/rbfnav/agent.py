"""An agent shaped like Stable-Baselines3's over the paper's learner: learn, predict, save, load.

``PRBFAgent(env).learn(total_timesteps=5000)`` trains the PRBF value
function exactly as ``rbfnav train`` does (the same :class:`rbfnav.TDLearner`),
counting environment steps as SB3 does (one environment step of
:class:`rbfnav.NavigationEnv` is one learning step), and
``predict(obs)`` gives the greedy heading as an action of the Gymnasium
environment, so a loop written for an SB3 model runs unchanged with it.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from .config import Config, from_mapping
from .envs import observed_position
from .errors import ConfigError
from .learner import Episode, TDLearner
from .maps import load_map
from .progress import bar as progress_bar_of
from .training import load_checkpoint, save_checkpoint
from .world import World


class PRBFAgent:
    """The paper's learner behind SB3's API (M. Pluciński, "Some improvements in the reinforcement
    learning of a mobile robot": a PRBF value function learned by TD, eq. 6, with greedy steering).

    ``env`` is an ``rbfnav`` Gymnasium environment (whose map, parameters and
    action space the agent then uses), a built-in map name, a map file or a
    :class:`rbfnav.World`. ``config`` are fields of :class:`rbfnav.Config`
    over the environment's. ``seed`` seeds the learner's one generator.

    Unlike SB3's agents, this one learns from whole episodes that it runs
    itself (the paper's section 3, with the reflex or bypass inside), not
    from the environment's steps; the environment gives it the task and the
    action space its predictions are for.
    """

    def __init__(self, env: Any, seed: int | None = None, **config: Any):
        world, base, env_obj = _task(env)
        learner = TDLearner(world, from_mapping(config, base, source="agent"), seed=seed)
        self._setup(learner, env_obj)

    def _setup(self, learner: TDLearner, env: Any) -> None:
        self.learner = learner
        #: Environment steps (learning steps) of training so far, as SB3 counts them.
        self.num_timesteps = sum(r.learning_steps for r in learner.history)
        self.env = None
        self.discrete, self.n_headings = False, 8
        if env is not None:
            self.set_env(env)

    @classmethod
    def from_learner(cls, learner: TDLearner, env: Any = None) -> PRBFAgent:
        """An agent over an existing learner (its weights, memory and generator, shared)."""
        agent = cls.__new__(cls)
        agent._setup(learner, env)
        return agent

    @property
    def world(self) -> World:
        return self.learner.world

    @property
    def config(self) -> Config:
        return self.learner.config

    # --- SB3's API --------------------------------------------------------------------
    def learn(
        self,
        total_timesteps: int,
        callback: Callable[[Episode, np.ndarray], bool | None] | None = None,
        progress_bar: bool = False,
        reset_num_timesteps: bool = True,
    ) -> PRBFAgent:
        """Train until ``num_timesteps`` reaches ``total_timesteps`` environment (learning) steps.

        As in SB3, ``reset_num_timesteps`` restarts the count (the weights go
        on learning either way) and, when False, ``total_timesteps`` more are
        run. Episodes are whole: the last one may run past the total, as SB3's
        PPO finishes its rollout. ``callback(record, path)`` runs after each
        episode; returning False stops training.
        """
        if total_timesteps < 0:
            raise ConfigError(f"must be >= 0, got {total_timesteps}", field="total_timesteps")
        if reset_num_timesteps:
            self.num_timesteps = 0
        else:
            total_timesteps += self.num_timesteps
        bar = progress_bar_of(
            total=total_timesteps,
            initial=min(self.num_timesteps, total_timesteps),
            desc="training",
            unit="step",
            disable=not progress_bar,
        )
        try:
            while self.num_timesteps < total_timesteps:
                record, path = self.learner.episode()
                self.num_timesteps += record.learning_steps
                bar.update(min(self.num_timesteps, total_timesteps) - bar.n)
                if callback is not None and callback(record, path) is False:
                    break
        finally:
            bar.close()
        return self

    def predict(
        self,
        observation: np.ndarray,
        state: Any = None,
        episode_start: np.ndarray | None = None,
        deterministic: bool = False,
    ) -> tuple[Any, Any]:
        """The greedy action for an observation (or a batch of them); returns ``(action, state)``.

        The policy is greedy to V (section 3), so ``deterministic`` changes
        nothing; ``state`` and ``episode_start`` (of recurrent policies) are
        passed through.
        """
        obs = np.asarray(observation)
        if obs.ndim == 2:
            actions = [self.predict(o)[0] for o in obs]
            return (np.array(actions) if self.discrete else np.stack(actions)), state
        x, y = observed_position(self.world, obs)
        return self._action(self.learner.sim.heading_at(float(x), float(y))), state

    def get_env(self) -> Any:
        """The environment the agent acts in (None when it was made from a map)."""
        return self.env

    def set_env(self, env: Any) -> None:
        """Act in ``env``: an ``rbfnav`` environment on the same map; its action space is taken."""
        inner = getattr(env, "unwrapped", env)
        if not hasattr(inner, "world") or not hasattr(inner, "discrete"):
            raise ConfigError(
                "needs an rbfnav environment (rbfnav/Navigation-v0 or "
                "rbfnav/NavigationDiscrete-v0)",
                field="env",
            )
        w = inner.world
        if w.bounds != self.world.bounds or w.target != self.world.target:
            raise ConfigError(
                f"the environment's map ({w.name}) is not the agent's ({self.world.name})",
                field="env",
            )
        self.env = env
        self.discrete, self.n_headings = bool(inner.discrete), int(inner.n_headings)

    def save(self, path: str | Path) -> None:
        """Write the agent (weights, configuration, map and training state) to ``path`` (.npz)."""
        meta = {
            "agent": {
                "discrete": self.discrete,
                "n_headings": self.n_headings,
                "num_timesteps": self.num_timesteps,
            }
        }
        save_checkpoint(self.learner, path, planned=self.learner.episodes_done, meta=meta)

    @classmethod
    def load(cls, path: str | Path, env: Any = None) -> PRBFAgent:
        """Read an agent written by :meth:`save` (or any checkpoint); ``env`` as in :meth:`set_env`."""
        learner, _, meta = load_checkpoint(path)
        agent = cls.from_learner(learner)
        spec = meta.get("agent", {})
        agent.discrete, agent.n_headings = (
            bool(spec.get("discrete", False)),
            int(spec.get("n_headings", 8)),
        )
        agent.num_timesteps = int(spec.get("num_timesteps", agent.num_timesteps))
        if env is not None:
            agent.set_env(env)
        return agent

    # --- actions ---------------------------------------------------------------------
    def _action(self, heading: float):
        if self.discrete:
            return round(heading / (2 * math.pi) * self.n_headings) % self.n_headings
        a = math.remainder(heading, 2 * math.pi) / math.pi
        return np.array([min(1.0, max(-1.0, a))], dtype=np.float32)


def _task(env: Any) -> tuple[World, Config, Any]:
    """The world, the base configuration and the environment (or None) of ``env``."""
    inner = getattr(env, "unwrapped", None)
    if inner is not None and hasattr(inner, "world"):
        return inner.world, inner.config, env
    world = env if isinstance(env, World) else load_map(env)
    return world, Config(), None
