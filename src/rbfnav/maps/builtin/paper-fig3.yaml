# Fig. 3 of the paper: one obstacle between the start area and the target.
# A 10 m square; a 1 m x 5 m block stands between the left half and the target.
name: paper-fig3
size: [10.0, 10.0]
target: [8.5, 5.0]
target_radius: 0.3
obstacles:
  - {type: rectangle, min: [4.5, 2.5], max: [5.5, 7.5]}
