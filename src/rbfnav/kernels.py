"""The compiled hot loop: the only module that imports numba.

It holds, as small pure functions of arrays and scalars:

* the exact geometry behind the robot's range sensor (a disc swept along a ray
  against segments and circles);
* the normalised RBF value function V(x) and the nearest neuron;
* one episode of the paper's section 3: simulation steps t_s, the 135-degree
  reflex, the greedy search on a circle (Fig. 2), the TD update of equation (6),
  and the improvements of section 4 (negative reinforcement with the stuck
  check, heuristic bypass).

All randomness comes from the ``numpy.random.Generator`` passed in, so a seeded
generator gives the same episode bit for bit.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

INF = math.inf
#: Gap (metres) kept between the robot's body and an obstacle after a clipped move.
CONTACT_GAP = 1e-9

# Robot modes.
NORMAL, REFLEX, BYPASS, ESCAPE = 0, 1, 2, 3
# Bypass modes.
BYPASS_OFF, BYPASS_RANDOM, BYPASS_FIXED = 0, 1, 2
#: Angular step (radians) of the boundary-following scan.
FOLLOW_SCAN_STEP = math.radians(10.0)


class Params(NamedTuple):
    """Scalar parameters of an episode, in the kernel's units (see :class:`rbfnav.config.Config`)."""

    speed: float
    robot_radius: float
    sensor_range: float
    reflex_steps: int
    learning_interval: int
    n_candidates: int
    max_steps: int
    reward: float
    eta: float
    gamma: float
    negative_reward: float
    stuck_check: int
    stuck_threshold: float
    stuck_escape_steps: int
    bypass: int
    bypass_steps: int
    bypass_min_steps: int
    bypass_max_steps: int
    target_x: float
    target_y: float
    target_radius: float
    xmin: float
    ymin: float
    xmax: float
    ymax: float


class Net(NamedTuple):
    """The PRBF network: grid centres (row-major, x fastest) followed by the target neuron."""

    centers: np.ndarray
    inv_two_sigma2: float
    gx0: float
    gy0: float
    ghx: float
    ghy: float
    gnx: int
    gny: int


# --- geometry -------------------------------------------------------------------


@njit(cache=True)
def _cast_circle(px, py, ux, uy, cx, cy, r):
    """Distance along unit (ux, uy) from p until p is within r of c (0 if already and closing)."""
    dx = cx - px
    dy = cy - py
    b = ux * dx + uy * dy
    c = dx * dx + dy * dy - r * r
    if c <= 0.0:
        return 0.0 if b > 0.0 else INF
    if b <= 0.0:
        return INF
    disc = b * b - c
    if disc < 0.0:
        return INF
    return c / (b + math.sqrt(disc))  # = b - sqrt(disc), without cancellation


@njit(cache=True)
def _cast_segment(px, py, ux, uy, rho, ax, ay, bx, by):
    """Distance a disc of radius rho at p travels along u before touching segment ab."""
    best = min(_cast_circle(px, py, ux, uy, ax, ay, rho), _cast_circle(px, py, ux, uy, bx, by, rho))
    ex = bx - ax
    ey = by - ay
    ll = ex * ex + ey * ey
    if ll <= 0.0:
        return best
    inv = 1.0 / math.sqrt(ll)
    nx = -ey * inv
    ny = ex * inv
    s0 = nx * (px - ax) + ny * (py - ay)
    rate = nx * ux + ny * uy
    if s0 * rate >= 0.0:  # not closing on the segment's line
        return best
    gap = abs(s0) - rho
    t = 0.0 if gap <= 0.0 else gap / abs(rate)
    hx = px + t * ux - ax
    hy = py + t * uy - ay
    q = (hx * ex + hy * ey) / ll
    if 0.0 <= q <= 1.0 and t < best:
        best = t
    return best


@njit(cache=True)
def cast_disc(px, py, ux, uy, rho, segs, circles):
    """Free distance for a disc of radius rho at (px, py) moving along unit (ux, uy).

    This is the robot's forward range sensor and its motion limit at once:
    exact against segments (capsules) and circles.
    """
    best = INF
    for i in range(segs.shape[0]):
        t = _cast_segment(px, py, ux, uy, rho, segs[i, 0], segs[i, 1], segs[i, 2], segs[i, 3])
        if t < best:
            best = t
    for i in range(circles.shape[0]):
        t = _cast_circle(px, py, ux, uy, circles[i, 0], circles[i, 1], circles[i, 2] + rho)
        if t < best:
            best = t
    return best


@njit(cache=True)
def clearance(px, py, segs, circles):
    """Distance from (px, py) to the nearest segment or circle surface."""
    best = INF
    for i in range(segs.shape[0]):
        ax, ay, bx, by = segs[i, 0], segs[i, 1], segs[i, 2], segs[i, 3]
        ex = bx - ax
        ey = by - ay
        ll = ex * ex + ey * ey
        q = 0.0
        if ll > 0.0:
            q = min(1.0, max(0.0, ((px - ax) * ex + (py - ay) * ey) / ll))
        dx = px - (ax + q * ex)
        dy = py - (ay + q * ey)
        d = math.sqrt(dx * dx + dy * dy)
        if d < best:
            best = d
    for i in range(circles.shape[0]):
        d = abs(math.hypot(px - circles[i, 0], py - circles[i, 1]) - circles[i, 2])
        if d < best:
            best = d
    return best


@njit(cache=True)
def clearance_many(xs, ys, segs, circles):
    """:func:`clearance` of many points."""
    out = np.empty(xs.shape[0])
    for k in range(xs.shape[0]):
        out[k] = clearance(xs[k], ys[k], segs, circles)
    return out


# --- the PRBF value function ----------------------------------------------------


@njit(cache=True)
def value(x, y, weights, centers, inv_two_sigma2):
    """V(x) = sum_p y_p phi_p(x) / sum_p phi_p(x), Gaussian phi (log-sum-exp stabilised)."""
    n = centers.shape[0]
    dmin = INF
    for p in range(n):
        dx = x - centers[p, 0]
        dy = y - centers[p, 1]
        d2 = dx * dx + dy * dy
        if d2 < dmin:
            dmin = d2
    num = 0.0
    den = 0.0
    for p in range(n):
        dx = x - centers[p, 0]
        dy = y - centers[p, 1]
        phi = math.exp(-(dx * dx + dy * dy - dmin) * inv_two_sigma2)
        num += weights[p] * phi
        den += phi
    return num / den


@njit(cache=True)
def values(xs, ys, weights, centers, inv_two_sigma2):
    """:func:`value` at many points."""
    out = np.empty(xs.shape[0])
    for k in range(xs.shape[0]):
        out[k] = value(xs[k], ys[k], weights, centers, inv_two_sigma2)
    return out


@njit(cache=True)
def nearest_neuron(x, y, centers, gx0, gy0, ghx, ghy, gnx, gny):
    """Index of the neuron closest to (x, y): grid arithmetic, then the target neuron."""
    i = min(max(int(math.floor((x - gx0) / ghx + 0.5)), 0), gnx - 1)
    j = min(max(int(math.floor((y - gy0) / ghy + 0.5)), 0), gny - 1)
    k = j * gnx + i
    t = centers.shape[0] - 1
    dg = (x - centers[k, 0]) ** 2 + (y - centers[k, 1]) ** 2
    dt = (x - centers[t, 0]) ** 2 + (y - centers[t, 1]) ** 2
    return t if dt < dg else k


# --- behaviours -------------------------------------------------------------------


@njit(cache=True)
def greedy_heading(x, y, psi, weights, net, prm):
    """Point 1 of section 3 (Fig. 2): the heading to the best of K points on the reachable circle.

    Candidates start at the current heading, so ties keep the robot going
    straight; candidates outside the world's outer rectangle are skipped.
    """
    radius = prm.speed * prm.learning_interval
    best_v = -INF
    best = psi
    for k in range(prm.n_candidates):
        a = psi + 2.0 * math.pi * k / prm.n_candidates
        cx = x + radius * math.cos(a)
        cy = y + radius * math.sin(a)
        if cx <= prm.xmin or cx >= prm.xmax or cy <= prm.ymin or cy >= prm.ymax:
            continue
        v = value(cx, cy, weights, net.centers, net.inv_two_sigma2)
        if v > best_v:
            best_v = v
            best = a
    return best


@njit(cache=True)
def follow_heading(x, y, psi, side, segs, circles, prm):
    """Heuristic bypass (section 4.2): a heading that follows the obstacle's boundary.

    ``side`` = +1 keeps the obstacle on the robot's right, -1 on its left. The
    scan starts pointing at the obstacle's side and turns away from it in
    10-degree steps; the first direction whose way is free for a look-ahead
    (with the body inflated by the sensor range) is taken. Following thus
    keeps about ``sensor_range`` between body and boundary.
    """
    rho = prm.robot_radius + prm.sensor_range
    look = max(2.0 * prm.speed, prm.sensor_range)
    a0 = psi - side * 0.5 * math.pi
    n = int(math.floor(1.5 * math.pi / FOLLOW_SCAN_STEP + 0.5)) + 1
    best_t = -1.0
    best = psi
    for k in range(n):
        a = a0 + side * k * FOLLOW_SCAN_STEP
        t = cast_disc(x, y, math.cos(a), math.sin(a), rho, segs, circles)
        if t >= look:
            return a
        if t > best_t:
            best_t = t
            best = a
    return best


@njit(cache=True)
def _td_update(weights, k, target, eta):
    """Equation (6): y*_p <- (1 - eta) y*_p + eta (r + gamma max V)."""
    weights[k] = (1.0 - eta) * weights[k] + eta * target


@njit(cache=True)
def run_episode(x, y, psi, weights, net, segs, circles, prm, learn, rng, path):
    """One episode from (x, y) with heading psi; returns (steps, path length, success, counters).

    Every simulation step t_s the robot reads its forward sensor; an obstacle
    on its way within ``sensor_range`` stops it and triggers the reflex (turn
    +-135 degrees at random, go straight ``reflex_steps``) or, if configured,
    the bypass. Every ``learning_interval`` undisturbed steps comes a
    learning step: equation (6) for the previous learning-step state, then the
    greedy search for a new heading. ``weights`` change in place when
    ``learn``. ``path`` (``max_steps + 1`` rows) receives the position after
    every simulation step, the start in row 0.

    The counters are [learning steps, reflexes, bypasses, stuck escapes].
    """
    counters = np.zeros(4, dtype=np.int64)
    rho = prm.robot_radius
    tr2 = prm.target_radius * prm.target_radius
    mode = NORMAL
    remaining = 0
    side = 1.0
    since = prm.learning_interval  # a learning step comes first
    have_prev = False
    prev_k = 0
    penalised = False
    ref_x = x
    ref_y = y
    length = 0.0
    success = False
    path[0, 0] = x
    path[0, 1] = y
    steps = 0
    for step in range(1, prm.max_steps + 1):
        steps = step
        if mode == NORMAL and since >= prm.learning_interval:
            # --- a learning step t (points 1-4 of section 3) ---
            if learn and have_prev:
                r = -prm.negative_reward if penalised else 0.0
                v_now = value(x, y, weights, net.centers, net.inv_two_sigma2)
                _td_update(weights, prev_k, r + prm.gamma * v_now, prm.eta)  # eq. (6)
            psi = greedy_heading(x, y, psi, weights, net, prm)
            prev_k = nearest_neuron(
                x, y, net.centers, net.gx0, net.gy0, net.ghx, net.ghy, net.gnx, net.gny
            )
            have_prev = True
            penalised = False
            since = 0
            counters[0] += 1
            if prm.stuck_check > 0 and counters[0] % prm.stuck_check == 0:
                # section 4.1: too little displacement since the last check -> escape
                if math.hypot(x - ref_x, y - ref_y) < prm.stuck_threshold:
                    mode = ESCAPE
                    remaining = prm.stuck_escape_steps
                    psi = 2.0 * math.pi * rng.random()
                    counters[3] += 1
                ref_x = x
                ref_y = y

        if mode == BYPASS:
            psi = follow_heading(x, y, psi, side, segs, circles, prm)
        ux = math.cos(psi)
        uy = math.sin(psi)
        free = cast_disc(x, y, ux, uy, rho, segs, circles)
        if mode != BYPASS and free <= prm.sensor_range:
            # an obstacle on the way: stop, then reflex or bypass
            penalised = prm.negative_reward > 0.0
            if mode == NORMAL and prm.bypass != BYPASS_OFF:
                mode = BYPASS
                side = 1.0 if rng.random() < 0.5 else -1.0
                if prm.bypass == BYPASS_FIXED:
                    remaining = prm.bypass_steps
                else:
                    remaining = rng.integers(prm.bypass_min_steps, prm.bypass_max_steps + 1)
                counters[2] += 1
            else:
                psi += 0.75 * math.pi if rng.random() < 0.5 else -0.75 * math.pi
                if mode != ESCAPE:
                    mode = REFLEX
                    remaining = prm.reflex_steps
                counters[1] += 1
        else:
            d = min(prm.speed, max(0.0, free - CONTACT_GAP))
            x += d * ux
            y += d * uy
            length += d
            if mode == NORMAL:
                since += 1
            else:
                remaining -= 1
                if remaining <= 0:
                    mode = NORMAL
                    since = prm.learning_interval  # a fresh learning step right away
        path[step, 0] = x
        path[step, 1] = y
        if (x - prm.target_x) ** 2 + (y - prm.target_y) ** 2 <= tr2:
            # point 2: the target is reached, reward r, and the episode ends
            success = True
            if learn and have_prev:
                r = prm.reward - (prm.negative_reward if penalised else 0.0)
                _td_update(weights, prev_k, r, prm.eta)  # eq. (6), terminal: V = 0 after
            break
    return steps, length, success, counters
