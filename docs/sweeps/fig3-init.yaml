# Does negative reinforcement help on paper-fig3 when V starts flat instead of peaked at the target?
# Run: rbfnav sweep docs/sweeps/fig3-init.yaml --out docs/sweeps/fig3-init
maps: [paper-fig3]
seeds: 20
episodes: 50
grid:
  init: [target, constant]
  negative_reward: [0.0, 0.0001]
eval_starts: 100
