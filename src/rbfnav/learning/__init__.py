"""The learning layer: the value function, the learner, checkpoints, model files and the Trainer."""
