# The ablation of docs/beyond.md: the paper's learner, then the "fast" preset built up one idea at
# a time, then the preset with one idea taken out. Run with
#   rbfnav ablate docs/beyond/ablation.yaml --out docs/beyond/ablation
maps: [paper-fig3, paper-fig4, paper-fig5, paper-fig6]
seeds: 20
criterion: {success_rate: 0.98, path_ratio_median: 1.12, max_episodes: 100}
variants:
  paper-basic: {}
  +ring: {candidate_filter: ring}
  +lookahead: {candidate_filter: ring, update: lookahead, eta: 1.0}
  +phi: {candidate_filter: ring, update: lookahead, eta: 1.0, spread: phi}
  +replay: {candidate_filter: ring, update: lookahead, eta: 1.0, spread: phi, replay_sweeps: 3}
  +dyna-coarse: {candidate_filter: ring, update: lookahead, eta: 1.0, spread: phi, dyna: sweep}
  +fine-grid: {candidate_filter: ring, update: lookahead, eta: 1.0, spread: phi, dyna: sweep,
               grid_spacing: 0.1, sigma: 0.05}
  fast: {candidate_filter: ring, update: lookahead, eta: 1.0, spread: phi, dyna: sweep,
         grid_spacing: 0.1, sigma: 0.05, dyna_every: 25}
  fast-no-phi: {candidate_filter: ring, update: lookahead, eta: 1.0, spread: nearest, dyna: sweep,
                grid_spacing: 0.1, sigma: 0.05, dyna_every: 25}
  fast-td: {candidate_filter: ring, update: td, dyna: sweep, grid_spacing: 0.1, sigma: 0.05,
            dyna_every: 25}
