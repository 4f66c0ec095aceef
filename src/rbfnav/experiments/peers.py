"""The peers benchmark: deep-RL agents, planners and our learner, on one criterion and one robot.

Every contender is judged by the project's criterion
(:class:`rbfnav.experiments.protocol.Criterion`, v2: the same 100 seeded
blocked starts, the body's geodesic, failures as +inf, success rate >= 0.95,
median path ratio <= 1.2 and 90th percentile <= 1.5), checked while it learns
until it meets it, and the benchmark reports what it spent until then
(episodes, environment steps, metres driven), its first trip (the first
training episode, from the same blocked start per seed for every
contender), full evaluations after 1, 3, 10 and 30 training episodes, and
its wall time per decision:

* Stable-Baselines3's PPO, SAC and DQN on ``rbfnav/Navigation-v0`` and
  ``rbfnav/NavigationDiscrete-v0`` (:class:`SB3Peer`), SAC also with the
  ring's readings in its observation, at SB3's defaults and with RL Zoo's
  tuned hyperparameters, checked every ``sb3_eval_every`` environment steps;
* the paper's learner, its improvements and the ``fast`` preset
  (:class:`OurLearner`), checked every ``eval_every`` episodes, its steps
  counted as learning steps (one learning step is one environment step);
* the freespace replanner (:class:`MapFreePlanner`, D* Lite's behaviour,
  memory kept across episodes) and TangentBug (:class:`MemorylessPlanner`),
  with the same robot and ring as the preset;
* geodesic descent and the potential field (:class:`MapBaseline`), which know
  the map, and the untrained learner (:class:`Untrained`): one evaluation.

``run_peers`` writes one JSON file per (map, contender, seed) into
``OUT/runs/`` and reuses a file whose settings match, then ``summary.json``
and ``summary.md``. Adding a contender is one entry in :func:`default_contenders`
(or ``--ours NAME=CONFIG.yaml`` on the command line).
"""

from __future__ import annotations

import copy
import hashlib
import importlib.util
import json
import math
import re
import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any, ClassVar, NamedTuple

import numpy as np
from tqdm.auto import tqdm

from .. import progress
from ..config import Config, load_config, load_preset
from ..errors import ConfigError
from ..files import atomic_write
from ..learning.learner import TDLearner
from ..maps import builtin_names, builtin_path, load_map
from ..maps.starts import FreeSpace
from ..maps.world import World
from ..planners import replanner
from ..policy.evaluation import (
    Evaluation,
    Geodesic,
    Rollout,
    drive_planner,
    evaluate_planner,
    geodesic,
)
from ..sim import Simulation
from .protocol import (
    Check,
    Criterion,
    check,
    criterion_starts,
    finite_median,
    finite_or_none,
    learner_evaluation,
    median_none_as_inf,
    summarise,
)

FORMAT = 2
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
    checkpoints: tuple[int, ...] = (1, 3, 10, 30)
    """Training episodes after which the greedy policy is evaluated in full (every start, no
    early stop, no cut) for the learning curve; a run goes on to the last of them even once the
    criterion is met."""

    def key(self) -> dict[str, Any]:
        """The settings that can change a result (cache key)."""
        return {
            "criterion": self.criterion.to_dict(),
            "sb3_eval_every": self.sb3_eval_every,
            "checkpoints": list(self.checkpoints),
            "first_trip": FIRST_TRIP,
        }


FIRST_TRIP = "criterion start number seed"
"""Where a run's first training episode begins (part of the cache key): the criterion's
evaluation start whose index is the run's seed, so that every contender's first trip with a
given seed is from the same blocked start."""


@dataclass
class PeerRun:
    """One contender on one map with one seed, measured against the criterion."""

    contender: str
    """The contender's name."""
    kind: str
    """``sb3``, ``ours``, ``planner`` (map-free) or ``baseline`` (knows the map, or the untrained learner)."""
    map: str
    """The map's label."""
    seed: int
    """Training seed (for a contender that does not learn, it picks only the first trip's start)."""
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
    """Median path ratio of the last evaluation, as the criterion takes it (failures as +inf
    under v2; None when infinite)."""
    complete: bool
    """False when the last evaluation stopped early, the criterion being out of reach."""
    curve: list[list] = field(default_factory=list)
    """Every evaluation: [steps, success rate, median path ratio, complete, met]."""
    sim_steps: int = 0
    """Simulation steps of the robot in training until the criterion was met (or in all, if it was
    not): ten per environment step, more when the reflex or the bypass ran inside one; 0 for the
    contenders that do not learn."""
    metres: float = 0.0
    """Metres the robot drove in training until the criterion was met (or in all, if it was not)."""
    episodes_to_criterion: int | None = None
    """Training episodes begun until the criterion was first met; None = not reached."""
    first_trip: list | None = None
    """The first training episode (for a contender that does not learn, its rollout from the same
    start): [reached the target, metres driven, the start's geodesic]."""
    checkpoints: list[list] = field(default_factory=list)
    """Full evaluations after ``PeerSettings.checkpoints`` training episodes (one, at 0, for a
    contender that does not learn): [episodes, steps, success rate, median path ratio, 90th
    percentile (both failures as +inf, None when infinite), median over the successful rollouts]."""
    decision_seconds: float | None = None
    """Wall time per decision (environment step): of training, evaluations excluded; for a
    contender that does not learn, of its evaluation."""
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
        ev: Evaluation,
        criterion: Criterion,
        seconds: float,
    ) -> PeerRun:
        """A contender that does not learn: one full evaluation ``ev`` that took ``seconds``; its
        first trip is the rollout from start number ``seed`` (see :data:`FIRST_TRIP`)."""
        c = criterion.judge(ev)
        first = ev.rollouts[seed % ev.n_starts]
        decisions = sum(r.decisions for r in ev.rollouts)
        return cls(
            contender,
            kind,
            map_label,
            seed,
            0,
            0 if c.met else None,
            0,
            0,
            seconds,
            seconds,
            c.success_rate,
            c.path_ratio_median,
            c.complete,
            [curve_entry(0, c)],
            episodes_to_criterion=0 if c.met else None,
            first_trip=[first.success, first.path_length, first.geodesic],
            checkpoints=[checkpoint(0, 0, ev, criterion)],
            decision_seconds=seconds / decisions if decisions else None,
        )

    def met(self, steps: int) -> None:
        """Record that the criterion was first met after ``steps`` (and the episodes so far)."""
        self.steps_to_criterion = steps
        self.episodes_to_criterion = self.episodes

    def trip(self, success: bool, metres: float, start, geo: Geodesic) -> None:
        """Record the first training episode (from ``start``) if it is the first."""
        if self.first_trip is None:
            self.first_trip = [bool(success), float(metres), float(geo(*start))]

    def finish(self, t0: float) -> PeerRun:
        """Take the last evaluation's figures, the wall time since ``t0`` and the time per
        decision; returns the run."""
        last = self.curve[-1]
        self.success_rate, self.path_ratio_median, self.complete = last[1], last[2], last[3]
        self.seconds = time.perf_counter() - t0
        if self.steps:
            self.decision_seconds = self.train_seconds / self.steps
        return self

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> PeerRun:
        return cls(**data)


def curve_entry(steps: int, c: Check) -> list:
    """One check of :attr:`PeerRun.curve`: [steps, success rate, median path ratio, complete, met]."""
    return [steps, c.success_rate, c.path_ratio_median, c.complete, c.met]


def checkpoint(episodes: int, steps: int, ev: Evaluation, criterion: Criterion) -> list:
    """One point of the learning curve (see :attr:`PeerRun.checkpoints`) from a full evaluation."""
    c = criterion.judge(ev)
    return [
        episodes,
        steps,
        c.success_rate,
        c.path_ratio_median,
        c.path_ratio_p90,
        finite_or_none(ev.path_ratio_median),
    ]


# --- evaluating a policy that acts through the environment ---------------------------------------


Policy = Callable[[np.ndarray], Sequence[Any]]
"""A batch of observations (n, 4) to n actions of the environment."""


def _reset_seed(eval_seed: int, k: int) -> int:
    """The environment seed of evaluation rollout ``k`` (the reflex's random turns)."""
    return int(np.random.SeedSequence([eval_seed, k, 0xE7A1]).generate_state(1)[0])


def body_geodesic(world: World, config: Config, criterion: Criterion) -> Geodesic:
    """The geodesic distance the criterion measures path ratios by (the body's or a point's)."""
    return geodesic(world, config.robot_radius if criterion.optimum == "body" else 0.0)


def _first_start(env, start: tuple[float, float]):
    """``env`` wrapped so that its next reset starts the robot at ``start`` (Gymnasium's
    ``options={"start": ...}``); the resets after it are the environment's own."""
    import gymnasium as gym

    pending = [start]

    class FirstStart(gym.Wrapper):
        def reset(self, *, seed=None, options=None):
            if pending:
                options = {**(options or {}), "start": list(pending.pop())}
            return self.env.reset(seed=seed, options=options)

    return FirstStart(env)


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
        self.geodesic = body_geodesic(world, config, criterion)
        """The geodesic distance the criterion measures path ratios by."""
        geo = self.geodesic
        self.geodesics = [geo(*s) for s in self.starts]

    def evaluation(self, policy: Policy, *, early_stop: bool = True) -> Evaluation:
        """The rollouts that ran, in order (``complete`` False when the criterion put an end to
        them); a rollout's ``steps`` and ``decisions`` are both environment steps."""
        c = self.criterion
        n = len(self.starts)
        done: list[Rollout] = []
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
            taken = [0] * len(ks)
            live = list(range(len(ks)))
            while live:
                actions = policy(obs[live])
                still = []
                for j, action in zip(live, actions, strict=True):
                    o, _, terminated, truncated, info = self.envs[j].step(action)
                    taken[j] += 1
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
                start = (float(self.starts[k][0]), float(self.starts[k][1]))
                done.append(
                    Rollout(
                        start, success, taken[j], length, g, ratio, math.nan, 0, False, taken[j]
                    )
                )
                failures += not success
                slow += bool(success and ratio > slow_ratio)
                hopeless = failures > c.max_failures or slow > max_slow
                if early_stop and hopeless and k + 1 < n:
                    return Evaluation(done, [], False)
        return Evaluation(done, [], True)

    def close(self) -> None:
        for env in self.envs:
            env.close()


# --- the contenders --------------------------------------------------------------------------


def _bar(settings: PeerSettings, **kwargs: Any) -> tqdm:
    """A progress bar: live on a terminal, a line every few seconds on a log file."""
    return progress.bar(disable=not settings.progress_bar, **kwargs)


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
        first = evaluator.starts[seed % len(evaluator.starts)]
        geo = evaluator.geodesic
        env = gym.make(self.env_id, map=world, **self.env_kwargs)
        env.reset(seed=seed)
        env = _first_start(env, first)
        algo = getattr(stable_baselines3, self.algo)
        # a copy: SB3 writes into the dicts it is given (SAC adds use_sde to policy_kwargs), which
        # would change this contender's spec, and so the cache keys of the runs after this one
        hyperparameters = copy.deepcopy(self.hyperparameters)
        model = algo("MlpPolicy", env, seed=seed, device="cpu", verbose=0, **hyperparameters)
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
        crit = settings.criterion
        last_checkpoint = max(settings.checkpoints, default=0)
        state = {"ended": True, "finished": 0, "metres": 0.0, "partial": 0.0}

        def evaluate(early_stop: bool) -> Evaluation:
            te = time.perf_counter()
            ev = evaluator.evaluation(policy, early_stop=early_stop)
            run.eval_seconds += time.perf_counter() - te
            return ev

        class Stopper(BaseCallback):
            def _on_step(self) -> bool:
                steps = self.num_timesteps
                done = bool(np.asarray(self.locals.get("dones", [False])).any())
                info = self.locals.get("infos", [{}])[0]
                run.episodes += int(state["ended"])  # this step began an episode
                state["ended"] = done
                state["partial"] = 0.0 if done else float(info.get("path_length", 0.0))
                if not run.reached:
                    run.sim_steps += int(info.get("sim_steps", 0))
                    run.metres = state["metres"] + float(info.get("path_length", 0.0))
                if done:
                    state["finished"] += 1
                    state["metres"] = run.metres
                    reached = not info.get("TimeLimit.truncated", False)
                    run.trip(reached, float(info.get("path_length", 0.0)), first, geo)
                    if state["finished"] in settings.checkpoints:
                        ev = evaluate(early_stop=False)
                        run.checkpoints.append(checkpoint(state["finished"], steps, ev, crit))
                if steps % 1000 == 0:
                    bar.update(steps - bar.n)
                if not run.reached and (steps % every == 0 or steps >= budget):
                    c = crit.judge(evaluate(early_stop=True))
                    run.curve.append(curve_entry(steps, c))
                    bar.set_postfix(success=f"{c.success_rate:.2f}", refresh=False)
                    if c.met:
                        run.met(steps)
                over = run.reached and state["finished"] >= last_checkpoint
                return not over and steps < budget

        try:
            model.learn(total_timesteps=self.budget, callback=Stopper())
        finally:
            bar.close()
            evaluator.close()
            env.close()
        run.steps = int(model.num_timesteps)
        run.trip(False, state["partial"], first, geo)  # the first episode did not end in the run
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

        The greedy policy is checked before training (when the criterion asks)
        and every ``eval_every`` episodes by :func:`rbfnav.experiments.protocol.check`
        until it meets the criterion; training goes on to the last checkpoint
        (:func:`_episodes`), and stops at the episode that spends the budget.
        """
        t0 = time.perf_counter()
        crit = settings.criterion
        config = self.full_config()
        learner = TDLearner(world, config, seed=seed)
        starts = criterion_starts(world, config, crit)
        run = PeerRun.begin(self.name, self.kind, world.name, seed, self.budget)

        def drive(start) -> Trip:
            record, _ = learner.episode(start)
            return Trip(record.learning_steps, record.steps, record.path_length, record.success)

        def judge() -> Check:
            return check(learner, crit, starts)

        def full() -> Evaluation:
            return learner_evaluation(learner, crit, starts, clearance=False)

        first = starts[seed % len(starts)]
        every = self.eval_every or crit.eval_every
        geo = body_geodesic(world, config, crit)
        return _episodes(run, settings, every, first, geo, drive, judge, full, t0, crit.untrained)


class Trip(NamedTuple):
    """One training episode of a contender that drives episodes."""

    decisions: int
    sim_steps: int
    metres: float
    success: bool


def _episodes(
    run: PeerRun,
    settings: PeerSettings,
    every: int,
    first: tuple[float, float],
    geo: Geodesic,
    drive: Callable[[tuple[float, float] | None], Trip],
    judge: Callable[[], Check],
    full: Callable[[], Evaluation],
    t0: float,
    untrained: bool,
) -> PeerRun:
    """Drive training episodes (the first from ``first``, the others from the contender's own
    starts) and judge the policy: before any episode when ``untrained``, then every ``every``
    episodes until the criterion is met; ``full`` evaluations after the checkpoints' episode
    counts. Stops once the criterion is met and the last checkpoint is passed, or at the episode
    that spends the budget (judged then if the criterion is not met)."""
    crit = settings.criterion
    bar = _bar(
        settings,
        total=run.budget,
        desc=f"{run.contender} {run.map} seed {run.seed}",
        unit="step",
        leave=False,
    )
    last_checkpoint = max(settings.checkpoints, default=0)

    def timed(evaluate: Callable[[], Any]) -> Any:
        te = time.perf_counter()
        out = evaluate()
        run.eval_seconds += time.perf_counter() - te
        return out

    def judged() -> None:
        c = timed(judge)
        run.curve.append(curve_entry(run.steps, c))
        bar.set_postfix(success=f"{c.success_rate:.2f}", refresh=False)
        if c.met:
            run.met(run.steps)

    try:
        if untrained:
            judged()
        while not (run.reached and run.episodes >= last_checkpoint) and run.steps < run.budget:
            trip = drive(first if run.episodes == 0 else None)
            run.trip(trip.success, trip.metres, first, geo)
            run.episodes += 1
            run.steps += trip.decisions
            if not run.reached:
                run.sim_steps += trip.sim_steps
                run.metres += trip.metres
                if run.episodes % every == 0 or run.steps >= run.budget:
                    judged()
            if run.episodes in settings.checkpoints:
                ev = timed(full)
                run.checkpoints.append(checkpoint(run.episodes, run.steps, ev, crit))
            bar.update(min(run.steps, run.budget) - bar.n)
    finally:
        bar.close()
    return run.finish(t0)


@dataclass(frozen=True)
class MapBaseline:
    """A planner of :mod:`rbfnav.planners.mapped` that knows the map: one full evaluation, no learning."""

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
            ev = evaluator.evaluation(policy, early_stop=False)
        finally:
            evaluator.close()
        seconds = time.perf_counter() - t0
        crit = settings.criterion
        return PeerRun.evaluated(self.name, self.kind, world.name, seed, ev, crit, seconds)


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
        ev = learner_evaluation(learner, crit, clearance=False)
        seconds = time.perf_counter() - t0
        return PeerRun.evaluated(self.name, self.kind, world.name, seed, ev, crit, seconds)


PPO_DQN_BUDGET = 300_000
"""Environment steps for PPO, DQN and our learner."""
SAC_BUDGET = 100_000
"""Environment steps for SAC: one gradient step per environment step makes 300k impractical here."""


@dataclass(frozen=True)
class MapFreePlanner:
    """A planner that, like our learner, knows only the target, the world's outer rectangle and
    its own ring of range sensors (the ``fast`` preset's ring): :class:`rbfnav.planners.replanner.Replanner`.

    Training is driving: episodes from seeded uniform free starts, the planner's memory kept
    across them; every ``criterion.eval_every`` episodes (and before the first) its policy is
    judged from the criterion's starts as our learner's is (:func:`rbfnav.policy.evaluation.
    evaluate_planner`, on a copy of its memory).
    """

    name: str
    """The contender's name in the results."""
    planner: str = "Replanner"
    """The class in :mod:`rbfnav.planners.replanner`."""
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
        """Drive episodes as our learner trains (:func:`_episodes`), judged before the first."""
        t0 = time.perf_counter()
        crit = settings.criterion
        config = load_preset("fast")
        planner = getattr(replanner, self.planner)(world, config)
        starts = criterion_starts(world, config, crit)
        sim = Simulation(world, config)
        free = FreeSpace(world, config.robot_radius)
        rng = np.random.default_rng([seed, 0x91A7])
        run = PeerRun.begin(self.name, self.kind, world.name, seed, self.budget)

        def drive(start) -> Trip:
            driven = drive_planner(sim, planner, free.sample(rng) if start is None else start, rng)
            return Trip(driven.decisions, driven.steps, driven.path_length, driven.success)

        def evaluation(early_stop: bool) -> Evaluation:
            return planner_evaluation(world, config, planner.frozen(), starts, crit, early_stop)

        first = starts[seed % len(starts)]
        every = self.eval_every or crit.eval_every
        geo = body_geodesic(world, config, crit)

        def judge() -> Check:
            return crit.judge(evaluation(True))

        def full() -> Evaluation:
            return evaluation(False)

        return _episodes(run, settings, every, first, geo, drive, judge, full, t0, True)


@dataclass(frozen=True)
class MemorylessPlanner:
    """A planner with the ``fast`` preset's ring and no memory across episodes (TangentBug,
    :class:`rbfnav.planners.tangentbug.TangentBug`): nothing to learn, one full evaluation from the
    criterion's starts, its first trip the rollout from the run's start."""

    name: str
    """The contender's name in the results."""
    planner: str = "TangentBug"
    """The class in :mod:`rbfnav.planners.tangentbug`."""

    kind: ClassVar[str] = "planner"
    budget: ClassVar[int] = 0

    def spec(self) -> dict[str, Any]:
        """The contender as plain data (part of the cache key)."""
        return {
            "name": self.name,
            "kind": self.kind,
            "planner": self.planner,
            "memory": False,
            "config": load_preset("fast").to_dict(),
        }

    def run(self, world: World, seed: int, settings: PeerSettings) -> PeerRun:
        """All the evaluation starts (no early stop), with the learner's robot."""
        from ..planners import tangentbug

        t0 = time.perf_counter()
        crit = settings.criterion
        config = load_preset("fast")
        planner = getattr(tangentbug, self.planner)(world, config)
        starts = criterion_starts(world, config, crit)
        ev = planner_evaluation(world, config, planner, starts, crit, early_stop=False)
        seconds = time.perf_counter() - t0
        return PeerRun.evaluated(self.name, self.kind, world.name, seed, ev, crit, seconds)


def planner_evaluation(
    world: World,
    config: Config,
    planner: Any,
    starts: list,
    criterion: Criterion,
    early_stop: bool,
) -> Evaluation:
    """A map-free planner judged from ``starts`` as our learner is: with the criterion's early stop
    and cut (a check), or every start in full."""
    return evaluate_planner(
        world,
        config,
        planner,
        starts,
        criterion.eval_seed,
        optimum=criterion.optimum,
        max_failures=criterion.max_failures if early_stop else None,
        max_slow=criterion.early_stop if early_stop else None,
        cut_ratio=criterion.cut_ratio if early_stop else None,
        keep_paths=False,
        clearance=False,
    )


def planner_policy(world: World, planner: str) -> Policy:
    """The environment policy of a planner of :mod:`rbfnav.planners.mapped` (its heading at the observed position)."""
    from ..planners import mapped
    from ..policy.envs import observed_position

    heading = getattr(mapped, planner)(world).heading

    def policy(obs: np.ndarray) -> list[np.ndarray]:
        xs, ys = observed_position(world, obs)
        return [
            np.array([heading(x, y) / math.pi], dtype=np.float32)
            for x, y in zip(xs, ys, strict=True)
        ]

    return policy


Contender = SB3Peer | OurLearner | MapBaseline | Untrained | MapFreePlanner | MemorylessPlanner


def default_contenders() -> list[Contender]:
    """The benchmark's contenders, fast ones first. Add one with one line here."""
    return [
        MapBaseline("geodesic", "GeodesicDescent"),
        MapBaseline("potential", "PotentialField"),
        MapFreePlanner("replanner", eval_every=1),
        MemorylessPlanner("tangentbug"),
        Untrained("untrained"),
        OurLearner("basic", {}),
        OurLearner("negative+stuck", {"negative_reward": 1e-4, "stuck_check": 500}),
        OurLearner("bypass-random", {"bypass": "random"}),
        OurLearner("gradual", {"gradual_r0": 0.5}),
        OurLearner("fast", _preset_changes("fast"), eval_every=1),
        OurLearner("fast-online", _preset_changes("fast-online"), eval_every=1),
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


def _with_defaults(key: dict) -> dict:
    """A stored key with the :class:`Config` fields it predates filled in at their defaults (a
    new option's default is the behaviour before it, as the identity tests hold), so that adding
    an option leaves the runs made before it standing."""
    contender = key.get("contender")
    if isinstance(contender, dict) and isinstance(contender.get("config"), dict):
        full = json.loads(json.dumps(Config().to_dict()))
        key = {**key, "contender": {**contender, "config": {**full, **contender["config"]}}}
    return key


def _cached(path: Path, key: dict) -> PeerRun | None:
    try:
        data = json.loads(path.read_text())
        if _with_defaults(data.get("key") or {}) != json.loads(json.dumps(key)):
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
            for seed in range(seeds):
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


def _trip_ratio(run: PeerRun) -> float | None:
    """A run's first trip: metres over the start's geodesic, None when it did not reach."""
    if run.first_trip is None or not run.first_trip[0] or run.first_trip[2] <= 0:
        return None
    return run.first_trip[1] / run.first_trip[2]


def _curve_points(runs: Sequence[PeerRun], episodes: Sequence[int]) -> dict[str, dict]:
    """Per checkpoint (episodes as a string, for JSON): the medians over the runs of the success
    rate and of the median path ratio (failures as +inf, None when the median is infinite), and
    how many runs got there. A contender that does not learn has one point, at 0 episodes, which
    stands for every checkpoint."""
    out = {}
    for e in episodes:
        points = []
        for r in runs:
            at = [p for p in r.checkpoints if p[0] == e or (p[0] == 0 and len(r.checkpoints) == 1)]
            if at:
                points.append(at[0])
        out[str(e)] = {
            "runs": len(points),
            "success": finite_median([p[2] for p in points]),
            "path_ratio": median_none_as_inf([p[3] for p in points]) if points else None,
        }
    return out


def _ratio(peer: dict, ours: dict | None) -> dict[str, Any]:
    """A peer's median steps over ``ours``'s: the ratio, or a lower bound when the peer did not reach."""
    entry: dict[str, Any] = {"ours": None, "ratio": None, "at_least": None}
    if ours is None:
        return entry
    entry["ours"] = ours["contender"]
    if ours["median_steps"] is None or ours["median_steps"] <= 0:
        if ours["median_steps"] == 0:
            entry["before_learning"] = True  # no ratio to a contender that needed no steps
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
                    "median_episodes": summarise([r.episodes_to_criterion for r in mine])["median"],
                    "median_metres": summarise([r.metres if r.reached else None for r in mine])[
                        "median"
                    ],
                    "first_trips": [_trip_ratio(r) for r in mine],
                    "first_trip": median_none_as_inf([_trip_ratio(r) for r in mine]),
                    "median_decision_ms": finite_median(
                        [
                            None if r.decision_seconds is None else 1e3 * r.decision_seconds
                            for r in mine
                        ]
                    ),
                    "checkpoints": _curve_points(mine, settings.checkpoints),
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
        "checkpoints": list(settings.checkpoints),
        "first_trip": FIRST_TRIP,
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
    if vs.get("before_learning"):
        return f"n/a ({vs['ours']} met it before learning)"
    return "n/a (ours did not reach)" if vs["ours"] is None else f"n/a ({vs['ours']} did not reach)"


def _ms(v: float | None) -> str:
    return "" if v is None else format(v, ".3g" if v < 100 else ",.0f")


def _cell_ratio(v: float | None, runs: int = 1) -> str:
    return "" if not runs else ("inf" if v is None else f"{v:.2f}")


def summary_markdown(summary: dict) -> str:
    """The summary as two markdown tables per map: to the criterion, and the learning curve."""
    c = summary["criterion"]
    episodes = summary.get("checkpoints", [])
    p90 = c.get("path_ratio_p90")
    lines = [
        "# Peers benchmark",
        "",
        f"Criterion {c.get('name', '')}: success rate >= {c['success_rate']}, median path ratio <= "
        f"{c['path_ratio_median']}"
        + ("" if p90 is None else f" and 90th percentile <= {p90}")
        + f" over {c['eval_starts']} seeded {c.get('starts', 'uniform')} starts (seed "
        f"{c['eval_seed']}), failures counting as infinitely long; our learner judged every "
        f"{c['eval_every']} episodes unless its contender says otherwise, the SB3 agents every "
        f"{summary['sb3_eval_every']:,} environment steps. Steps are environment steps "
        "(= learning steps of our learner, decisions of a planner). Medians over seeds; a run "
        "that did not reach the criterion counts as slower than any that did. *First trip*: "
        "metres driven in the first training episode (from the same blocked start per seed for "
        "every contender) over its geodesic, a failure as inf.",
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
            "| contender | reached / seeds | episodes to criterion | steps to criterion "
            "| metres to criterion | first trip | ms per decision | median wall s (learning / all) | last success "
            f"| steps vs ours | steps vs {summary['reference']} |",
            "|---|---|---|---|---|---|---|---|---|---|---|",
        ]
        for r in rows:
            learns = r["budget"] > 0
            if not learns:
                reached = "met" if r["reached"] else "not met"
                to_crit = "0" if r["reached"] else "never (no learning)"
                steps, metres = "0 (no learning)", "0"
                wall = _secs(r["median_seconds"])
            else:
                reached = f"{r['reached']} / {r['seeds']}"
                steps = _steps(r["median_steps"], r["budget"])
                to_crit = (
                    "not reached" if r["median_episodes"] is None else f"{r['median_episodes']:g}"
                )
                metres = (
                    "not reached" if r["median_metres"] is None else f"{r['median_metres']:,.0f}"
                )
                wall = f"{_secs(r['median_train_seconds'])} / {_secs(r['median_seconds'])}"
            vs, vs_ref = _ratio_text(r.get("vs_ours")), _ratio_text(r.get("vs_reference"))
            ms = r.get("median_decision_ms")
            lines.append(
                f"| {r['contender']} | {reached} | {to_crit} | {steps} | {metres} "
                f"| {_cell_ratio(r.get('first_trip'))} | {_ms(ms)} | {wall} "
                f"| {_num(r['final_success'], '.2f')} | {vs} | {vs_ref} |"
            )
        if episodes:
            head = " | ".join(f"success after {e}" for e in episodes)
            head2 = " | ".join(f"path ratio after {e}" for e in episodes)
            lines += [
                "",
                f"Greedy policy after 1 to {episodes[-1]} training episodes (full evaluations; a "
                "contender that does not learn is the same after any number):",
                "",
                f"| contender | {head} | {head2} |",
                "|---|" + "---|" * (2 * len(episodes)),
            ]
            for r in rows:
                pts = [r["checkpoints"].get(str(e), {"runs": 0}) for e in episodes]
                succ = " | ".join(_num(p.get("success"), ".2f") for p in pts)
                ratio = " | ".join(_cell_ratio(p.get("path_ratio"), p["runs"]) for p in pts)
                lines.append(f"| {r['contender']} | {succ} | {ratio} |")
        best = summary["best_ours"].get(label)
        lines += [
            "",
            f"*ours* = {best}, the fastest of our learner's contenders that reached"
            if best
            else "*ours*: none of our learner's contenders reached the criterion",
        ]
    return "\n".join(lines) + "\n"
