# Half the paper reading's bypass durations: 100 steps (2 m) fixed, 25 to 200 steps random.
summary: bypass half as long (100 steps fixed, 25 to 200 random)
choice: bypass duration
extends: paper
config:
  bypass_steps: 100
  bypass_min_steps: 25
  bypass_max_steps: 200
