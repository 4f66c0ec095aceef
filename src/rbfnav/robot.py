"""The robot: a round body moving at constant speed, a forward range sensor, the reflex and the bypass.

The motion and the behaviours run inside the compiled episode loop
(:func:`rbfnav.kernels.run_episode`); this module is their Python face. The
robot model:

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

from . import kernels
from .config import Config
from .world import World

_BYPASS = {
    "off": kernels.BYPASS_OFF,
    "random": kernels.BYPASS_RANDOM,
    "fixed": kernels.BYPASS_FIXED,
}


def step_cap(world: World, config: Config) -> int:
    """The episode step cap: ``config.max_steps``, or ten world diagonals of travel when None."""
    if config.max_steps is not None:
        return config.max_steps
    xmin, ymin, xmax, ymax = world.bounds
    return math.ceil(10.0 * math.hypot(xmax - xmin, ymax - ymin) / config.speed)


def params(world: World, config: Config) -> kernels.Params:
    """The kernel's parameter tuple for ``config`` in ``world``."""
    c = config
    xmin, ymin, xmax, ymax = world.bounds
    return kernels.Params(
        speed=c.speed, robot_radius=c.robot_radius, sensor_range=c.sensor_range,
        reflex_steps=c.reflex_steps, learning_interval=c.learning_interval,
        n_candidates=c.n_candidates, max_steps=step_cap(world, c), reward=c.reward, eta=c.eta,
        gamma=c.gamma, negative_reward=c.negative_reward, stuck_check=c.stuck_check,
        stuck_threshold=c.stuck_threshold, stuck_escape_steps=c.stuck_escape_steps,
        bypass=_BYPASS[c.bypass], bypass_steps=c.bypass_steps,
        bypass_min_steps=c.bypass_min_steps, bypass_max_steps=c.bypass_max_steps,
        target_x=world.target[0], target_y=world.target[1], target_radius=world.target_radius,
        xmin=xmin, ymin=ymin, xmax=xmax, ymax=ymax,
        ring=int(c.candidate_filter == "ring"), ring_margin=c.ring_margin,
        lookahead=int(c.update == "lookahead"), spread=int(c.spread == "phi"),
        ring_range=c.ring_range, dyna_every=c.dyna_every if c.dyna != "off" else 0,
    )  # fmt: skip


def geometry(world: World, config: Config) -> kernels.Geometry:
    """The world's obstacles indexed for the sensor: cells as large as the farthest reading needed."""
    _, reach = kernels.follow_reach(params(world, config))
    return world.geometry(reach)


def sense(world: World, config: Config, x: float, y: float, psi: float) -> float:
    """The forward sensor: how far the body at (x, y) can move along heading psi (metres)."""
    return float(
        kernels.cast_disc(
            x, y, math.cos(psi), math.sin(psi), config.robot_radius, world.segments, world.circles
        )
    )


def blocked(world: World, config: Config, x: float, y: float, psi: float) -> bool:
    """True when the sensor sees an obstacle on the way within ``sensor_range``: the reflex fires."""
    return sense(world, config, x, y, psi) <= config.sensor_range
