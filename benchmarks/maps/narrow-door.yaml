# A trap of the kind the fast preset falls into on real warehouse maps (the issue on real maps):
# a wall across the world with, on the straight way to the target, a 0.15 m slit narrower than the
# 0.2 m body, and near the right wall a 0.5 m door (2.5 body diameters) that the body can pass only
# well centred (with the ring's 0.1 m margin it needs 0.4 m).
name: narrow-door
size: [10.0, 10.0]
target: [5.0, 8.5]
target_radius: 0.3
obstacles:
  - {type: rectangle, min: [0.0, 4.9], max: [4.925, 5.1]}
  - {type: rectangle, min: [5.075, 4.9], max: [9.0, 5.1]}
  - {type: rectangle, min: [9.5, 4.9], max: [10.0, 5.1]}
