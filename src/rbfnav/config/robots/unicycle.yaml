# A generic differential-drive robot: the size and speed of the paper's robot (a 0.1 m radius,
# 0.02 m per 0.1 s step), with limits on turning and acceleration, a mildly noisy 360-beam range
# sensor and odometry, and a localised pose estimate. The figures are ours, round and moderate, for
# studies of each effect in isolation (scale them with the noise factor).
description: a generic differential drive with limits and mild noise
radius: 0.1
padding: 0.01          # m the forward sensor grows the body by (Nav2's default footprint padding)
kinematics:
  model: differential
  dt: 0.1              # s per simulation step
  max_speed: 0.2       # m/s: 0.02 m a step, the paper's Config.speed
  max_turn_rate: 6.0   # rad/s: the reflex's 135 degrees in 4 steps
  max_accel: 1.0       # m/s^2: 0.2 s to the top speed
  max_turn_accel: 30.0 # rad/s^2: 0.2 s to the top turn rate
  turning: in-place    # turn on the spot while the heading error exceeds turn_in_place_above
  turn_in_place_above: 0.5  # rad
sensing:
  range: 2.5           # m
  min_range: 0.0
  beams: 360
  sigma: 0.005         # m, Gaussian, at any range
  sigma_fraction: 0.005  # of the range: a reading's sigma is the larger of the two
  dropout: 0.001       # the chance that a reading is lost (read as the sensor's maximum range)
motion_noise:          # the odometry motion model, Thrun et al., Probabilistic Robotics, ch. 5.4,
  # each 0.1 s step: sigma 5 % of its rotation and translation, 0.05 rad per metre driven,
  # 5 mm per radian turned (rad^2/rad^2, rad^2/m^2, m^2/m^2, m^2/rad^2)
  alphas: [0.0025, 0.0025, 0.0025, 0.000025]
localisation:
  mode: localised
  sigma_xy: 0.02       # m
  sigma_theta: 0.02    # rad
  correlation: 1.0     # s, the time over which the estimate's error is redrawn
