"""TangentBug (Kamon, Rivlin and Rimon, 1998) with the ring's range: a map-free planner with no memory.

The robot knows the target and reads a ring of range sensors: the learner's
ring of the ``fast`` preset (``n_candidates`` directions, up to ``ring_range``,
for the body grown by ``ring_margin``). It switches between two behaviours:

* *motion to goal*: straight for the target when the way there is free;
  otherwise towards the point P of the sensed free space (where a ray of the
  ring ends) that minimises the heuristic distance d(x, P) + d(P, target).
  When that heuristic rises above its least value since motion to goal began,
  the robot is at a local minimum of it, and switches to
* *boundary following*: it keeps the obstacle on the side it was turning
  round, at a fixed gap, and records d_followed, the least distance to the
  target of the points where the ring's rays met that obstacle (the arc of
  rays round the shortest along which the range does not jump) since
  following began. It goes back to motion to goal as soon as a point it can reach
  straight is nearer the target than that (d_reach < d_followed), or the
  target is in free view.

It remembers nothing between rollouts, nor within one beyond d_followed and
the side: the reference for a first trip through an unknown map.
"""

from __future__ import annotations

import math

import numpy as np

from ..config import Config
from ..maps.world import World
from ..sim import Simulation

#: Slack (metres) before a rise of the heuristic, or a fall below d_followed, counts.
SLACK = 0.05
#: Boundary following begins only this many learning steps from the obstacle or nearer.
NEAR = 2.0
#: Gain (radians per metre of error) of boundary following's hold on its gap to the obstacle.
GAIN = 2.0
#: Most a gap error turns the heading away from the obstacle's tangent (radians).
MAX_TURN = math.pi / 4


def _wrap(a: float) -> float:
    """An angle in [-pi, pi)."""
    return (a + math.pi) % (2.0 * math.pi) - math.pi


class TangentBug:
    """The planner (:class:`rbfnav.policy.evaluation.Planner`): ``begin`` at a rollout's start, then
    ``heading`` at every decision."""

    def __init__(self, world: World, config: Config | None = None):
        self.config = config or Config()
        self.world = world
        self.sim = Simulation(world, self.config)
        c = self.config
        self.n = c.n_candidates
        self.reach = c.ring_range
        self.rho = c.robot_radius + c.ring_margin
        self.step = c.step_length
        #: Gap boundary following keeps between the robot's centre and the obstacle.
        self.gap = self.rho + 0.5 * self.step
        self.angles = 2.0 * math.pi * np.arange(self.n) / self.n
        self.begin(0.0, 0.0)

    def begin(self, x: float, y: float) -> None:
        """Forget everything: a new rollout."""
        self.following = False
        self.side = 1.0  # +1: the obstacle on the robot's right
        self.best_h = math.inf
        self.d_followed = math.inf
        self.switches = 0
        self.last_k: int | None = None

    def heading(self, x: float, y: float) -> float:
        """The direction to move in for the next learning step."""
        tx, ty = self.world.target
        d_goal = math.hypot(tx - x, ty - y)
        to_goal = math.atan2(ty - y, tx - x)
        in_view = min(d_goal, self.reach)
        # the target's own ray free as far as the ring reads: heading for its end is the best
        # motion to goal can do; boundary following leaves for it only when its end is nearer
        # the target than the followed boundary
        if self._free(x, y, to_goal, in_view) and (
            not self.following or d_goal - in_view < self.d_followed - SLACK
        ):
            self.following = False
            self.last_k = None
            self.best_h = min(self.best_h, d_goal)
            return to_goal
        r = self.sim.ranges(x, y, self.n, self.reach, self.rho)
        px = x + r * np.cos(self.angles)
        py = y + r * np.sin(self.angles)
        to_target = np.hypot(tx - px, ty - py)
        blocked = r < self.reach - 1e-9
        # the points TangentBug heads for: where a ray ends free on the sensing circle, and the
        # far side of a jump of the range (an obstacle's edge seen from here), a step away or more
        jump = 2.0 * self.step
        edge = (r > np.roll(r, 1) + jump) | (r > np.roll(r, -1) + jump)
        movable = (~blocked | edge) & (r >= self.step)
        h = np.where(movable, r + to_target, np.inf)
        if self.following:
            followed = self._followed(r, blocked, jump)
            if followed.size:
                self.d_followed = min(self.d_followed, float(to_target[followed].min()))
            reach = np.where(movable, to_target, np.inf)
            j = int(np.argmin(reach))
            if reach[j] >= self.d_followed - SLACK:
                return self._follow(x, y)
            # a point it can reach straight is nearer the target than the followed boundary:
            # motion to goal again, for that point first
            self.following = False
            self.switches += 1
            self.best_h = float(h[j])
            self.last_k = j
            return float(self.angles[j])
        k = int(np.argmin(h))
        if not math.isfinite(h[k]):  # no such point: follow the obstacle, or go where most room is
            return self._follow(x, y) if blocked.any() else float(self.angles[int(np.argmax(r))])
        if self.last_k is not None:
            # keep heading for the point chosen before while it is about as good: no dithering
            # between two ways round an obstacle that are about as short
            near = [(self.last_k + j) % self.n for j in (0, -1, 1, -2, 2)]
            kept = min(near, key=lambda q: h[q])
            if h[kept] <= h[k] + SLACK:
                k = kept
        if h[k] > self.best_h + SLACK:
            # a local minimum of the heuristic: the obstacle that raised it blocks the way
            if r.min() > NEAR * self.step:
                # still far from it: go to its point nearest the target first
                j = int(np.argmin(np.where(blocked, to_target, np.inf)))
                return float(self.angles[j])
            # next to it: follow it, on the side the robot was turning to
            a_near = self._nearest(x, y)[0]
            self.side = 1.0 if _wrap(float(self.angles[k]) - a_near) > 0.0 else -1.0
            self.following = True
            self.last_k = None
            self.switches += 1
            followed = self._followed(r, blocked, jump)
            self.d_followed = float(to_target[followed].min()) if followed.size else math.inf
            return self._follow(x, y)
        self.best_h = min(self.best_h, float(h[k]))
        self.last_k = k
        return float(self.angles[k])

    def _followed(self, r: np.ndarray, blocked: np.ndarray, jump: float) -> np.ndarray:
        """The rays that meet the followed obstacle: the arc of blocked rays round the shortest
        one along which the range does not jump (the obstacle's visible boundary)."""
        if not blocked.any():
            return np.empty(0, dtype=np.int64)
        k0 = int(np.argmin(r))
        arc = [k0]
        for direction in (1, -1):
            k = k0
            for _ in range(self.n - 1):
                q = (k + direction) % self.n
                if q == k0 or not blocked[q] or abs(r[q] - r[k]) > jump:
                    break
                arc.append(q)
                k = q
        return np.unique(np.array(arc, dtype=np.int64))

    def _free(self, x: float, y: float, angle: float, distance: float) -> bool:
        """Whether the grown body can move ``distance`` along ``angle`` (one exact reading)."""
        reading = self.sim.ranges(x, y, 1, distance, self.rho, psi=angle)[0]
        return bool(reading >= distance - 1e-9)

    def _nearest(self, x: float, y: float) -> tuple[float, float]:
        """Direction and distance of the nearest obstacle point the ring's rays see."""
        rays = self.sim.ranges(x, y, self.n, self.reach, 1e-6)
        k = int(np.argmin(rays))
        return float(self.angles[k]), float(rays[k])

    def _follow(self, x: float, y: float) -> float:
        """Boundary following: along the nearest obstacle's tangent, the obstacle on ``side``,
        turned to hold the gap; if that way is not free for a step, turned further away from
        the obstacle until it is."""
        a_near, d_near = self._nearest(x, y)
        turn = max(-MAX_TURN, min(MAX_TURN, GAIN * (self.gap - d_near)))
        a = a_near + self.side * (0.5 * math.pi + turn)
        for j in range(self.n):
            b = a + self.side * 2.0 * math.pi * j / self.n
            if self._free(x, y, b, self.step):
                return _wrap(b)
        return _wrap(a)
