"""A replanner under the freespace assumption: the behaviour of D* Lite (Koenig and Likhachev, 2002).

The robot knows the target and the world's outer rectangle, and reads the
learner's ring of range sensors (``n_candidates`` rays up to ``ring_range``).
Every obstacle point a ray hits is remembered in a grid of ``cell`` metres.
The planner treats every cell it has not seen occupied as free, grows the
remembered cells by the robot's radius plus ``ring_margin`` (the
configuration space), and keeps the geodesic distance to the target disc over
that grid by fast marching (scikit-fmm), computed again whenever new points
arrive. Each decision takes the ring direction whose learning-step end point
has the least distance. The memory is kept across episodes; an evaluation
rollout senses and replans too, but on a copy that is dropped at its end, as
the learner's evaluations do not learn.

D* Lite repairs its search incrementally instead of planning again from
scratch; both give the same paths, so this planner has D* Lite's behaviour,
not its speed.
"""

from __future__ import annotations

import math

import numpy as np
import skfmm
from scipy import ndimage

from ..config import Config
from ..maps.world import World
from ..sim import Simulation

#: Radius (metres) of a range reading's ray: a ray, not a body.
RAY = 1e-6


class Replanner:
    """The planner; ``begin`` at a rollout's start, then ``heading`` at every decision."""

    def __init__(self, world: World, config: Config | None = None, cell: float = 0.1):
        self.config = config or Config()
        self.world = world
        self.cell = float(cell)
        c = self.config
        self.sim = Simulation(world, c)
        xmin, ymin, xmax, ymax = world.bounds
        self.origin = (xmin, ymin)
        self.shape = (
            max(2, math.ceil((ymax - ymin) / cell)),
            max(2, math.ceil((xmax - xmin) / cell)),
        )
        self.occupied = np.zeros(self.shape, dtype=bool)
        self.angles = 2.0 * math.pi * np.arange(c.n_candidates) / c.n_candidates
        # the configuration space: obstacles grown by the radius plus the margin, or, where that
        # closes every way to the target (a passage narrower than the margins), by less
        self._discs = []
        for grow in (c.robot_radius + c.ring_margin, c.robot_radius, 0.5 * c.robot_radius):
            k = math.ceil(grow / cell)
            yy, xx = np.mgrid[-k : k + 1, -k : k + 1]
            self._discs.append(xx**2 + yy**2 <= (grow / cell) ** 2)
        ys = ymin + (np.arange(self.shape[0]) + 0.5) * cell
        xs = xmin + (np.arange(self.shape[1]) + 0.5) * cell
        tx, ty = world.target
        self._goal = np.hypot(xs[None, :] - tx, ys[:, None] - ty) - world.target_radius
        self._fields: dict[int, np.ndarray] = {}
        self._kept: np.ndarray | None = None
        self.replans = 0
        """Plans made from scratch so far."""

    # --- memory ---------------------------------------------------------------------
    def frozen(self) -> Replanner:
        """A copy for evaluation: it senses and replans within a rollout, and starts every
        rollout from this planner's memory as it is now."""
        other = object.__new__(Replanner)
        other.__dict__.update(self.__dict__)
        other.occupied = self.occupied.copy()
        other._kept = self.occupied.copy()
        return other

    def begin(self, x: float, y: float) -> None:
        """A new rollout: an evaluation copy forgets what the last rollout saw."""
        if self._kept is not None and not np.array_equal(self.occupied, self._kept):
            self.occupied = self._kept.copy()
            self._fields = {}

    def sense(self, x: float, y: float) -> int:
        """Read the ring at (x, y) and remember the points hit; returns the new cells."""
        c = self.config
        r = self.sim.ranges(x, y, c.n_candidates, c.ring_range, RAY)
        hit = r < c.ring_range - 1e-9
        if not hit.any():
            return 0
        px = x + r[hit] * np.cos(self.angles[hit])
        py = y + r[hit] * np.sin(self.angles[hit])
        i = np.clip(((px - self.origin[0]) / self.cell).astype(int), 0, self.shape[1] - 1)
        j = np.clip(((py - self.origin[1]) / self.cell).astype(int), 0, self.shape[0] - 1)
        new = int((~self.occupied[j, i]).sum())
        if new:
            self.occupied[j, i] = True
            self._fields = {}
        return new

    # --- planning -------------------------------------------------------------------
    def field(self, level: int = 0) -> np.ndarray:
        """The geodesic distance to the target disc over the remembered configuration space, the
        obstacles grown by the ``level``-th growth (inf in them and where they cut the target off)."""
        if level not in self._fields:
            blocked = ndimage.binary_dilation(self.occupied, structure=self._discs[level])
            inside = self._goal <= 0
            blocked &= ~inside  # the target disc is never grown over
            phi = np.ma.MaskedArray(self._goal.copy(), mask=blocked)
            d = skfmm.distance(phi, dx=self.cell)
            f = np.where(np.ma.getmaskarray(d), np.inf, np.ma.filled(d, np.inf))
            f[inside] = 0.0
            self._fields[level] = f
            self.replans += 1
        return self._fields[level]

    def _cells(self, xs: np.ndarray, ys: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        i = np.clip(((xs - self.origin[0]) / self.cell).astype(int), 0, self.shape[1] - 1)
        j = np.clip(((ys - self.origin[1]) / self.cell).astype(int), 0, self.shape[0] - 1)
        return j, i

    def heading(self, x: float, y: float) -> float:
        """Sense, replan if anything new was seen, and head for the ring direction whose
        learning-step end point is nearest the target by the plan (with the largest growth of
        the obstacles that leaves a way to the target)."""
        self.sense(x, y)
        step = self.config.step_length
        ej, ei = self._cells(x + step * np.cos(self.angles), y + step * np.sin(self.angles))
        for level in range(len(self._discs)):
            v = self.field(level)[ej, ei]
            if np.isfinite(v).any():
                return float(self.angles[int(np.argmin(v))])
        # no way left in the memory: go where the most room is
        r = self.sim.ranges(x, y, len(self.angles), self.config.ring_range, RAY)
        return float(self.angles[int(np.argmax(r))])
