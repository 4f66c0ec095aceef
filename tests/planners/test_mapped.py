"""The map-knowing planners drive the environment's robot; geodesic descent is near-optimal."""

import gymnasium as gym
import numpy as np
import pytest

from rbfnav import Config
from rbfnav.planners.mapped import GeodesicDescent, PotentialField
from rbfnav.policy.evaluation import eval_starts, geodesic


def rollout(env, policy, start, seed):
    env.reset(seed=seed, options={"start": list(start)})
    world = env.unwrapped.world
    while True:
        x, y = env.unwrapped.position
        heading = policy.heading(x, y)
        _, _, terminated, truncated, info = env.step(np.array([heading / np.pi], dtype=np.float32))
        if terminated or truncated:
            return terminated, info["path_length"] / geodesic(world)(*start)


@pytest.mark.parametrize("name", ["paper-fig3", "paper-fig5", "paper-fig6"])
def test_geodesic_descent_is_near_optimal(name):
    env = gym.make("rbfnav/Navigation-v0", map=name)
    world = env.unwrapped.world
    policy = GeodesicDescent(world)
    results = [
        rollout(env, policy, s, k) for k, s in enumerate(eval_starts(world, Config(), 15, 0))
    ]
    wins = [ratio for ok, ratio in results if ok]
    assert len(wins) >= 14
    assert np.median(wins) <= 1.12


def test_potential_field_runs_and_is_no_better_than_the_geodesic():
    env = gym.make("rbfnav/Navigation-v0", map="paper-fig5", max_steps=3000)
    world = env.unwrapped.world
    starts = eval_starts(world, Config(), 10, 0)
    field = [rollout(env, PotentialField(world), s, k) for k, s in enumerate(starts)]
    best = [rollout(env, GeodesicDescent(world), s, k) for k, s in enumerate(starts)]
    assert sum(ok for ok, _ in field) <= sum(ok for ok, _ in best)
    assert any(ok for ok, _ in field)
