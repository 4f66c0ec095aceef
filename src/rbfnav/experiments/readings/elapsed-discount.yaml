# A reflex or bypass that lasts k learning intervals of time is discounted as k learning steps.
summary: gamma^k across a reflex or bypass of k learning intervals, not one gamma
choice: discount across a reflex or bypass
extends: paper
config:
  discount: elapsed
