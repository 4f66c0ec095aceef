"""A plain numpy implementation of one episode: the readable oracle for :mod:`rbfnav.core`.

It follows section 3 of the paper step by step, with the same geometry, the
same windowed value function, the same behaviours and the same calls to the
random generator as the compiled kernel, but in Python and numpy with no
index and no tricks. The tests check that both give the same trajectories
and weights on seeded runs (to 1e-9: the floating-point order differs);
``rbfnav bench`` measures how much faster the kernel is.
"""

from __future__ import annotations

import math

import numpy as np

from .config import Config
from .learning.prbf import PRBF
from .maps.world import World
from .robot import step_cap

NORMAL, REFLEX, BYPASS, ESCAPE = "normal", "reflex", "bypass", "escape"
SCAN_STEP = math.radians(10.0)
TIE_TOLERANCE = 1e-12
TARGET_CUTOFF = 30.0
CONTACT_GAP = 1e-9


def _cast_circles(p, u, centres, radii):
    """Free distance along u from p until within ``radii`` of each centre (vectorised)."""
    d = centres - p
    b = d @ u
    c = (d * d).sum(axis=1) - np.asarray(radii) ** 2
    disc = b * b - c
    t = np.full(len(d), np.inf)
    inside = c <= 0
    t[inside & (b > 0)] = 0.0
    ahead = ~inside & (b > 0) & (disc >= 0)
    t[ahead] = c[ahead] / (b[ahead] + np.sqrt(disc[ahead]))
    return t


def cast(world: World, p: np.ndarray, u: np.ndarray, rho: float) -> float:
    """How far a disc of radius rho at p can move along unit u before touching any obstacle."""
    segs = world.segments
    a, b = segs[:, :2], segs[:, 2:]
    best = min(_cast_circles(p, u, a, rho).min(), _cast_circles(p, u, b, rho).min())
    e = b - a
    ll = (e * e).sum(axis=1)
    ok = ll > 0
    n = np.zeros_like(e)
    n[ok] = np.column_stack([-e[ok, 1], e[ok, 0]]) / np.sqrt(ll[ok])[:, None]
    s0 = ((p - a) * n).sum(axis=1)
    rate = n @ u
    closing = ok & (s0 * rate < 0)
    gap = np.abs(s0) - rho
    t = np.where(gap <= 0, 0.0, gap / np.where(closing, np.abs(rate), 1.0))
    hit = p + t[:, None] * u - a
    q = (hit * e).sum(axis=1) / np.where(ok, ll, 1.0)
    face = closing & (q >= 0) & (q <= 1)
    if face.any():
        best = min(best, t[face].min())
    if len(world.circles):
        c = world.circles
        best = min(best, _cast_circles(p, u, c[:, :2], c[:, 2] + rho).min())
    return float(best)


def value(prbf: PRBF, x: float, y: float) -> float:
    """V(x, y) summed over the window of grid neurons around the nearest, plus the target neuron."""
    x0, y0, hx, hy, nx, ny = prbf.grid
    a = prbf.rate
    m = prbf.window

    def axis(v, v0, h, n):
        near = min(max(math.floor((v - v0) / h + 0.5), 0), n - 1)
        lo, hi = max(near - m, 0), min(near + m, n - 1)
        dn = v - (v0 + near * h)
        d = v - (v0 + np.arange(lo, hi + 1) * h)
        return lo, hi, np.exp(-(d * d - dn * dn) * a), dn * dn

    i0, i1, ex, sx = axis(x, x0, hx, int(nx))
    j0, j1, ey, sy = axis(y, y0, hy, int(ny))
    w = prbf.weights[:-1].reshape(int(ny), int(nx))[j0 : j1 + 1, i0 : i1 + 1]
    num = ey @ w @ ex
    den = ex.sum() * ey.sum()
    tx, ty = prbf.centers[-1]
    z = ((x - tx) ** 2 + (y - ty) ** 2 - sx - sy) * a
    if z > TARGET_CUTOFF:
        return float(num / den)
    phi = math.exp(-z)
    return float((num + prbf.weights[-1] * phi) / (den + phi))


def greedy_heading(
    prbf: PRBF, world: World, config: Config, x: float, y: float, psi: float
) -> float:
    """The direction of the best of K points on the circle reachable in one learning step."""
    xmin, ymin, xmax, ymax = world.bounds
    radius = config.step_length
    best, best_v = psi, None
    for k in range(config.n_candidates):
        angle = psi + 2.0 * math.pi * k / config.n_candidates
        cx, cy = x + radius * math.cos(angle), y + radius * math.sin(angle)
        if not (xmin < cx < xmax and ymin < cy < ymax):
            continue
        v = value(prbf, cx, cy)
        if best_v is None or v > best_v + TIE_TOLERANCE * abs(best_v):
            best, best_v = angle, v
    return best


def follow_heading(
    world: World, config: Config, x: float, y: float, psi: float, side: float
) -> float:
    """Boundary following: the first direction, from the obstacle's side outwards, free for the look-ahead."""
    rho = config.robot_radius + config.sensor_range
    look = max(2.0 * config.speed, config.sensor_range)
    start = psi - side * 0.5 * math.pi
    best, best_t = psi, -1.0
    for k in range(math.floor(1.5 * math.pi / SCAN_STEP + 0.5) + 1):
        angle = start + side * k * SCAN_STEP
        t = cast(world, np.array([x, y]), np.array([math.cos(angle), math.sin(angle)]), rho)
        if t >= look:
            return angle
        if t > best_t:
            best, best_t = angle, t
    return best


def run_episode(
    world: World,
    prbf: PRBF,
    config: Config,
    start: tuple[float, float],
    psi: float,
    rng: np.random.Generator,
    learn: bool = True,
):
    """One episode, as :func:`rbfnav.core.loop.run_episode`; returns steps, length, success, counters, path."""
    c = config
    x, y = float(start[0]), float(start[1])
    tx, ty = world.target
    counters = np.zeros(4, dtype=np.int64)  # learning steps, reflexes, bypasses, escapes
    mode, remaining, side = NORMAL, 0, 1.0
    since = c.learning_interval
    prev_k = None
    penalised = False
    ref = (x, y)
    length, success = 0.0, False
    path = [(x, y)]
    steps = 0
    for step in range(1, step_cap(world, c) + 1):
        steps = step
        if mode == NORMAL and since >= c.learning_interval:
            if learn and prev_k is not None:
                r = -c.negative_reward if penalised else 0.0
                target = r + c.gamma * value(prbf, x, y)
                prbf.weights[prev_k] = (1 - c.eta) * prbf.weights[
                    prev_k
                ] + c.eta * target  # eq. (6)
            psi = greedy_heading(prbf, world, c, x, y, psi)
            prev_k = prbf.nearest(x, y)
            penalised = False
            since = 0
            counters[0] += 1
            if c.stuck_check > 0 and counters[0] % c.stuck_check == 0:
                if math.hypot(x - ref[0], y - ref[1]) < c.stuck_threshold:
                    mode, remaining = ESCAPE, c.stuck_escape_steps
                    psi = 2.0 * math.pi * rng.random()
                    counters[3] += 1
                ref = (x, y)
        if mode == BYPASS:
            psi = follow_heading(world, c, x, y, psi, side)
        u = np.array([math.cos(psi), math.sin(psi)])
        free = cast(world, np.array([x, y]), u, c.robot_radius)
        if mode != BYPASS and free <= c.sensor_range:
            penalised = c.negative_reward > 0.0
            if mode == NORMAL and c.bypass != "off":
                mode = BYPASS
                side = 1.0 if rng.random() < 0.5 else -1.0
                if c.bypass == "fixed":
                    remaining = c.bypass_steps
                else:
                    remaining = int(rng.integers(c.bypass_min_steps, c.bypass_max_steps + 1))
                counters[2] += 1
                if c.bypass_learning == "stop":
                    prev_k = None  # learning stops during the bypass: nothing bridges it
            else:
                psi += 0.75 * math.pi if rng.random() < 0.5 else -0.75 * math.pi
                if mode != ESCAPE:
                    mode, remaining = REFLEX, c.reflex_steps
                counters[1] += 1
        else:
            d = min(c.speed, max(0.0, free - CONTACT_GAP))
            x += d * u[0]
            y += d * u[1]
            length += d
            if mode == NORMAL:
                since += 1
            else:
                remaining -= 1
                if remaining <= 0:
                    mode, since = NORMAL, c.learning_interval
        path.append((x, y))
        if (x - tx) ** 2 + (y - ty) ** 2 <= world.target_radius**2:
            success = True
            if learn and prev_k is not None:
                r = c.reward - (c.negative_reward if penalised else 0.0)
                prbf.weights[prev_k] = (1 - c.eta) * prbf.weights[prev_k] + c.eta * r
            break
    return steps, length, success, counters, np.array(path)
