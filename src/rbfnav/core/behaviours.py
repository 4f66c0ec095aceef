"""Behaviours: what the robot does when its forward sensor sees an obstacle on its way.

The seam here is the contact behaviour (:func:`on_obstacle`):

* ``CONTACT_REFLEX`` (section 3): stop, turn left or right at random by 135
  degrees, go straight ``reflex_steps`` simulation steps.
* ``CONTACT_BYPASS_RANDOM`` and ``CONTACT_BYPASS_FIXED`` (section 4.2): follow
  the obstacle's boundary on a random side, for a random or a fixed number
  of steps (:func:`follow_heading`); the reflex still handles an obstacle met
  while not in the normal mode.
"""

from __future__ import annotations

import math

from . import inline, jit
from .sensors import cast_gathered

# Robot modes.
NORMAL, REFLEX, BYPASS, ESCAPE = 0, 1, 2, 3
#: Angular step (radians) of the boundary-following scan.
FOLLOW_SCAN_STEP = math.radians(10.0)

# Parts of the contact seam (see :func:`on_obstacle`).
CONTACT_REFLEX, CONTACT_BYPASS_RANDOM, CONTACT_BYPASS_FIXED = 0, 1, 2
PARTS = {
    "reflex": CONTACT_REFLEX,
    "bypass-random": CONTACT_BYPASS_RANDOM,
    "bypass-fixed": CONTACT_BYPASS_FIXED,
}


@inline
def on_obstacle(mode, psi, remaining, side, rng, kit, counters):
    """The contact seam: the robot in ``mode`` has an obstacle on its way; returns
    (mode, heading, remaining steps of the behaviour, bypass side).

    ``counters[1]`` counts reflexes and ``counters[2]`` bypasses.
    """
    prm = kit.prm
    code = kit.variant.contact
    if mode == NORMAL and code != CONTACT_REFLEX:
        side = 1.0 if rng.random() < 0.5 else -1.0
        if code == CONTACT_BYPASS_FIXED:
            remaining = prm.bypass_steps
        else:
            remaining = rng.integers(prm.bypass_min_steps, prm.bypass_max_steps + 1)
        counters[2] += 1
        return BYPASS, psi, remaining, side
    psi += 0.75 * math.pi if rng.random() < 0.5 else -0.75 * math.pi
    if mode != ESCAPE:
        mode = REFLEX
        remaining = prm.reflex_steps
    counters[1] += 1
    return mode, psi, remaining, side


@jit
def follow_reach(prm):
    """Look-ahead of the boundary follower, and the reach the geometry index must cover."""
    look = max(2.0 * prm.speed, prm.sensor_range)
    return look, prm.robot_radius + prm.sensor_range + look


@jit
def follow_heading(x, y, psi, side, geo, prm, near, ns, nc):
    """Heuristic bypass (section 4.2): a heading that follows the obstacle's boundary.

    ``side`` = +1 keeps the obstacle on the robot's right, -1 on its left. The
    scan starts pointing at the obstacle's side and turns away from it in
    10-degree steps; the first direction whose way is free for a look-ahead
    (with the body inflated by the sensor range) is taken. Following thus
    keeps about ``sensor_range`` between body and boundary. ``near`` holds
    the obstacles gathered within the follower's reach of (x, y).
    """
    rho = prm.robot_radius + prm.sensor_range
    look, _ = follow_reach(prm)
    a0 = psi - side * 0.5 * math.pi
    n = int(math.floor(1.5 * math.pi / FOLLOW_SCAN_STEP + 0.5)) + 1
    best_t = -1.0
    best = psi
    for k in range(n):
        a = a0 + side * k * FOLLOW_SCAN_STEP
        t = cast_gathered(x, y, math.cos(a), math.sin(a), rho, geo, near, ns, nc)
        if t >= look:
            return a
        if t > best_t:
            best_t = t
            best = a
    return best
