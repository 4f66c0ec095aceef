# Fig. 5 of the paper: obstacles the robot must bypass on its way to the target.
# A tall block, a disc and a polygon stand between the left of the world and the target.
name: paper-fig5
size: [10.0, 10.0]
target: [9.0, 5.0]
target_radius: 0.3
obstacles:
  - {type: rectangle, min: [3.0, 3.0], max: [4.0, 8.5]}
  - {type: circle, center: [6.5, 3.0], radius: 1.0}
  - {type: polygon, points: [[5.5, 5.5], [7.5, 5.0], [7.0, 7.5], [6.0, 8.0]]}
