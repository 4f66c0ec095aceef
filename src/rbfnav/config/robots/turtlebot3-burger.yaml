# ROBOTIS TurtleBot3 Burger. Sources: the ROBOTIS e-Manual, TurtleBot3 specifications
# (https://emanual.robotis.com/docs/en/platform/turtlebot3/features/): maximum translational
# velocity 0.22 m/s, maximum rotational velocity 2.84 rad/s, size 138 x 178 x 192 mm (L x W x H);
# and its LDS-01 lidar (https://emanual.robotis.com/docs/en/platform/turtlebot3/appendix_lds_01/):
# 360 samples a turn (1 degree), range 120 to 3,500 mm, accuracy +-15 mm from 120 to 499 mm and
# +-5 % from 500 to 3,500 mm.
# The body is the disc around the 138 x 178 mm footprint (a radius of 113 mm). The accuracy is
# read as Gaussian: sigma 0.015 m, and 0.05 of the range beyond 0.5 m, the larger of the two
# (sigma_fraction; one reading of "accuracy", a bound read as one standard deviation, which is the
# conservative side). ROBOTIS gives no acceleration limits, dropout rate, odometry noise or
# localisation error: the acceleration limits are the ones Nav2's TurtleBot3 configuration
# commonly uses (2.5 m/s^2, 3.2 rad/s^2), and the localised error a typical AMCL estimate's
# (5 cm, 0.05 rad). The odometry noise is applied every 0.1 s step: a sigma of 10 % of each
# step's rotation and translation (alpha1 = alpha3 = 0.01), 0.1 rad per metre driven
# (alpha2 = 0.01 rad^2/m^2) and 1 cm per radian turned (alpha4 = 1e-4 m^2/rad^2). Nav2 AMCL's
# defaults (0.2 each) are not per step: they are for the filter's updates (every 0.25 m or
# 0.2 rad) of a robot its documentation calls sloppy, and alpha4 = 0.2 at one step's turn of
# 0.28 rad would move the body 0.13 m (1.3 m/s, six times its top speed). Those figures are ours
# to change, and the robustness benchmark scales all the noise together (docs/robots.md).
description: ROBOTIS TurtleBot3 Burger with its LDS-01 lidar, wheel odometry and AMCL-like localisation
radius: 0.113
# The forward sensor grows the body by 1 cm, the default footprint_padding of Nav2's costmaps
# (docs.nav2.org, Costmap 2D): a way a lost ring reading shows free, or one past an obstacle's
# corner, then stops the body before it comes within 1 cm of the obstacle. Where a move truly
# ends, and every metric, is the true body's.
padding: 0.01
kinematics:
  model: differential
  dt: 0.1
  max_speed: 0.22
  max_turn_rate: 2.84
  max_accel: 2.5
  max_turn_accel: 3.2
  turning: in-place
  turn_in_place_above: 0.5
sensing:
  range: 3.5
  min_range: 0.12
  beams: 360
  sigma: 0.015
  sigma_fraction: 0.05
  dropout: 0.01
motion_noise:
  alphas: [0.01, 0.01, 0.01, 0.0001]  # per step: see above
localisation:
  mode: localised
  sigma_xy: 0.05
  sigma_theta: 0.05
  correlation: 2.0
