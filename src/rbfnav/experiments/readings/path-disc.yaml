# Gradual learning's "close neighbourhood of the target" measured by the robot's way to it (the
# body's shortest path, by fast marching), not straight: a Euclidean disc holds starts across a
# wall, far by path, within 50 episodes. The radius grows from gradual_r0 so that the disc holds
# the map's farthest start point at episode 500 (the paper: "about 500 episodes"), a growth the
# map gives before the run (gradual_episodes), not tuned. Argued in docs/algorithm.md and
# committed before any run of the claims on it.
summary: gradual start disc measured by path, reaching the farthest point at episode 500
choice: gradual learning's neighbourhood and its growth
extends: paper
config:
  gradual_metric: path
  gradual_episodes: 500
