# paper-fig6's layout with walls 0.5 m thick: twice the paper reading's RBF width (sigma 0.25 m),
# so that no neuron's Gaussian reaches across a wall to the band behind it with much of its
# weight. On paper-fig6 the 0.2 m walls are thinner than sigma, and V leaks through them: from
# under the wall below the target, V through the Gaussians is far above what the 15 m detour is
# worth (docs/maps.md). Drawn for the gradual-learning claim (section 4.3) before any run of the
# claim on it. The walls keep paper-fig6's centre lines, the clutter and the target its places;
# the bands are 2.1 to 2.25 m wide, the gaps at the walls' ends 1.5 m.
name: paper-fig6-thick
size: [10.0, 10.0]
target: [1.5, 8.8]
target_radius: 0.3
obstacles:
  - {type: rectangle, min: [0.0, 2.25], max: [8.5, 2.75]}
  - {type: rectangle, min: [1.5, 4.85], max: [10.0, 5.35]}
  - {type: rectangle, min: [0.0, 7.35], max: [8.5, 7.85]}
  - {type: circle, center: [4.0, 1.2], radius: 0.5}
  - {type: rectangle, min: [5.0, 3.4], max: [5.6, 4.2]}
  - {type: polygon, points: [[3.0, 5.8], [4.2, 6.0], [3.6, 6.8]]}
  - {type: circle, center: [6.5, 8.8], radius: 0.4}
