# The "fast" preset: the paper's setting (unknown map, known target, own sensors, a PRBF value
# function), learned in tens of episodes instead of hundreds. Each line is measured on and off in
# docs/beyond.md; `rbfnav train MAP --preset fast`, and flags or --config override any line.

# A ring of range sensors, one per greedy candidate: candidates whose way is blocked (with the
# body grown by ring_margin) are dropped from the greedy search, and the ring's readings (up to
# ring_range) are remembered as obstacle points.
candidate_filter: ring
ring_margin: 0.1
ring_range: 2.5
# The learning step backs up the best free candidate into the current state (a one-step Bellman
# backup, LRTA*-like), at full step size, moving the neurons near x in proportion to their share.
update: lookahead
eta: 1.0
spread: phi
# Dyna planning: prioritized sweeping over the remembered obstacle points after every episode and
# every 25 learning steps within one.
dyna: sweep
dyna_every: 25
# Neurons that every way within robot_radius + ring_margin of a remembered point cuts off get their
# distance over ways that keep only the body clear, instead of 0, so that a passage narrower than
# the margins does not leave a dip of V at its mouth (the narrow-door trap of docs/beyond.md).
plan_margin: graded
# The stall rule: when the robot has moved less than one learning step's length in 6 learning
# steps, the ring checks the body alone (no margin) for the next 6, so that a passage only the
# margin closes is tried instead of oscillating at its mouth.
stall_window: 6
# Exploring starts: of 4 free start points offered per training episode, take the one farthest
# from where the robot has been.
start_offers: 4
# Neurons as fine as half a learning step, so that a thin wall separates values.
grid_spacing: 0.1
sigma: 0.05
