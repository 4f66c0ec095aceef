"""The robot: a round body moving at constant speed, a forward range sensor, the reflex and the bypass.

The motion and the behaviours run inside the compiled episode loop
(:mod:`rbfnav.core.loop`, through :class:`rbfnav.sim.Simulation`). The robot model:

* **Motion.** Each simulation step t_s the centre moves ``speed`` metres along
  the heading psi, never closer to an obstacle than its ``robot_radius``.
* **Sensor.** A forward range sensor reports how far the body can move along
  psi before touching an obstacle (an exact swept-disc test). An obstacle
  within ``sensor_range`` stops the robot.
* **Reflex** (section 3). Stop, turn left or right at random by 135 degrees,
  go straight ``reflex_steps`` steps (turning again if blocked again).
* **Bypass** (section 4.2). Instead of the reflex, follow the obstacle's
  boundary on a random side for a fixed or random number of steps; the
  boundary follower scans its range sensor from the obstacle's side outwards.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from .config import Config
    from .maps.world import World


def step_cap(world: World, config: Config) -> int:
    """The episode step cap: ``config.max_steps``, or ten world diagonals of travel when None."""
    if config.max_steps is not None:
        return config.max_steps
    xmin, ymin, xmax, ymax = world.bounds
    return math.ceil(10.0 * math.hypot(xmax - xmin, ymax - ymin) / config.speed)
