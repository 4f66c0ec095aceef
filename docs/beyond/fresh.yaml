# The fast preset on maps the project does not ship, made by the tests' generator
# (`python -m rbfnav.maps.generate docs/beyond/maps`): rooms with doors (our YAML), a U-trap facing the
# start side, a clutter of circles and polygons, and rooms with doors as a ROS map_server map.
# Run with
#   rbfnav ablate docs/beyond/fresh.yaml --out docs/beyond/fresh
maps: [maps/rooms-0.yaml, maps/u-trap-0.yaml, maps/clutter-0.yaml, maps/rooms-ros-0.yaml]
seeds: 20
base: fast
# criterion v1 (uniform starts, median over successes): the table of docs/beyond.md was made under it
criterion: {name: v1, success_rate: 0.98, path_ratio_median: 1.12, max_episodes: 100}
variants:
  paper-basic: {candidate_filter: "off", ring_range: 1.0, update: td, eta: 0.1, spread: nearest,
                dyna: "off", dyna_every: 0, plan_margin: cut, stall_window: 0, grid_spacing: 0.5,
                sigma: 0.5, start_offers: 1}
  fast: {}
  fast-uniform-starts: {start_offers: 1}
