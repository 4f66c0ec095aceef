"""The peers benchmark: deep-RL agents, the paper's learner and map-knowing planners on one criterion.

Every contender is judged by the reproduction's criterion
(:class:`rbfnav.experiments.protocol.Criterion`: success rate >= 0.95 and
median path ratio <= 1.25 over the same 100 seeded evaluation starts),
evaluated periodically while it learns, and the benchmark reports the
environment steps spent until the criterion was first met:

* Stable-Baselines3's PPO and SAC on ``rbfnav/Navigation-v0`` and DQN on
  ``rbfnav/NavigationDiscrete-v0`` (:class:`SB3Peer`), with the library's
  defaults, evaluated every ``sb3_eval_every`` environment steps by a
  deterministic greedy rollout from each start;
* the paper's learner and its improvements (:class:`OurLearner`), evaluated
  every ``criterion.eval_every`` episodes exactly as the reproduction does,
  its steps counted as *learning steps* (one learning step is one step of
  the environment, so both are in the same unit);
* geodesic descent and the potential field (:class:`MapBaseline`), which know
  the map and do not learn: one evaluation, 0 steps.

``run_peers`` writes one JSON file per (map, contender, seed) into
``OUT/runs/`` and reuses a file whose settings match, then ``summary.json``
and ``summary.md``. Adding a contender is one entry in :func:`default_contenders`
(or ``--ours NAME=CONFIG.yaml`` on the command line).
"""

from __future__ import annotations

import hashlib
import importlib.util
import json
import math
import re
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any, ClassVar

import numpy as np
from tqdm.auto import tqdm

from .. import replanner
from ..config import Config, load_config, load_preset
from ..errors import ConfigError
from ..evaluation import (
    Evaluation,
    Rollout,
    drive_planner,
    evaluate_planner,
    geodesic,
)
from ..io import atomic_write
from ..learner import TDLearner
from ..maps import builtin_names, builtin_path, load_map
from ..sim import Simulation
from ..starts import FreeSpace
from ..world import World
from .protocol import Criterion, check, criterion_starts, finite_median, full_evaluation, summarise

FORMAT = 1
"""Version of the result files' layout; a file of another version is recomputed."""

_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.+-]*$")


@dataclass(frozen=True)
class PeerSettings:
    """How every contender is measured (the same for all of them)."""

    criterion: Criterion = field(default_factory=Criterion)
    """The reproduction's criterion: thresholds, evaluation starts and their seed, and
    ``eval_every`` (episodes between evaluations of our learner). ``max_episodes`` is not
    used: each contender's budget is in environment steps."""
    sb3_eval_every: int = 5000
    """Environment steps between evaluations of a Stable-Baselines3 agent."""
    eval_chunk: int = 10
    """Evaluation rollouts run side by side (one batched forward pass per step); does not change
    any result, only the speed."""
    torch_threads: int = 1
    """Threads torch may use (the machine is shared: one core per run)."""
    progress_bar: bool = True
    """Show progress bars (on stderr)."""

    def key(self) -> dict[str, Any]:
        """The settings that can change a result (cache key)."""
        return {"criterion": self.criterion.to_dict(), "sb3_eval_every": self.sb3_eval_every}


@dataclass
class PeerRun:
    """One contender on one map with one seed, measured against the criterion."""

    contender: str
    """The contender's name."""
    kind: str
    """``sb3``, ``ours`` or ``baseline``."""
    map: str
    """The map's label."""
    seed: int
    """Training seed (0 for the baselines, which do not learn)."""
    budget: int
    """Environment (learning) steps after which the run stops if it has not met the criterion."""
    steps_to_criterion: int | None
    """Environment steps until the first evaluation that met the criterion; None = not reached."""
    steps: int
    """Environment steps taken in all (evaluation rollouts not counted)."""
    episodes: int
    """Training episodes begun (the last one may be unfinished when the run stops)."""
    seconds: float
    """Wall time of the whole run, evaluations included."""
    eval_seconds: float
    """Wall time spent in the evaluations."""
    success_rate: float | None
    """Success rate of the last evaluation (over the rollouts that ran)."""
    path_ratio_median: float | None
    """Median path ratio of the last evaluation's successful rollouts."""
    complete: bool
    """False when the last evaluation stopped early, the criterion being out of reach."""
    curve: list[list] = field(default_factory=list)
    """Every evaluation: [steps, success rate, median path ratio, complete, met]."""
    sim_steps: int = 0
    """Simulation steps of the robot in training (ten per environment step, more when the reflex or
    the bypass ran inside one); 0 for the baselines."""
    metres: float = 0.0
    """Metres the robot drove in training until the criterion was met (or in all, if it was not);
    0 where not recorded."""
    key: dict = field(default_factory=dict)
    """Everything the result depends on: a cached file is reused only if its key matches."""

    @property
    def reached(self) -> bool:
        return self.steps_to_criterion is not None

    @property
    def train_seconds(self) -> float:
        """Wall time spent learning (evaluations excluded)."""
        return self.seconds - self.eval_seconds

    @classmethod
    def begin(cls, contender: str, kind: str, map_label: str, seed: int, budget: int) -> PeerRun:
        """A run that has taken no step yet."""
        return cls(
            contender, kind, map_label, seed, budget, None, 0, 0, 0.0, 0.0, None, None, False
        )

    @classmethod
    def evaluated(
        cls,
        contender: str,
        kind: str,
        map_label: str,
        seed: int,
        judged: tuple[bool, float, float | None, bool],
        seconds: float,
    ) -> PeerRun:
        """A contender that does not learn: one evaluation, ``judged`` = (met, success rate,
        median path ratio, complete), that took ``seconds``."""
        met, rate, ratio, complete = judged
        return cls(
            contender,
            kind,
            map_label,
            seed,
            0,
            0 if met else None,
            0,
            0,
            seconds,
            seconds,
            rate,
            ratio,
            complete,
            [[0, rate, ratio, complete, met]],
        )

    def finish(self, t0: float) -> PeerRun:
        """Take the last evaluation's figures and the wall time since ``t0``; returns the run."""
        last = self.curve[-1]
        self.success_rate, self.path_ratio_median, self.complete = last[1], last[2], last[3]
        self.seconds = time.perf_counter() - t0
        return self

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> PeerRun:
        return cls(**data)


# --- evaluating a policy that acts through the environment ---------------------------------------


Policy = Callable[[np.ndarray], Sequence[Any]]
"""A batch of observations (n, 4) to n actions of the environment."""


def _reset_seed(eval_seed: int, k: int) -> int:
    """The environment seed of evaluation rollout ``k`` (the reflex's random turns)."""
    return int(np.random.SeedSequence([eval_seed, k, 0xE7A1]).generate_state(1)[0])


class EnvEvaluator:
    """Greedy rollouts through ``rbfnav`` environments from fixed starts, judged by a criterion.

    Rollout ``k`` resets its environment with ``options={"start": starts[k]}``
    and a seed made from ``(criterion.eval_seed, k)``; success is
    ``terminated`` and the path ratio is ``info["path_length"]`` over the
    start's geodesic. As :func:`rbfnav.experiments.protocol.check` does, the
    rollouts are judged in order and the evaluation stops at the one that puts
    the criterion out of reach. ``chunk`` rollouts run side by side, which
    changes nothing but the speed.
    """

    def __init__(
        self,
        world: World,
        env_id: str,
        criterion: Criterion,
        env_kwargs: dict[str, Any] | None = None,
        chunk: int = 10,
        starts: list[tuple[float, float]] | None = None,
    ):
        import gymnasium as gym

        self.criterion = criterion
        self.envs = [
            gym.make(env_id, map=world, **(env_kwargs or {})) for _ in range(max(1, chunk))
        ]
        config = self.envs[0].unwrapped.config
        if starts is None:
            starts = criterion_starts(world, config, criterion)
        self.starts = starts
        geo = geodesic(world, config.robot_radius if criterion.optimum == "body" else 0.0)
        self.geodesics = [geo(*s) for s in self.starts]

    def rollouts(
        self, policy: Policy, *, early_stop: bool = True
    ) -> tuple[list[tuple[bool, float]], bool]:
        """(success, path ratio) per rollout that ran, and whether all of them ran."""
        c = self.criterion
        n = len(self.starts)
        done: list[tuple[bool, float]] = []
        failures = slow = 0
        slow_ratio, max_slow = c.early_stop
        for c0 in range(0, n, len(self.envs)):
            ks = list(range(c0, min(n, c0 + len(self.envs))))
            obs = np.stack(
                [
                    self.envs[j].reset(
                        seed=_reset_seed(c.eval_seed, k), options={"start": list(self.starts[k])}
                    )[0]
                    for j, k in enumerate(ks)
                ]
            )
            ends: list[tuple[bool, float] | None] = [None] * len(ks)
            live = list(range(len(ks)))
            while live:
                actions = policy(obs[live])
                still = []
                for j, action in zip(live, actions, strict=True):
                    o, _, terminated, truncated, info = self.envs[j].step(action)
                    if terminated or truncated:
                        ends[j] = (bool(terminated), float(info["path_length"]))
                    else:
                        obs[j] = o
                        still.append(j)
                live = still
            for j, k in enumerate(ks):
                success, length = ends[j]  # type: ignore[misc]
                g = self.geodesics[k]
                ratio = length / g if success and g > 0 else math.nan
                done.append((success, ratio))
                failures += not success
                slow += bool(success and ratio > slow_ratio)
                hopeless = failures > c.max_failures or slow > max_slow
                if early_stop and hopeless and k + 1 < n:
                    return done, False
        return done, True

    def __call__(
        self, policy: Policy, *, early_stop: bool = True
    ) -> tuple[bool, float, float | None, bool]:
        """Evaluate ``policy``: (met, success rate, median path ratio, complete), judged by the
        criterion as ``check`` judges (the median as the criterion takes it; None when infinite)."""
        done, complete = self.rollouts(policy, early_stop=early_stop)
        rollouts = [
            Rollout(tuple(self.starts[k]), s, 0, math.nan, self.geodesics[k], r, math.nan)
            for k, (s, r) in enumerate(done)
        ]
        check = self.criterion.judge(Evaluation(rollouts, [], complete))
        return check.met, check.success_rate, check.path_ratio_median, complete

    def close(self) -> None:
        for env in self.envs:
            env.close()


# --- the contenders --------------------------------------------------------------------------


def _bar(settings: PeerSettings, **kwargs: Any) -> tqdm:
    """A progress bar that writes rarely when stderr is not a terminal (a log file)."""
    tty = sys.stderr.isatty()
    return tqdm(disable=not settings.progress_bar, mininterval=0.5 if tty else 60.0, **kwargs)


@dataclass(frozen=True)
class SB3Peer:
    """A Stable-Baselines3 algorithm with ``MlpPolicy`` on an ``rbfnav`` environment."""

    name: str
    """The contender's name in the results."""
    algo: str
    """``PPO``, ``SAC`` or ``DQN`` (any class of ``stable_baselines3`` with that name)."""
    env_id: str
    """The Gymnasium id: ``rbfnav/Navigation-v0`` or ``rbfnav/NavigationDiscrete-v0``."""
    budget: int
    """Environment steps after which a run that has not met the criterion stops."""
    hyperparameters: dict[str, Any] = field(default_factory=dict)
    """Arguments for the algorithm's constructor; empty = the library's defaults."""
    env_kwargs: dict[str, Any] = field(default_factory=dict)
    """Arguments for the environment (fields of :class:`rbfnav.Config`); empty = its defaults."""

    kind: ClassVar[str] = "sb3"

    def spec(self) -> dict[str, Any]:
        """The contender as plain data (part of the cache key)."""
        return {
            "name": self.name,
            "kind": self.kind,
            "algo": self.algo,
            "env_id": self.env_id,
            "budget": self.budget,
            "hyperparameters": dict(self.hyperparameters),
            "env_kwargs": dict(self.env_kwargs),
        }

    def run(self, world: World, seed: int, settings: PeerSettings) -> PeerRun:
        """Train with ``seed`` until the criterion is met or the budget is spent."""
        import gymnasium as gym
        import stable_baselines3
        import torch
        from stable_baselines3.common.callbacks import BaseCallback

        torch.set_num_threads(settings.torch_threads)
        t0 = time.perf_counter()
        every = settings.sb3_eval_every
        evaluator = EnvEvaluator(
            world, self.env_id, settings.criterion, self.env_kwargs, settings.eval_chunk
        )
        env = gym.make(self.env_id, map=world, **self.env_kwargs)
        env.reset(seed=seed)
        algo = getattr(stable_baselines3, self.algo)
        model = algo("MlpPolicy", env, seed=seed, device="cpu", verbose=0, **self.hyperparameters)
        run = PeerRun.begin(self.name, self.kind, world.name, seed, self.budget)
        bar = _bar(
            settings,
            total=self.budget,
            desc=f"{self.name} {world.name} seed {seed}",
            unit="step",
            leave=False,
        )

        def policy(obs: np.ndarray):
            return model.predict(obs, deterministic=True)[0]

        budget = self.budget
        ended = [True]  # whether the last step ended an episode

        class Stopper(BaseCallback):
            def _on_step(self) -> bool:
                steps = self.num_timesteps
                dones = np.asarray(self.locals.get("dones", [False]))
                run.sim_steps += sum(
                    int(i.get("sim_steps", 0)) for i in self.locals.get("infos", [])
                )
                run.episodes += int(ended[0])  # this step began an episode
                ended[0] = bool(dones.any())
                if steps % 1000 == 0:
                    bar.update(steps - bar.n)
                if steps % every and steps < budget:
                    return True
                te = time.perf_counter()
                met, rate, ratio, complete = evaluator(policy)
                run.eval_seconds += time.perf_counter() - te
                run.curve.append([steps, rate, ratio, complete, met])
                bar.set_postfix(success=f"{rate:.2f}", refresh=False)
                if met:
                    run.steps_to_criterion = steps
                return not met and steps < budget

        try:
            model.learn(total_timesteps=self.budget, callback=Stopper())
        finally:
            bar.close()
            evaluator.close()
            env.close()
        run.steps = int(model.num_timesteps)
        return run.finish(t0)


@dataclass(frozen=True)
class OurLearner:
    """The paper's learner (:class:`rbfnav.TDLearner`) with some fields of :class:`rbfnav.Config` changed."""

    name: str
    """The contender's name in the results."""
    config: dict[str, Any] = field(default_factory=dict)
    """Fields of :class:`rbfnav.Config` that differ from the defaults."""
    budget: int = 300_000
    """Learning steps after which a run that has not met the criterion stops."""
    eval_every: int | None = None
    """Episodes between evaluations (None: the criterion's ``eval_every``); 1 for a learner whose
    check is cheap, so that the protocol sets no floor on its episodes to criterion."""

    kind: ClassVar[str] = "ours"

    def full_config(self) -> Config:
        return Config().replace(**self.config)

    def spec(self) -> dict[str, Any]:
        """The contender as plain data (part of the cache key): the whole configuration."""
        spec = {
            "name": self.name,
            "kind": self.kind,
            "budget": self.budget,
            "config": self.full_config().to_dict(),
        }
        if self.eval_every is not None:
            spec["eval_every"] = self.eval_every
        return spec

    def run(self, world: World, seed: int, settings: PeerSettings) -> PeerRun:
        """The reproduction's loop (``run_to_criterion``), with the budget and steps in learning steps.

        Every ``criterion.eval_every`` episodes the greedy policy is evaluated
        by :func:`rbfnav.experiments.protocol.check`; the run stops at the
        first evaluation that meets the criterion, or at the evaluation right
        after the budget of learning steps is spent (training stops at the
        episode that spends it).
        """
        t0 = time.perf_counter()
        crit = settings.criterion
        config = self.full_config()
        learner = TDLearner(world, config, seed=seed)
        starts = criterion_starts(world, config, crit)
        run = PeerRun.begin(self.name, self.kind, world.name, seed, self.budget)
        bar = _bar(
            settings,
            total=self.budget,
            desc=f"{self.name} {world.name} seed {seed}",
            unit="step",
            leave=False,
        )

        def count(record, _path) -> bool:
            run.steps += record.learning_steps
            run.sim_steps += record.steps
            run.metres += record.path_length
            return run.steps < self.budget

        every = self.eval_every or crit.eval_every

        def judge() -> bool:
            te = time.perf_counter()
            met, rate, ratio, complete, _ = check(learner, crit, starts)
            run.eval_seconds += time.perf_counter() - te
            run.curve.append([run.steps, rate, ratio, complete, met])
            bar.set_postfix(success=f"{rate:.2f}", refresh=False)
            if met:
                run.steps_to_criterion = run.steps
            return met

        try:
            if crit.untrained and judge():  # met before learning
                return run.finish(t0)
            while True:
                learner.learn(every, callback=count)
                run.episodes = learner.episodes_done
                bar.update(min(run.steps, self.budget) - bar.n)
                if judge() or run.steps >= self.budget:
                    break
        finally:
            bar.close()
        return run.finish(t0)


@dataclass(frozen=True)
class MapBaseline:
    """A planner of :mod:`rbfnav.baselines` that knows the map: one full evaluation, no learning."""

    name: str
    """The contender's name in the results."""
    planner: str
    """``GeodesicDescent`` or ``PotentialField``."""

    kind: ClassVar[str] = "baseline"
    budget: ClassVar[int] = 0

    def spec(self) -> dict[str, Any]:
        """The contender as plain data (part of the cache key)."""
        return {"name": self.name, "kind": self.kind, "planner": self.planner}

    def run(self, world: World, seed: int, settings: PeerSettings) -> PeerRun:
        """All the evaluation starts (no early stop), steering the environment's robot."""
        t0 = time.perf_counter()
        policy = planner_policy(world, self.planner)
        evaluator = EnvEvaluator(
            world, "rbfnav/Navigation-v0", settings.criterion, chunk=settings.eval_chunk
        )
        try:
            judged = evaluator(policy, early_stop=False)
        finally:
            evaluator.close()
        seconds = time.perf_counter() - t0
        return PeerRun.evaluated(self.name, self.kind, world.name, seed, judged, seconds)


@dataclass(frozen=True)
class Untrained:
    """Our learner's greedy policy before any learning (its initial value function): one full evaluation.

    With the default ``init: target`` the value falls with the straight-line
    distance to the target, so this is how far the learner starts from the
    criterion before its first evaluation (after ``eval_every`` episodes).
    """

    name: str
    """The contender's name in the results."""
    config: dict[str, Any] = field(default_factory=dict)
    """Fields of :class:`rbfnav.Config` that differ from the defaults."""

    kind: ClassVar[str] = "baseline"
    budget: ClassVar[int] = 0

    def spec(self) -> dict[str, Any]:
        """The contender as plain data (part of the cache key): the whole configuration."""
        return {
            "name": self.name,
            "kind": self.kind,
            "untrained": True,
            "config": Config().replace(**self.config).to_dict(),
        }

    def run(self, world: World, seed: int, settings: PeerSettings) -> PeerRun:
        """All the evaluation starts (no early stop), as :func:`protocol.check` runs them."""
        t0 = time.perf_counter()
        crit = settings.criterion
        config = Config().replace(**self.config)
        learner = TDLearner(world, config, seed=seed)
        ev = full_evaluation(world, learner.prbf, config, crit, clearance=False)
        met, rate, ratio = crit.judge(ev)[:3]
        seconds = time.perf_counter() - t0
        return PeerRun.evaluated(
            self.name, self.kind, world.name, seed, (met, rate, ratio, True), seconds
        )


PPO_DQN_BUDGET = 300_000
"""Environment steps for PPO, DQN and our learner."""
SAC_BUDGET = 100_000
"""Environment steps for SAC: one gradient step per environment step makes 300k impractical here."""


@dataclass(frozen=True)
class MapFreePlanner:
    """A planner that, like our learner, knows only the target, the world's outer rectangle and
    its own ring of range sensors (the ``fast`` preset's ring): :class:`rbfnav.replanner.Replanner`.

    Training is driving: episodes from seeded uniform free starts, the planner's memory kept
    across them; every ``criterion.eval_every`` episodes (and before the first) its policy is
    judged from the criterion's starts as our learner's is (:func:`rbfnav.evaluation.
    evaluate_planner`, on a copy of its memory).
    """

    name: str
    """The contender's name in the results."""
    planner: str = "Replanner"
    """The class in :mod:`rbfnav.replanner`."""
    budget: int = PPO_DQN_BUDGET
    """Environment steps (decisions) after which a run that has not met the criterion stops."""
    eval_every: int | None = None
    """Episodes between evaluations (None: the criterion's ``eval_every``)."""

    kind: ClassVar[str] = "planner"

    def spec(self) -> dict[str, Any]:
        """The contender as plain data (part of the cache key)."""
        spec = {
            "name": self.name,
            "kind": self.kind,
            "planner": self.planner,
            "budget": self.budget,
            "config": load_preset("fast").to_dict(),
        }
        if self.eval_every is not None:
            spec["eval_every"] = self.eval_every
        return spec

    def run(self, world: World, seed: int, settings: PeerSettings) -> PeerRun:
        """Drive episodes until the criterion is met or the budget is spent."""
        t0 = time.perf_counter()
        crit = settings.criterion
        config = load_preset("fast")
        planner = getattr(replanner, self.planner)(world, config)
        starts = criterion_starts(world, config, crit)
        sim = Simulation(world, config)
        free = FreeSpace(world, config.robot_radius)
        rng = np.random.default_rng([seed, 0x91A7])
        run = PeerRun.begin(self.name, self.kind, world.name, seed, self.budget)

        def judge() -> bool:
            te = time.perf_counter()
            ev = evaluate_planner(
                world,
                config,
                planner.frozen(),
                starts,
                crit.eval_seed,
                optimum=crit.optimum,
                max_failures=crit.max_failures,
                max_slow=crit.early_stop,
                cut_ratio=crit.cut_ratio,
                keep_paths=False,
                clearance=False,
            )
            run.eval_seconds += time.perf_counter() - te
            c = crit.judge(ev)
            run.curve.append([run.steps, c.success_rate, c.path_ratio_median, c.complete, c.met])
            return c.met

        met = judge()
        while not met and run.steps < self.budget:
            for _ in range(self.eval_every or crit.eval_every):
                driven = drive_planner(sim, planner, free.sample(rng), rng)
                run.steps += driven.decisions
                run.sim_steps += driven.steps
                run.metres += driven.path_length
                run.episodes += 1
                if run.steps >= self.budget:
                    break
            met = judge()
        if met:
            run.steps_to_criterion = run.steps
        return run.finish(t0)


def planner_policy(world: World, planner: str) -> Policy:
    """The environment policy of a planner of :mod:`rbfnav.baselines` (its heading at the observed position)."""
    from .. import baselines
    from ..envs import observed_position

    heading = getattr(baselines, planner)(world).heading

    def policy(obs: np.ndarray) -> list[np.ndarray]:
        xs, ys = observed_position(world, obs)
        return [
            np.array([heading(x, y) / math.pi], dtype=np.float32)
            for x, y in zip(xs, ys, strict=True)
        ]

    return policy


Contender = SB3Peer | OurLearner | MapBaseline | Untrained | MapFreePlanner


def default_contenders() -> list[Contender]:
    """The benchmark's contenders, fast ones first. Add one with one line here."""
    return [
        MapBaseline("geodesic", "GeodesicDescent"),
        MapBaseline("potential", "PotentialField"),
        MapFreePlanner("replanner", eval_every=1),
        Untrained("untrained"),
        OurLearner("basic", {}),
        OurLearner("negative+stuck", {"negative_reward": 1e-4, "stuck_check": 500}),
        OurLearner("bypass-random", {"bypass": "random"}),
        OurLearner("gradual", {"gradual_r0": 0.5}),
        OurLearner("fast", _preset_changes("fast"), eval_every=1),
        SB3Peer("dqn", "DQN", "rbfnav/NavigationDiscrete-v0", PPO_DQN_BUDGET),
        SB3Peer("ppo", "PPO", "rbfnav/Navigation-v0", PPO_DQN_BUDGET),
        SB3Peer("sac", "SAC", "rbfnav/Navigation-v0", SAC_BUDGET),
        SB3Peer("sac-ring", "SAC", "rbfnav/Navigation-v0", SAC_BUDGET, env_kwargs=ring_view()),
        SB3Peer(
            "sac-ring-zoo",
            "SAC",
            "rbfnav/Navigation-v0",
            SAC_BUDGET,
            hyperparameters=ZOO_SAC_MOUNTAINCAR,
            env_kwargs=ring_view(),
        ),
    ]


#: RL Zoo's tuned SAC hyperparameters for MountainCarContinuous-v0 (its ``hyperparams/sac.yml``),
#: the closest tuned sparse-reward continuous task.
ZOO_SAC_MOUNTAINCAR: dict[str, Any] = {
    "learning_rate": 3e-4,
    "buffer_size": 50_000,
    "batch_size": 512,
    "ent_coef": 0.1,
    "train_freq": 32,
    "gradient_steps": 32,
    "gamma": 0.9999,
    "tau": 0.01,
    "learning_starts": 0,
    "use_sde": True,
    "policy_kwargs": {"log_std_init": -3.67, "net_arch": [64, 64]},
}


def ring_view() -> dict[str, Any]:
    """Environment arguments that show an agent the ``fast`` preset's ring of range sensors."""
    fast = load_preset("fast")
    return {"observation": "ring", "ring_range": fast.ring_range, "ring_margin": fast.ring_margin}


def _preset_changes(name: str) -> dict[str, Any]:
    """The fields a shipped preset changes from the paper's defaults."""
    default = Config().to_dict()
    return {k: v for k, v in load_preset(name).to_dict().items() if v != default[k]}


def parse_ours(spec: str, budget: int = PPO_DQN_BUDGET) -> OurLearner:
    """``NAME=CONFIG.yaml`` (a file of :class:`rbfnav.Config` fields) as a contender of our learner."""
    name, sep, path = spec.partition("=")
    if not sep or not path:
        raise ConfigError(f"expected NAME=CONFIG.yaml, got {spec!r}", source="--ours")
    if not _NAME.match(name):
        raise ConfigError(f"bad name {name!r}: letters, digits and _.+- only", source="--ours")
    config = load_config(path)
    default = Config().to_dict()
    changed = {k: v for k, v in config.to_dict().items() if v != default[k]}
    return OurLearner(name, changed, budget)


# --- maps, jobs and the cache ----------------------------------------------------------------


@dataclass(frozen=True)
class MapEntry:
    """A map of the benchmark."""

    label: str
    """Its name in the results and file names (a built-in name, or a file's stem)."""
    spec: str
    """As given: a built-in name or a path."""
    sha256: str
    """Of the map file's bytes (part of the cache key)."""
    world: World


def resolve_maps(specs: Sequence[str]) -> list[MapEntry]:
    """Load every map (a :class:`rbfnav.MapError` for a bad one) and give each a unique label."""
    entries = []
    for spec in specs:
        world = load_map(spec)
        path = builtin_path(spec) if spec in builtin_names() else Path(spec)
        label = spec if spec in builtin_names() else re.sub(r"[^A-Za-z0-9_.+-]", "_", path.stem)
        if any(e.label == label for e in entries):
            raise ConfigError(f"two maps would both be called {label!r}", source="--maps")
        entries.append(MapEntry(label, spec, hashlib.sha256(path.read_bytes()).hexdigest(), world))
    return entries


def _key(contender: Contender, entry: MapEntry, seed: int, settings: PeerSettings) -> dict:
    return {
        "format": FORMAT,
        "contender": contender.spec(),
        "map": entry.label,
        "map_sha256": entry.sha256,
        "seed": seed,
        **settings.key(),
    }


def run_path(out: Path, map_label: str, contender: str, seed: int) -> Path:
    """The result file of one run."""
    return Path(out) / "runs" / f"{map_label}__{contender}__seed{seed}.json"


def _cached(path: Path, key: dict) -> PeerRun | None:
    try:
        data = json.loads(path.read_text())
        if data.get("key") != json.loads(json.dumps(key)):
            return None
        return PeerRun.from_dict(data)
    except (OSError, ValueError, TypeError):
        return None


def _write_json(path: Path, data: Any) -> None:
    text = json.dumps(data, indent=1) + "\n"
    atomic_write(path, lambda f: f.write(text.encode()))


def check_selection(contenders: Sequence[Contender], only: Sequence[str] | None) -> list[str]:
    """The names to run (all when ``only`` is None); a :class:`ConfigError` for unknown or doubled names."""
    names = [c.name for c in contenders]
    for name in names:
        if names.count(name) > 1:
            raise ConfigError(f"two contenders are called {name!r}")
    if only is None:
        return names
    for name in only:
        if name not in names:
            raise ConfigError(
                f"unknown contender {name!r}: choose from {', '.join(names)}", source="--only"
            )
    return [n for n in names if n in only]


def run_peers(
    maps: Sequence[str],
    seeds: int,
    out: str | Path,
    contenders: Sequence[Contender] | None = None,
    *,
    only: Sequence[str] | None = None,
    settings: PeerSettings | None = None,
    force: bool = False,
    on_update: Callable[[dict, list[dict]], None] | None = None,
) -> dict:
    """Run the benchmark into ``out`` and return the summary (also written as summary.json and .md).

    A contender in ``only`` (all when None) is run for every map and seed
    unless ``out`` already holds its result with the same settings (or
    ``force``); the others are taken from ``out`` when there and left out
    otherwise. The summary is rewritten, and ``on_update(summary, runs)`` called
    (``runs``: every result as plain data, with its curve),
    after every finished run, so an interrupted benchmark keeps what it did.
    """
    settings = settings or PeerSettings()
    contenders = list(contenders if contenders is not None else default_contenders())
    if seeds < 1:
        raise ConfigError(f"must be >= 1, got {seeds}", source="--seeds")
    selected = set(check_selection(contenders, only))
    entries = resolve_maps(maps)
    if any(c.kind == "sb3" and c.name in selected for c in contenders) and (
        importlib.util.find_spec("stable_baselines3") is None
    ):
        raise ConfigError("the SB3 peers need Stable-Baselines3: pip install 'rbfnav[peers]'")
    out = Path(out)
    (out / "runs").mkdir(parents=True, exist_ok=True)

    jobs = []  # (contender, map entry, seed, path, key, cached result)
    for c in contenders:
        for entry in entries:
            for seed in range(1 if c.kind == "baseline" else seeds):
                key = _key(c, entry, seed, settings)
                path = run_path(out, entry.label, c.name, seed)
                cached = None if force and c.name in selected else _cached(path, key)
                jobs.append((c, entry, seed, path, key, cached))
    runs: dict[tuple[str, str, int], PeerRun] = {
        (c.name, e.label, s): r for c, e, s, _, _, r in jobs if r is not None
    }
    todo = [j for j in jobs if j[5] is None and j[0].name in selected]

    def update() -> dict:
        summary = summarise_peers(list(runs.values()), contenders, entries, seeds, settings)
        _write_json(out / "summary.json", summary)
        text = summary_markdown(summary)
        atomic_write(out / "summary.md", lambda f: f.write(text.encode()))
        if on_update is not None:
            on_update(summary, [r.to_dict() for r in runs.values()])
        return summary

    summary = update()
    bar = _bar(settings, total=len(todo), desc="peers", unit="run")
    try:
        for c, entry, seed, path, key, _ in todo:
            bar.set_description(f"peers: {c.name} on {entry.label}, seed {seed}")
            run = c.run(entry.world, seed, settings)
            run.map, run.key = entry.label, key
            _write_json(path, run.to_dict())
            runs[(c.name, entry.label, seed)] = run
            summary = update()
            bar.update()
            steps = (
                "not reached" if run.steps_to_criterion is None else f"{run.steps_to_criterion:,}"
            )
            rate = "" if run.success_rate is None else f", success {run.success_rate:.2f}"
            bar.write(
                f"{c.name} on {entry.label}, seed {seed}: steps to criterion {steps}"
                f"{rate}, {run.seconds:.0f} s"
            )
    finally:
        bar.close()
    return summary


# --- the summary -----------------------------------------------------------------------------


def _map_info(m: MapEntry | str) -> dict[str, str]:
    if isinstance(m, MapEntry):
        return {"label": m.label, "spec": m.spec, "sha256": m.sha256}
    return {"label": str(m)}


def _ratio(peer: dict, ours: dict | None) -> dict[str, Any]:
    """A peer's median steps over ``ours``'s: the ratio, or a lower bound when the peer did not reach."""
    entry: dict[str, Any] = {"ours": None, "ratio": None, "at_least": None}
    if ours is None:
        return entry
    entry["ours"] = ours["contender"]
    if ours["median_steps"] is None or ours["median_steps"] <= 0:
        return entry
    if peer["median_steps"] is not None:
        entry["ratio"] = peer["median_steps"] / ours["median_steps"]
    else:
        entry["at_least"] = peer["budget"] / ours["median_steps"]
    return entry


def summarise_peers(
    runs: Sequence[PeerRun],
    contenders: Sequence[Contender],
    maps: Sequence[MapEntry] | Sequence[str],
    seeds: int,
    settings: PeerSettings | None = None,
    reference: str = "basic",
) -> dict:
    """Per map and contender: seeds reached, median steps, wall times, last evaluation; and the ratios.

    The median steps to criterion counts runs that did not reach as larger
    than any that did (:func:`protocol.summarise`), so it is None when the
    median falls among them. Per map, *ours* is the contender of our
    learner with the smallest median; each SB3 peer's median is divided by
    it, and a peer without a median gets the lower bound budget / ours.
    The same against ``reference`` (the paper's learner as specified) when
    it is among the contenders.
    """
    settings = settings or PeerSettings()
    labels = [m.label if isinstance(m, MapEntry) else str(m) for m in maps]
    rows, ratios, ratios_ref, best = [], {}, {}, {}
    for label in labels:
        for c in contenders:
            mine = sorted(
                (r for r in runs if r.map == label and r.contender == c.name), key=lambda r: r.seed
            )
            if not mine:
                continue
            to_crit = [r.steps_to_criterion for r in mine]
            stats = summarise(to_crit)
            rows.append(
                {
                    "map": label,
                    "contender": c.name,
                    "kind": c.kind,
                    "budget": c.budget,
                    "seeds": len(mine),
                    "reached": sum(r.reached for r in mine),
                    "steps_to_criterion": to_crit,
                    "median_steps": stats["median"],
                    "q1_steps": stats["q1"],
                    "q3_steps": stats["q3"],
                    "median_sim_steps": summarise(
                        [r.sim_steps if r.reached else None for r in mine]
                    )["median"],
                    "median_seconds": finite_median([r.seconds for r in mine]),
                    "median_train_seconds": finite_median([r.train_seconds for r in mine]),
                    "final_success": finite_median([r.success_rate for r in mine]),
                    "final_path_ratio": finite_median([r.path_ratio_median for r in mine]),
                    "final_complete": all(r.complete for r in mine),
                }
            )
        ours = [
            r
            for r in rows
            if r["map"] == label and r["kind"] == "ours" and r["median_steps"] is not None
        ]
        top = min(ours, key=lambda r: r["median_steps"]) if ours else None
        best[label] = top["contender"] if top else None
        ref = next(
            (
                r
                for r in rows
                if r["map"] == label and r["kind"] == "ours" and r["contender"] == reference
            ),
            None,
        )
        ratios[label], ratios_ref[label] = {}, {}
        for r in rows:
            if r["map"] == label and r["kind"] == "sb3":
                ratios[label][r["contender"]] = r["vs_ours"] = _ratio(r, top)
                if ref is not None:
                    ratios_ref[label][r["contender"]] = r["vs_reference"] = _ratio(r, ref)
    return {
        "criterion": settings.criterion.to_dict(),
        "sb3_eval_every": settings.sb3_eval_every,
        "maps": [_map_info(m) for m in maps],
        "seeds": seeds,
        "contenders": [c.spec() for c in contenders],
        "rows": rows,
        "best_ours": best,
        "ratios": ratios,
        "reference": reference,
        "ratios_vs_reference": ratios_ref,
        # every run's figures; the curves are in the run files
        "runs": [{k: v for k, v in r.to_dict().items() if k not in ("key", "curve")} for r in runs],
    }


def _steps(v: float | None, budget: int) -> str:
    return f"not reached in {budget:,}" if v is None else f"{v:,.0f}"


def _num(v: float | None, fmt: str) -> str:
    return "" if v is None else format(v, fmt)


def _secs(v: float | None) -> str:
    return "" if v is None else format(v, ".1f" if v < 10 else ",.0f")


def _ratio_text(vs: dict | None) -> str:
    if vs is None:
        return ""
    if vs["ratio"] is not None:
        return format(vs["ratio"], ".1f" if vs["ratio"] < 100 else ",.0f")
    if vs["at_least"] is not None:
        return "> " + format(vs["at_least"], ".1f" if vs["at_least"] < 100 else ",.0f")
    return "n/a (ours did not reach)" if vs["ours"] is None else f"n/a ({vs['ours']} did not reach)"


def summary_markdown(summary: dict) -> str:
    """The summary as a markdown table per map, with the SB3-over-ours ratios."""
    c = summary["criterion"]
    lines = [
        "# Peers benchmark",
        "",
        f"Criterion: success rate >= {c['success_rate']} and median path ratio <= "
        f"{c['path_ratio_median']} over {c['eval_starts']} seeded starts (seed {c['eval_seed']}); "
        f"our learner evaluated every {c['eval_every']} episodes, the SB3 agents every "
        f"{summary['sb3_eval_every']:,} environment steps. Steps are environment steps "
        "(= learning steps of our learner). Medians over seeds; a run that did not reach the "
        "criterion counts as slower than any that did.",
    ]
    for m in summary["maps"]:
        label = m["label"]
        rows = [r for r in summary["rows"] if r["map"] == label]
        if not rows:
            continue
        lines += [
            "",
            f"## {label}",
            "",
            "| contender | reached / seeds | median steps to criterion | median simulation steps to criterion "
            "| median wall s (learning / all) | last success | last path ratio | steps vs ours "
            f"| steps vs {summary['reference']} |",
            "|---|---|---|---|---|---|---|---|---|",
        ]
        for r in rows:
            if r["kind"] == "baseline":
                reached = "met" if r["reached"] else "not met"
                steps, wall = "0 (no learning)", _secs(r["median_seconds"])
                sim = ""
            else:
                reached = f"{r['reached']} / {r['seeds']}"
                steps = _steps(r["median_steps"], r["budget"])
                sim = _num(r["median_sim_steps"], ",.0f")
                wall = f"{_secs(r['median_train_seconds'])} / {_secs(r['median_seconds'])}"
            vs, vs_ref = _ratio_text(r.get("vs_ours")), _ratio_text(r.get("vs_reference"))
            lines.append(
                f"| {r['contender']} | {reached} | {steps} | {sim} | {wall} | "
                f"{_num(r['final_success'], '.2f')} | {_num(r['final_path_ratio'], '.2f')} "
                f"| {vs} | {vs_ref} |"
            )
        best = summary["best_ours"].get(label)
        lines += [
            "",
            f"*ours* = {best}, the fastest of our learner's contenders that reached"
            if best
            else "*ours*: none of our learner's contenders reached the criterion",
        ]
    return "\n".join(lines) + "\n"
