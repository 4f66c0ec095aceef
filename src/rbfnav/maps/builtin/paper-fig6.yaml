# Fig. 6 of the paper: a complicated environment.
# Three long walls make a serpentine of four 2.3-2.4 m wide bands joined by 1.5 m
# gaps at alternating ends, with clutter in the bands. The target sits at the far
# end of the top band: from the bottom band the shortest path is about 35 m.
name: paper-fig6
size: [10.0, 10.0]
target: [1.5, 8.8]
target_radius: 0.3
obstacles:
  - {type: rectangle, min: [0.0, 2.4], max: [8.5, 2.6]}
  - {type: rectangle, min: [1.5, 5.0], max: [10.0, 5.2]}
  - {type: rectangle, min: [0.0, 7.5], max: [8.5, 7.7]}
  - {type: circle, center: [4.0, 1.2], radius: 0.5}
  - {type: rectangle, min: [5.0, 3.4], max: [5.6, 4.2]}
  - {type: polygon, points: [[3.0, 5.8], [4.2, 6.0], [3.6, 6.8]]}
  - {type: circle, center: [6.5, 8.8], radius: 0.4}
