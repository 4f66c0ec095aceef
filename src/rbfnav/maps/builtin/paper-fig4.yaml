# Fig. 4 of the paper: bounded rooms with entrances.
# Two rooms on the left open only on their far (left) side into a 1.2 m corridor
# that leads right to the open area holding the target. A robot in a room that
# heads straight for the target meets the room's right wall; leaving means moving
# away from the target first, which is where negative reinforcement builds traps.
name: paper-fig4
size: [12.0, 8.0]
target: [10.0, 4.0]
target_radius: 0.3
obstacles:
  # room A (top left): right wall and bottom wall, door at x < 1.4
  - {type: rectangle, min: [4.0, 4.6], max: [4.1, 8.0]}
  - {type: rectangle, min: [1.4, 4.6], max: [4.1, 4.7]}
  # room B (bottom left): right wall and top wall, door at x < 1.4
  - {type: rectangle, min: [4.0, 0.0], max: [4.1, 3.4]}
  - {type: rectangle, min: [1.4, 3.3], max: [4.1, 3.4]}
  # a third room (top right of the corridor mouth), door facing up, away from the target
  - {type: rectangle, min: [6.0, 5.0], max: [8.5, 5.1]}
  - {type: rectangle, min: [6.0, 5.0], max: [6.1, 7.0]}
  - {type: rectangle, min: [8.4, 5.0], max: [8.5, 7.0]}
