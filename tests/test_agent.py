"""The SB3-shaped agent: learn, predict in the environment, save and load with identical predictions."""

import gymnasium as gym
import numpy as np

from rbfnav import PRBFAgent


def test_learn_predict_save_load_round_trip(tmp_path):
    env = gym.make("rbfnav/Navigation-v0", map="paper-fig3", max_steps=2000)
    agent = PRBFAgent(env, seed=2).learn(5, progress_bar=False)
    obs, _ = env.reset(seed=0)
    batch = np.stack([env.reset(seed=s)[0] for s in range(8)])
    action, state = agent.predict(obs)
    assert state is None and env.action_space.contains(action)
    agent.save(tmp_path / "agent.npz")
    again = PRBFAgent.load(tmp_path / "agent.npz")
    np.testing.assert_array_equal(again.predict(batch)[0], agent.predict(batch)[0])
    np.testing.assert_array_equal(again.learner.prbf.weights, agent.learner.prbf.weights)
    # training goes on exactly where it stopped
    agent.learn(3, progress_bar=False)
    again.learn(3, progress_bar=False)
    np.testing.assert_array_equal(again.learner.prbf.weights, agent.learner.prbf.weights)


def test_greedy_agent_reaches_the_target_in_the_env():
    env = gym.make("rbfnav/NavigationDiscrete-v0", map="paper-fig3", n_headings=16)
    agent = PRBFAgent(env, seed=0).learn(20, progress_bar=False)
    wins = 0
    for seed in range(10):
        obs, _ = env.reset(seed=seed)
        for _ in range(400):
            obs, _reward, terminated, truncated, _ = env.step(agent.predict(obs)[0])
            if terminated or truncated:
                break
        wins += terminated
    assert wins >= 7


def test_agent_from_a_map_name_uses_continuous_actions():
    agent = PRBFAgent("paper-fig5", seed=1, bypass="random")
    assert agent.config.bypass == "random" and not agent.discrete
    action, _ = agent.predict(np.zeros(4, dtype=np.float32))
    assert action.shape == (1,) and -1.0 <= action[0] <= 1.0
