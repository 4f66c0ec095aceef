"""Stable-Baselines3 trains on the environment unmodified: a few hundred PPO steps, then a round trip."""

import copy

import gymnasium as gym
import numpy as np
import torch
from stable_baselines3 import PPO

import rbfnav  # noqa: F401 - registers the environments


def test_ppo_trains_predicts_saves_and_loads(tmp_path):
    torch.set_num_threads(1)
    env = gym.make("rbfnav/Navigation-v0", map="paper-fig3", max_steps=1000)
    model = PPO("MlpPolicy", env, n_steps=128, batch_size=32, n_epochs=2, seed=0, device="cpu")
    model.learn(total_timesteps=256)
    obs, _ = env.reset(seed=1)
    action, _ = model.predict(obs, deterministic=True)
    assert env.action_space.contains(np.asarray(action, dtype=np.float32))
    model.save(tmp_path / "ppo")
    again = PPO.load(tmp_path / "ppo", device="cpu")
    batch = np.stack([env.reset(seed=s)[0] for s in range(6)])
    np.testing.assert_array_equal(
        again.predict(batch, deterministic=True)[0], model.predict(batch, deterministic=True)[0]
    )
    assert torch.__version__.startswith("2.13.0") and not torch.cuda.is_available()


def test_sac_with_the_zoo_hyperparameters_trains_on_the_ring_observation():
    """The peers' sac-ring-zoo contender's pieces: SAC with RL Zoo's MountainCarContinuous
    hyperparameters (gSDE included) on the ring observation, a few hundred steps."""
    from stable_baselines3 import SAC

    from rbfnav.experiments import peers

    torch.set_num_threads(1)
    kwargs = {**peers.ring_view(), "max_steps": 1000}
    env = gym.make("rbfnav/Navigation-v0", map="paper-fig3", **kwargs)
    hp = {**copy.deepcopy(peers.ZOO_SAC_MOUNTAINCAR), "buffer_size": 2_000}
    model = SAC("MlpPolicy", env, seed=0, device="cpu", **hp)
    model.learn(total_timesteps=96)
    assert model.use_sde and model.policy.net_arch == [64, 64]
    obs, _ = env.reset(seed=1)
    assert obs.shape == (4 + 36,)
    action, _ = model.predict(obs, deterministic=True)
    assert env.action_space.contains(np.asarray(action, dtype=np.float32))
