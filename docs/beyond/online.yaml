# The fast preset judged frozen and judged as the replanner is (greedy_planning: dyna, planning
# every 5 learning steps: the fast-online preset), on the ablation's maps, seeds and criterion:
# the clearances and contacts of its paths. Run with
#   rbfnav ablate docs/beyond/online.yaml --out docs/beyond/online --jobs 1
maps: [paper-fig3, paper-fig4, paper-fig5, paper-fig6]
seeds: 20
base: fast
criterion: {name: v2, success_rate: 0.98, path_ratio_median: 1.12, max_episodes: 100}
variants:
  fast: {}
  fast-online: {greedy_planning: dyna, dyna_every: 5}
