# The ablation of docs/beyond.md: the paper's learner, the "fast" preset built up one idea at a
# time, then the preset with one idea taken out. Run with
#   rbfnav ablate docs/beyond/ablation.yaml --out docs/beyond/ablation
maps: [paper-fig3, paper-fig4, paper-fig5, paper-fig6]
seeds: 20
# criterion v2 (blocked starts, the body's optimum, failures as inf, p90 <= 1.5, an evaluation before
# training) with stricter success and median thresholds
criterion: {name: v2, success_rate: 0.98, path_ratio_median: 1.12, max_episodes: 100}
variants:
  paper-basic: {}
  +ring: &ring {candidate_filter: ring}
  +lookahead: &lookahead {<<: *ring, update: lookahead, eta: 1.0}
  +phi: &phi {<<: *lookahead, spread: phi}
  +replay: {<<: *phi, replay_sweeps: 3}
  +dyna: &dyna {<<: *phi, dyna: sweep, ring_range: 2.5}
  +fine-grid: &fine {<<: *dyna, grid_spacing: 0.1, sigma: 0.05}
  +plan-in-episode: &inep {<<: *fine, dyna_every: 25}
  +exploring-starts: &explore {<<: *inep, start_offers: 4}
  +graded-margin: &graded {<<: *explore, plan_margin: graded}
  fast: &fast {<<: *graded, stall_window: 6}
  fast-cut-margin: {<<: *fast, plan_margin: cut}
  fast-coarse-grid: {<<: *fast, grid_spacing: 0.5, sigma: 0.5}
  fast-short-ring: {<<: *fast, ring_range: 1.0}
  fast-nearest: {<<: *fast, spread: nearest}
  fast-td: {<<: *fast, update: td, eta: 0.1, spread: nearest}
