# Neurons as wide as their spacing (the library's default), so that V at a centre is mostly its
# neighbours' weights and equation (6)'s update moves V there by a sixth of eta * Delta (0.16).
summary: RBF width equal to the spacing (sigma 0.5 m, spacing 0.5 m, 2.5 learning steps)
choice: width and spacing
extends: paper
config:
  sigma: 0.5
