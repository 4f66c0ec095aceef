# The "fast-online" preset: the fast preset (everything it sets holds here too), judged as a
# deployed robot, and as the freespace replanner of docs/peers.md, is judged: its sensors and its
# planner stay on in every greedy rollout. Each line is measured in docs/beyond.md;
# `rbfnav train MAP --preset fast-online`, and flags or --config override any line.
extends: fast
# Greedy rollouts (every evaluation) put the ring's readings into a copy of the obstacle memory
# and run Dyna planning on a copy of the weights, restored after each rollout; nothing learns by
# TD there. Model files keep the obstacle memory, so `rbfnav evaluate` judges them the same way.
greedy_planning: dyna
# Dyna planning every 5 learning steps instead of 25, in training and within greedy rollouts: a
# robot entering unseen space plans on what it has just sensed within a metre.
dyna_every: 5
