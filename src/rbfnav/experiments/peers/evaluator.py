"""Greedy rollouts of a policy that acts through the ``rbfnav`` environments, judged by a criterion."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from ...config import Config
from ...maps.world import World
from ...policy.evaluation import (
    BandedGeodesic,
    Evaluation,
    Geodesic,
    Rollout,
    geodesic,
)
from ..protocol import (
    Criterion,
    criterion_starts,
)

Policy = Callable[[np.ndarray], Sequence[Any]]
"""A batch of observations (n, 4) to n actions of the environment."""


def _reset_seed(eval_seed: int, k: int) -> int:
    """The environment seed of evaluation rollout ``k`` (the reflex's random turns)."""
    return int(np.random.SeedSequence([eval_seed, k, 0xE7A1]).generate_state(1)[0])


def body_geodesic(world: World, config: Config, criterion: Criterion) -> Geodesic | BandedGeodesic:
    """The geodesic distance the criterion measures path ratios by (the body's or a point's)."""
    return geodesic(world, config.robot_radius if criterion.optimum == "body" else 0.0)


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
