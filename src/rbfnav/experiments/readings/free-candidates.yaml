# "Possible robot positions" read as the positions the robot can reach: a ring of range sensors,
# one per candidate, drops the candidates whose way is blocked.
summary: greedy candidates only where the ring of sensors reports the way free
choice: greedy candidates
extends: paper
config:
  candidate_filter: ring
