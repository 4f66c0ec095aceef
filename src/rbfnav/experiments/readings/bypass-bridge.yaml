# The bypass read as a long interval between two learning steps: the first learning step after
# the bypass updates the neuron of the step before it from V where the bypass ended, with one
# gamma (the paper reading until the bypass-stop correction; docs/algorithm.md, "Learning across
# a bypass"). Argued and committed before any run of the claims on it.
summary: one update of equation (6), with one gamma, bridges each bypass (learning does not stop)
choice: learning across a bypass
extends: paper
config:
  bypass_learning: bridge
