# A second "complicated environment" for the gradual-learning claim (section 4.3, Fig. 6), drawn
# from the paper's description before any run on it: from far starts "the robot wasn't even able
# to finish a single episode", because the way to the target runs into traps, while the start
# discs of gradual learning, centred on the target, grow through free space that is as near by
# path as by straight line (unlike paper-fig6's serpentine, whose discs cross walls).
# Eight cups (0.15 m walls) open away from the target, so that a robot heading straight for the
# target from outside drives into one and the 135-degree reflex leaves it inside: four of 1.6 m
# width, 1.2 m deep, with their backs 1.3 m from the target, and four of 1.8 m, 1.3 m deep, on the
# diagonals with their backs 2.8 m away. The gaps between cups are 0.55 m or wider.
name: paper-fig6-traps
size: [10.0, 10.0]
target: [5.0, 5.0]
target_radius: 0.3
obstacles:
  - {type: polygon, points: [[6.3, 4.2], [6.45, 4.2], [6.45, 5.8], [6.3, 5.8]]}  # 0 deg, back
  - {type: polygon, points: [[6.45, 4.2], [7.5, 4.2], [7.5, 4.35], [6.45, 4.35]]}  # 0 deg, side
  - {type: polygon, points: [[6.45, 5.65], [7.5, 5.65], [7.5, 5.8], [6.45, 5.8]]}  # 0 deg, side
  - {type: polygon, points: [[5.8, 6.3], [5.8, 6.45], [4.2, 6.45], [4.2, 6.3]]}  # 90 deg, back
  - {type: polygon, points: [[5.8, 6.45], [5.8, 7.5], [5.65, 7.5], [5.65, 6.45]]}  # 90 deg, side
  - {type: polygon, points: [[4.35, 6.45], [4.35, 7.5], [4.2, 7.5], [4.2, 6.45]]}  # 90 deg, side
  - {type: polygon, points: [[3.7, 5.8], [3.55, 5.8], [3.55, 4.2], [3.7, 4.2]]}  # 180 deg, back
  - {type: polygon, points: [[3.55, 5.8], [2.5, 5.8], [2.5, 5.65], [3.55, 5.65]]}  # 180 deg, side
  - {type: polygon, points: [[3.55, 4.35], [2.5, 4.35], [2.5, 4.2], [3.55, 4.2]]}  # 180 deg, side
  - {type: polygon, points: [[4.2, 3.7], [4.2, 3.55], [5.8, 3.55], [5.8, 3.7]]}  # 270 deg, back
  - {type: polygon, points: [[4.2, 3.55], [4.2, 2.5], [4.35, 2.5], [4.35, 3.55]]}  # 270 deg, side
  - {type: polygon, points: [[5.65, 3.55], [5.65, 2.5], [5.8, 2.5], [5.8, 3.55]]}  # 270 deg, side
  - {type: polygon, points: [[7.616, 6.344], [7.722, 6.45], [6.45, 7.722], [6.344, 7.616]]}  # 45 deg, back
  - {type: polygon, points: [[7.722, 6.45], [8.536, 7.263], [8.429, 7.369], [7.616, 6.556]]}  # 45 deg, side
  - {type: polygon, points: [[6.556, 7.616], [7.369, 8.429], [7.263, 8.536], [6.45, 7.722]]}  # 45 deg, side
  - {type: polygon, points: [[3.656, 7.616], [3.55, 7.722], [2.278, 6.45], [2.384, 6.344]]}  # 135 deg, back
  - {type: polygon, points: [[3.55, 7.722], [2.737, 8.536], [2.631, 8.429], [3.444, 7.616]]}  # 135 deg, side
  - {type: polygon, points: [[2.384, 6.556], [1.571, 7.369], [1.464, 7.263], [2.278, 6.45]]}  # 135 deg, side
  - {type: polygon, points: [[2.384, 3.656], [2.278, 3.55], [3.55, 2.278], [3.656, 2.384]]}  # 225 deg, back
  - {type: polygon, points: [[2.278, 3.55], [1.464, 2.737], [1.571, 2.631], [2.384, 3.444]]}  # 225 deg, side
  - {type: polygon, points: [[3.444, 2.384], [2.631, 1.571], [2.737, 1.464], [3.55, 2.278]]}  # 225 deg, side
  - {type: polygon, points: [[6.344, 2.384], [6.45, 2.278], [7.722, 3.55], [7.616, 3.656]]}  # 315 deg, back
  - {type: polygon, points: [[6.45, 2.278], [7.263, 1.464], [7.369, 1.571], [6.556, 2.384]]}  # 315 deg, side
  - {type: polygon, points: [[7.616, 3.444], [8.429, 2.631], [8.536, 2.737], [7.722, 3.55]]}  # 315 deg, side
