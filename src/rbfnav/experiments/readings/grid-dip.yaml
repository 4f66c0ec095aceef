# The paper reading as it ran before its correction (docs/algorithm.md, "V's maximum at the
# target"): the grid neurons inside the target disc are scaled by init_scale like every other, so
# V dips at the target (0.001 r there against r at the target neuron) and nothing inside the disc
# ever updates it. Kept so that the published tables can be made again; reported, not counted.
summary: the paper reading with a dip of V at the target (the reproduction before its correction)
choice: the initial weights inside the target disc (scaled, not r)
extends: paper
config:
  disc_init: scaled
