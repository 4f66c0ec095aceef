"""Planners that know the whole map, as yardsticks for the learners (no learning at all).

Both give a heading for a position and drive the same robot, with the same
reflex, in :class:`rbfnav.policy.envs.NavigationEnv`:

* :class:`GeodesicDescent` follows the steepest descent of the exact
  geodesic distance to the target (fast marching): the best a robot with this
  motion model can do.
* :class:`PotentialField` follows an attractive plus repulsive potential
  (Khatib, 1986): a quadratic well at the target and, within ``d0`` of an
  obstacle, ``k_rep / 2 (1/d - 1/d0)^2``; it can stop in local minima.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..maps.world import World
from ..policy.evaluation import Geodesic


class _GradientPolicy:
    """A heading down the gradient of a scalar field on the world's raster."""

    def __init__(self, world: World, field: np.ndarray):
        self.world = world
        r = world.raster
        self._gy, self._gx = np.gradient(field, r.hy, r.hx)

    def heading(self, x: float, y: float) -> float:
        """The direction of steepest descent at (x, y), in radians."""
        r = self.world.raster
        return math.atan2(-r.sample(self._gy, x, y), -r.sample(self._gx, x, y))


class GeodesicDescent(_GradientPolicy):
    """Steepest descent on the geodesic distance to the target disc, with obstacles grown by ``inflate``.

    Growing the obstacles by the robot's radius plus its sensor range keeps
    the body clear of them, so the reflex never fires: the shortest way this
    robot can take (``inflate=0`` gives the point robot's geodesic).
    """

    def __init__(self, world: World, inflate: float = 0.2):
        d = Geodesic(world, inflate).distance
        far = np.nanmax(d) * 2 + 1.0
        super().__init__(world, np.where(np.isfinite(d), d, far))


@dataclass(frozen=True)
class PotentialGains:
    """Gains of the potential field."""

    k_att: float = 1.0
    """Weight of the attractive well, 1/2 k_att |x - target|^2."""
    k_rep: float = 0.5
    """Weight of the repulsive term near obstacles."""
    d0: float = 0.6
    """Distance (metres) within which obstacles repel."""


class PotentialField(_GradientPolicy):
    """Khatib's artificial potential field: attraction to the target, repulsion within ``d0`` of obstacles."""

    def __init__(self, world: World, gains: PotentialGains | None = None):
        gains = gains or PotentialGains()
        r = world.raster
        d = np.maximum(world.raster_clearance, 1e-3)
        xs, ys = r.centres()
        tx, ty = world.target
        att = 0.5 * gains.k_att * ((xs[None, :] - tx) ** 2 + (ys[:, None] - ty) ** 2)
        rep = np.where(d < gains.d0, 0.5 * gains.k_rep * (1.0 / d - 1.0 / gains.d0) ** 2, 0.0)
        super().__init__(world, att + rep)
