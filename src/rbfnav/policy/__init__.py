"""Using a policy: greedy rollouts and their metrics, the Gymnasium environments, the SB3-shaped agent."""
