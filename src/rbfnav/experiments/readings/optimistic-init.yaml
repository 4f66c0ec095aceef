# Initial V at the scale of an obstacle-free world (the library's default), not 0.001 of it.
summary: initial V optimistic (the obstacle-free world's values, scale 1)
choice: initial V
extends: paper
config:
  init_scale: 1.0
