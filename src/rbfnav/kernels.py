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

import heapq
import math
from typing import NamedTuple

import numpy as np
from numba import njit

#: Every kernel is compiled ahead of use and cached on disk; numpy's error model drops
#: Python's division-by-zero checks from the hot loop (no division here can be by zero).
jit = njit(cache=True, error_model="numpy")

INF = math.inf
#: Gap (metres) kept between the robot's body and an obstacle after a clipped move.
CONTACT_GAP = 1e-9

# Robot modes.
NORMAL, REFLEX, BYPASS, ESCAPE = 0, 1, 2, 3
# Bypass modes.
BYPASS_OFF, BYPASS_RANDOM, BYPASS_FIXED = 0, 1, 2
#: Angular step (radians) of the boundary-following scan.
FOLLOW_SCAN_STEP = math.radians(10.0)
#: exp(-30) < 1e-13: a target neuron this far (in units of 2 sigma^2) adds nothing to V.
TARGET_CUTOFF = 30.0
#: Candidates whose values differ by less than this fraction count as tied in the greedy search.
TIE_TOLERANCE = 1e-12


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
    ring: int
    """1: a ring of range sensors, one per candidate direction, drops blocked candidates."""
    ring_margin: float
    lookahead: int
    """1: the learning step backs up the best candidate into the current state (LRTA*-like)."""
    spread: int
    """1: updates move every neuron of the window in proportion to its share (NLMS)."""
    ring_range: float
    """Range (metres) of the ring sensors' readings that go into the obstacle memory."""
    dyna_every: int
    """Learning steps between Dyna plans within an episode (0 = only between episodes)."""


class Memory(NamedTuple):
    """What the robot remembers of its learning steps, for replay (a ring buffer).

    Row i of ``xy`` holds (x, y, psi) of a learning step and row i of ``free``
    what the ring sensors reported there (1 = the candidate's way was free);
    ``count[0]`` counts the steps ever recorded. ``work`` is the current
    step's sensor reading. A capacity of 0 records nothing.

    ``evidence`` is the obstacle memory for Dyna planning: a grid of cells
    ``ev_geom[2]`` metres wide from (``ev_geom[0]``, ``ev_geom[1]``), where a
    cell is 1 once a ring sensor's reading has put an obstacle point in it.
    An empty (0 x 0) grid records nothing.
    """

    xy: np.ndarray
    free: np.ndarray
    count: np.ndarray
    work: np.ndarray
    evidence: np.ndarray
    ev_geom: np.ndarray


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
    window: int
    """Half-width m, in grid cells, of the window of neurons summed around x."""
    qx: np.ndarray
    """exp(-j^2 hx^2 / (2 sigma^2)) for j = -m..m."""
    qy: np.ndarray
    """exp(-j^2 hy^2 / (2 sigma^2)) for j = -m..m."""


class Geometry(NamedTuple):
    """Obstacles as segments and circles, with a uniform-grid index of which lie in which cell.

    Cell ``c`` holds segments ``seg_ids[seg_start[c]:seg_start[c + 1]]`` (and
    likewise circles): every primitive whose bounding box overlaps the cell.
    """

    segs: np.ndarray
    circles: np.ndarray
    seg_start: np.ndarray
    seg_ids: np.ndarray
    circ_start: np.ndarray
    circ_ids: np.ndarray
    x0: float
    y0: float
    cell: float
    nx: int
    ny: int


# --- geometry -------------------------------------------------------------------


@jit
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


@jit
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


@jit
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


@jit
def gather(px, py, reach, geo, near):
    """Collect the obstacles within ``reach`` of (px, py), via the index, into ``near``.

    ``near`` is a work array of shape (2, S + C + 2): row 0 holds the stamp of
    the last gather that took each primitive (so a primitive in several cells
    is taken once), row 1 receives the segment ids, then the circle ids.
    Returns (number of segments, number of circles) gathered.
    """
    n_seg = geo.segs.shape[0]
    stamp = near[0, n_seg + geo.circles.shape[0]] + 1.0
    near[0, n_seg + geo.circles.shape[0]] = stamp
    i0 = min(max(int(math.floor((px - reach - geo.x0) / geo.cell)), 0), geo.nx - 1)
    i1 = min(max(int(math.floor((px + reach - geo.x0) / geo.cell)), 0), geo.nx - 1)
    j0 = min(max(int(math.floor((py - reach - geo.y0) / geo.cell)), 0), geo.ny - 1)
    j1 = min(max(int(math.floor((py + reach - geo.y0) / geo.cell)), 0), geo.ny - 1)
    ns = 0
    for j in range(j0, j1 + 1):
        for i in range(i0, i1 + 1):
            c = j * geo.nx + i
            for q in range(geo.seg_start[c], geo.seg_start[c + 1]):
                k = geo.seg_ids[q]
                if near[0, k] != stamp:
                    near[0, k] = stamp
                    near[1, ns] = k
                    ns += 1
    nc = 0
    for j in range(j0, j1 + 1):
        for i in range(i0, i1 + 1):
            c = j * geo.nx + i
            for q in range(geo.circ_start[c], geo.circ_start[c + 1]):
                k = geo.circ_ids[q]
                if near[0, n_seg + k] != stamp:
                    near[0, n_seg + k] = stamp
                    near[1, ns + nc] = k
                    nc += 1
    return ns, nc


@jit
def cast_gathered(px, py, ux, uy, rho, geo, near, ns, nc):
    """:func:`cast_disc` against the obstacles of the last :func:`gather` only."""
    segs = geo.segs
    circles = geo.circles
    best = INF
    for q in range(ns):
        k = int(near[1, q])
        t = _cast_segment(px, py, ux, uy, rho, segs[k, 0], segs[k, 1], segs[k, 2], segs[k, 3])
        if t < best:
            best = t
    for q in range(nc):
        k = int(near[1, ns + q])
        t = _cast_circle(px, py, ux, uy, circles[k, 0], circles[k, 1], circles[k, 2] + rho)
        if t < best:
            best = t
    return best


@jit
def gather_buffer(geo):
    """The work array :func:`gather` needs for this geometry."""
    return np.zeros((2, geo.segs.shape[0] + geo.circles.shape[0] + 1))


@jit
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


@jit
def clearance_many(xs, ys, segs, circles):
    """:func:`clearance` of many points."""
    out = np.empty(xs.shape[0])
    for k in range(xs.shape[0]):
        out[k] = clearance(xs[k], ys[k], segs, circles)
    return out


# --- the PRBF value function ----------------------------------------------------


@jit
def value_full(x, y, weights, centers, inv_two_sigma2):
    """V(x) = sum_p y_p phi_p(x) / sum_p phi_p(x) over every neuron (log-sum-exp stabilised).

    O(P): the oracle for :func:`value`, not used in the hot loop.
    """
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


@jit
def _axis_weights(x, x0, h, n, m, a, q, out):
    """Gaussian factors exp(-(d_i^2 - d_near^2) a) of the grid lines within m of the nearest.

    With d_i = d_near - j h for the line j steps from the nearest, the factor is
    F^j q_j, F = exp(2 d_near h a), q_j = exp(-j^2 h^2 a) (precomputed): one
    exponential per axis, then two independent chains of products, outwards
    from the nearest line. Returns the first line's index, the count, and
    d_near^2.
    """
    near = min(max(int(math.floor((x - x0) / h + 0.5)), 0), n - 1)
    lo = max(near - m, 0)
    hi = min(near + m, n - 1)
    dn = x - (x0 + near * h)
    f = math.exp(2.0 * dn * h * a)
    g = 1.0 / f
    c = near - lo
    out[c] = q[m]
    up = 1.0
    down = 1.0
    for j in range(1, max(hi - near, near - lo) + 1):
        up *= f
        down *= g
        if near + j <= hi:
            out[c + j] = up * q[m + j]
        if near - j >= lo:
            out[c - j] = down * q[m - j]
    return lo, hi - lo + 1, dn * dn


@jit
def value(x, y, weights, net):
    """V(x) of the PRBF network from the neurons near x (see :func:`value_into`)."""
    scratch = np.empty((3, 2 * net.window + 1))
    return value_into(x, y, weights, net, scratch)


@jit
def value_into(x, y, weights, net, scratch):
    """V(x) of the PRBF network from the neurons near x (section 3, Fig. 1).

    The grid's Gaussians are separable, phi_ij(x) = ex_i(x) ey_j(y), so only
    the (2m+1)^2 neurons of the window around the nearest one are summed,
    with 2(2m+1) one-dimensional factors; the target neuron is always
    included. The neglected neurons change V by at most
    ``truncation_bound * (max y - min y)`` (see :mod:`rbfnav.prbf`).
    Cost: O(m^2), independent of the number of neurons. ``scratch`` is a
    (3, 2m + 1) work array, so that the hot loop allocates nothing.

    The rows are first folded into column sums c_i = sum_j ey_j y_ij, whose
    inner loop runs along a row (an axpy the compiler vectorises); summing
    each row against ex instead would be one long chain of dependent
    additions, about twice as slow.
    """
    ex = scratch[0]
    ey = scratch[1]
    col = scratch[2]
    a = net.inv_two_sigma2
    i0, nxw, sx = _axis_weights(x, net.gx0, net.ghx, net.gnx, net.window, a, net.qx, ex)
    j0, nyw, sy = _axis_weights(y, net.gy0, net.ghy, net.gny, net.window, a, net.qy, ey)
    for i in range(nxw):
        col[i] = 0.0
    sum_y = 0.0
    for jj in range(nyw):
        row = (j0 + jj) * net.gnx + i0
        e = ey[jj]
        for i in range(nxw):
            col[i] += e * weights[row + i]
        sum_y += e
    num = 0.0
    sum_x = 0.0
    for i in range(nxw):
        num += col[i] * ex[i]
        sum_x += ex[i]
    den = sum_x * sum_y
    t = net.centers.shape[0] - 1
    dx = x - net.centers[t, 0]
    dy = y - net.centers[t, 1]
    z = (dx * dx + dy * dy - sx - sy) * a
    if z > TARGET_CUTOFF:  # the target neuron's share is below 1e-13: skip its exponential
        return num / den
    phi_t = math.exp(-z)
    return (num + weights[t] * phi_t) / (den + phi_t)


@jit
def values(xs, ys, weights, net):
    """:func:`value` at many points."""
    out = np.empty(xs.shape[0])
    scratch = np.empty((3, 2 * net.window + 1))
    for k in range(xs.shape[0]):
        out[k] = value_into(xs[k], ys[k], weights, net, scratch)
    return out


@jit
def nearest_neuron(x, y, net):
    """Index of the neuron closest to (x, y): grid arithmetic, then the target neuron."""
    i = min(max(int(math.floor((x - net.gx0) / net.ghx + 0.5)), 0), net.gnx - 1)
    j = min(max(int(math.floor((y - net.gy0) / net.ghy + 0.5)), 0), net.gny - 1)
    k = j * net.gnx + i
    c = net.centers
    t = c.shape[0] - 1
    dg = (x - c[k, 0]) ** 2 + (y - c[k, 1]) ** 2
    dt = (x - c[t, 0]) ** 2 + (y - c[t, 1]) ** 2
    return t if dt < dg else k


# --- behaviours -------------------------------------------------------------------


@jit
def follow_reach(prm):
    """Look-ahead of the boundary follower, and the reach the geometry index must cover."""
    look = max(2.0 * prm.speed, prm.sensor_range)
    return look, prm.robot_radius + prm.sensor_range + look


@jit
def greedy_heading(x, y, psi, weights, net, prm, scratch):
    """Point 1 of section 3 (Fig. 2): the heading to the best of K points on the reachable circle.

    Candidates start at the current heading, and a later candidate wins only
    if it beats the best so far by more than ``TIE_TOLERANCE`` (relative), so
    ties keep the robot going straight whatever the rounding of V; candidates
    outside the world's outer rectangle are skipped.
    """
    radius = prm.speed * prm.learning_interval
    best_v = 0.0
    found = False
    best = psi
    for k in range(prm.n_candidates):
        a = psi + 2.0 * math.pi * k / prm.n_candidates
        cx = x + radius * math.cos(a)
        cy = y + radius * math.sin(a)
        if cx <= prm.xmin or cx >= prm.xmax or cy <= prm.ymin or cy >= prm.ymax:
            continue
        v = value_into(cx, cy, weights, net, scratch)
        if not found or v > best_v + TIE_TOLERANCE * abs(best_v):
            best_v = v
            best = a
            found = True
    return best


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


@jit
def td_update(weights, k, target, eta):
    """Equation (6): y*_p <- (1 - eta) y*_p + eta (r + gamma max V)."""
    weights[k] = (1.0 - eta) * weights[k] + eta * target


@jit
def learning_step(x, y, psi, weights, net, prm, learn, prev_k, reward, scratch):
    """One learning step t at (x, y): eq. (6) for the previous state's neuron, then the greedy search.

    ``prev_k`` < 0 means there is no previous state (the episode's first
    step). Returns the new heading and the neuron nearest to (x, y).
    """
    if learn:
        td_previous(x, y, weights, net, prm, prev_k, reward, scratch)
    return greedy_heading(x, y, psi, weights, net, prm, scratch), nearest_neuron(x, y, net)


@jit
def td_previous(x, y, weights, net, prm, prev_k, reward, scratch):
    """Equation (6) for the previous learning-step state's neuron, bootstrapped from V at (x, y)."""
    if prev_k >= 0:
        v = value_into(x, y, weights, net, scratch)
        td_update(weights, prev_k, reward + prm.gamma * v, prm.eta)


@jit
def time_learning_steps(xs, ys, weights, net, prm):
    """Run a learning step at each (xs[k], ys[k]) and return the last heading (for benchmarks)."""
    scratch = np.empty((3, 2 * net.window + 1))
    psi = 0.0
    k = 0
    for i in range(xs.shape[0]):
        psi, k = learning_step(xs[i], ys[i], psi, weights, net, prm, True, k, 0.0, scratch)
    return psi


# --- beyond the paper: ring sensors, one-step lookahead backups, spread updates, replay ---------


def new_memory(
    capacity: int, n_candidates: int, evidence: tuple[float, float, float, int, int] | None = None
) -> Memory:
    """An empty :class:`Memory` for up to ``capacity`` learning steps (0 = record none) and,
    with ``evidence = (x0, y0, cell, nx, ny)``, an empty obstacle memory."""
    x0, y0, cell, nx, ny = evidence if evidence is not None else (0.0, 0.0, 1.0, 0, 0)
    return Memory(
        np.zeros((capacity, 3)), np.zeros((capacity, n_candidates), dtype=np.uint8),
        np.zeros(1, dtype=np.int64), np.ones(n_candidates, dtype=np.uint8),
        np.zeros((ny, nx), dtype=np.uint8), np.array([x0, y0, cell], dtype=np.float64),
    )  # fmt: skip


@jit
def ring_scan(x, y, psi, geo, prm, near, out, memory, record):
    """The ring of range sensors: ``out[k]`` = 1 when candidate k's way is free, else 0.

    Sensor k points at candidate k (heading psi + 2 pi k / K) and reports two
    readings: how far the body, grown by ``ring_margin``, can move that way
    (the way is free when that is at least one step length), and the range
    along its ray to the nearest obstacle. With ``record`` and an obstacle
    memory, a ray range below ``ring_range`` marks the cell of the point it
    hit. Without the ring every way counts as free (the paper's greedy
    search).
    """
    step = prm.speed * prm.learning_interval
    if prm.ring == 0:
        for k in range(prm.n_candidates):
            out[k] = 1
        return
    rho = prm.robot_radius + prm.ring_margin
    ev = memory.evidence
    record = record and ev.shape[0] > 0
    reach = rho + step
    if record:
        reach = max(reach, prm.ring_range)
    ns, nc = gather(x, y, reach, geo, near)
    for k in range(prm.n_candidates):
        a = psi + 2.0 * math.pi * k / prm.n_candidates
        ux = math.cos(a)
        uy = math.sin(a)
        t = cast_gathered(x, y, ux, uy, rho, geo, near, ns, nc)
        out[k] = 1 if t >= step else 0
        if record:
            r = cast_gathered(x, y, ux, uy, 0.0, geo, near, ns, nc)
            if r < prm.ring_range:
                g = memory.ev_geom
                i = int(math.floor((x + r * ux - g[0]) / g[2]))
                j = int(math.floor((y + r * uy - g[1]) / g[2]))
                if 0 <= i < ev.shape[1] and 0 <= j < ev.shape[0]:
                    ev[j, i] = 1


@jit
def evidence_blocked(x, y, ux, uy, step, rho, ev, g):
    """True when a remembered obstacle point lies within rho of the move from (x, y) by ``step`` along u."""
    ex = x + step * ux
    ey = y + step * uy
    i0 = max(int(math.floor((min(x, ex) - rho - g[0]) / g[2])), 0)
    i1 = min(int(math.floor((max(x, ex) + rho - g[0]) / g[2])), ev.shape[1] - 1)
    j0 = max(int(math.floor((min(y, ey) - rho - g[1]) / g[2])), 0)
    j1 = min(int(math.floor((max(y, ey) + rho - g[1]) / g[2])), ev.shape[0] - 1)
    r2 = rho * rho
    for j in range(j0, j1 + 1):
        for i in range(i0, i1 + 1):
            if ev[j, i] == 0:
                continue
            px = g[0] + (i + 0.5) * g[2] - x
            py = g[1] + (j + 0.5) * g[2] - y
            s = min(step, max(0.0, px * ux + py * uy))
            dx = px - s * ux
            dy = py - s * uy
            if dx * dx + dy * dy < r2:
                return True
    return False


@jit
def _reaches_target(x, y, cx, cy, prm):
    """True when the straight move from (x, y) to (cx, cy) passes through the target disc."""
    dx = cx - x
    dy = cy - y
    ll = dx * dx + dy * dy
    s = ((prm.target_x - x) * dx + (prm.target_y - y) * dy) / ll if ll > 0.0 else 0.0
    s = min(1.0, max(0.0, s))
    ex = x + s * dx - prm.target_x
    ey = y + s * dy - prm.target_y
    return ex * ex + ey * ey <= prm.target_radius * prm.target_radius


@jit
def best_candidate(x, y, psi, weights, net, prm, free, scratch):
    """The greedy search over the free candidates, scored by their backed-up value.

    A candidate scores r when the move to it passes through the target disc
    and gamma V(c) otherwise: the one-step Bellman backup. Ties keep the
    earliest candidate (the current heading first), as in
    :func:`greedy_heading`. Returns (heading, score, found); found is False
    when no candidate is free and inside the world.
    """
    radius = prm.speed * prm.learning_interval
    best_q = 0.0
    found = False
    best = psi
    for k in range(prm.n_candidates):
        if free[k] == 0:
            continue
        a = psi + 2.0 * math.pi * k / prm.n_candidates
        cx = x + radius * math.cos(a)
        cy = y + radius * math.sin(a)
        if cx <= prm.xmin or cx >= prm.xmax or cy <= prm.ymin or cy >= prm.ymax:
            continue
        if _reaches_target(x, y, cx, cy, prm):
            q = prm.reward
        else:
            q = prm.gamma * value_into(cx, cy, weights, net, scratch)
        if not found or q > best_q + TIE_TOLERANCE * abs(best_q):
            best_q = q
            best = a
            found = True
    return best, best_q, found


@jit
def update_at(x, y, target, weights, net, prm, scratch):
    """Move V(x) towards ``target`` with step size eta.

    spread = 0: equation (6) on the neuron nearest to x. spread = 1: a
    normalised LMS step over the window's neurons and the target neuron,
    each moved in proportion to its share g_p = phi_p / sum phi, scaled so
    that V(x) itself moves by exactly eta (target - V(x)).
    """
    if prm.spread == 0:
        td_update(weights, nearest_neuron(x, y, net), target, prm.eta)
        return
    v = value_into(x, y, weights, net, scratch)
    ex = scratch[0]
    ey = scratch[1]
    a = net.inv_two_sigma2
    i0, nxw, sx = _axis_weights(x, net.gx0, net.ghx, net.gnx, net.window, a, net.qx, ex)
    j0, nyw, sy = _axis_weights(y, net.gy0, net.ghy, net.gny, net.window, a, net.qy, ey)
    sum_x = 0.0
    sq_x = 0.0
    for i in range(nxw):
        sum_x += ex[i]
        sq_x += ex[i] * ex[i]
    sum_y = 0.0
    sq_y = 0.0
    for j in range(nyw):
        sum_y += ey[j]
        sq_y += ey[j] * ey[j]
    t = net.centers.shape[0] - 1
    dx = x - net.centers[t, 0]
    dy = y - net.centers[t, 1]
    z = (dx * dx + dy * dy - sx - sy) * a
    phi_t = 0.0 if z > TARGET_CUTOFF else math.exp(-z)
    den = sum_x * sum_y + phi_t
    # g_p = phi_p / den; the step on w_p is eta * delta * g_p / sum g^2
    c = prm.eta * (target - v) * den / (sq_x * sq_y + phi_t * phi_t)
    for j in range(nyw):
        row = (j0 + j) * net.gnx + i0
        e = c * ey[j]
        for i in range(nxw):
            weights[row + i] += e * ex[i]
    weights[t] += c * phi_t


#: Grid moves of prioritized sweeping: the 16 neighbours of a neuron (king and knight moves).
_MOVES = np.array(
    [[1, 0], [-1, 0], [0, 1], [0, -1], [1, 1], [1, -1], [-1, 1], [-1, -1],
     [1, 2], [2, 1], [-1, 2], [-2, 1], [1, -2], [2, -1], [-1, -2], [-2, -1]],
    dtype=np.int64,
)  # fmt: skip


@jit
def plan(weights, net, prm, memory):
    """Dyna planning by prioritized sweeping over the obstacle memory; returns the neurons reached.

    The grid neurons form a graph whose edges are the 16 king and knight
    moves between neighbours; an edge is cut when a remembered obstacle point
    lies within ``robot_radius + ring_margin`` of it (unknown space counts as
    free, as in the initial weights). Backups in order of increasing distance
    from the target disc (Dijkstra's order, which makes every backup final)
    give each neuron the shortest distance d_p over the graph, and its weight
    becomes r gamma^(d_p / step length): the discounted return of the
    remembered world. Neurons the target cannot reach get 0. The model comes
    from the robot's own sensor readings only.
    """
    gnx = net.gnx
    n = gnx * net.gny
    step = prm.speed * prm.learning_interval
    rho = prm.robot_radius + prm.ring_margin
    ev = memory.evidence
    g = memory.ev_geom
    dist = np.full(n, INF)
    heap = [(0.0, 0)]
    heap.pop()
    tr = prm.target_radius
    for p in range(n):
        d = math.hypot(net.centers[p, 0] - prm.target_x, net.centers[p, 1] - prm.target_y) - tr
        if d <= 0.0:
            dist[p] = 0.0
            heapq.heappush(heap, (0.0, p))
    k = nearest_neuron(prm.target_x, prm.target_y, net)
    if k < n and dist[k] > 0.0:
        dist[k] = max(0.0, math.hypot(net.centers[k, 0] - prm.target_x,
                                      net.centers[k, 1] - prm.target_y) - tr)  # fmt: skip
        heapq.heappush(heap, (dist[k], k))
    reached = 0
    while len(heap) > 0:
        d, p = heapq.heappop(heap)
        if d > dist[p]:
            continue
        reached += 1
        i = p % gnx
        j = p // gnx
        x = net.centers[p, 0]
        y = net.centers[p, 1]
        for m in range(_MOVES.shape[0]):
            ii = i + _MOVES[m, 0]
            jj = j + _MOVES[m, 1]
            if ii < 0 or ii >= gnx or jj < 0 or jj >= net.gny:
                continue
            q = jj * gnx + ii
            dx = net.centers[q, 0] - x
            dy = net.centers[q, 1] - y
            length = math.hypot(dx, dy)
            nd = d + length
            if nd >= dist[q]:
                continue
            if ev.shape[0] > 0 and evidence_blocked(x, y, dx / length, dy / length, length, rho, ev, g):
                continue
            dist[q] = nd
            heapq.heappush(heap, (nd, q))
    for p in range(n):
        weights[p] = prm.reward * prm.gamma ** (dist[p] / step) if dist[p] < INF else 0.0
    return reached


@jit
def sensed_step(x, y, psi, weights, net, geo, prm, learn, prev_k, reward, scratch, near, memory):
    """A learning step with the options beyond the paper (``ring`` or ``lookahead`` set).

    The ring sensors mark the free candidates; the greedy search takes the
    best free one (:func:`best_candidate`). With ``lookahead`` the update is
    the one-step backup at the current state, V(x) <- best score (plus the
    step's negative reinforcement), and the step is remembered for replay;
    without it, equation (6) updates the previous state's neuron as in the
    paper. When no candidate is free the paper's step runs instead (the
    reflex then turns the robot). Returns (heading, neuron for the next update
    or -1).
    """
    free = memory.work
    ring_scan(x, y, psi, geo, prm, near, free, memory, learn)
    a, q, found = best_candidate(x, y, psi, weights, net, prm, free, scratch)
    if not found:
        return learning_step(x, y, psi, weights, net, prm, learn, prev_k, reward, scratch)
    if prm.lookahead == 0:
        if learn:
            td_previous(x, y, weights, net, prm, prev_k, reward, scratch)
        return a, nearest_neuron(x, y, net)
    if learn:
        update_at(x, y, q + reward, weights, net, prm, scratch)
        cap = memory.xy.shape[0]
        if cap > 0:
            i = memory.count[0] % cap
            memory.xy[i, 0] = x
            memory.xy[i, 1] = y
            memory.xy[i, 2] = psi
            for k in range(prm.n_candidates):
                memory.free[i, k] = free[k]
            memory.count[0] += 1
    return a, -1


@jit
def replay(weights, net, prm, memory, sweeps):
    """Replay between episodes: ``sweeps`` passes of the lookahead backup over the remembered steps.

    Each pass visits the remembered learning steps newest first, so one pass
    carries the target's value back along the last path; each backup uses
    the ring readings remembered for that step, never the map.
    """
    scratch = np.empty((3, 2 * net.window + 1))
    cap = memory.xy.shape[0]
    total = memory.count[0]
    n = min(total, cap)
    for _ in range(sweeps):
        for q in range(n):
            i = (total - 1 - q) % cap
            x = memory.xy[i, 0]
            y = memory.xy[i, 1]
            _, best, found = best_candidate(
                x, y, memory.xy[i, 2], weights, net, prm, memory.free[i], scratch
            )
            if found:
                update_at(x, y, best, weights, net, prm, scratch)


@jit
def choose_heading(x, y, psi, weights, net, geo, prm, scratch, near, memory):
    """The greedy policy's heading at (x, y), with the ring sensors when configured (no learning)."""
    if prm.ring == 0 and prm.lookahead == 0:
        return greedy_heading(x, y, psi, weights, net, prm, scratch)
    free = memory.work
    ring_scan(x, y, psi, geo, prm, near, free, memory, False)
    a, _, found = best_candidate(x, y, psi, weights, net, prm, free, scratch)
    return a if found else greedy_heading(x, y, psi, weights, net, prm, scratch)


# Slots of the episode state array used by :func:`advance`.
S_X, S_Y, S_PSI, S_MODE, S_REMAINING, S_SIDE, S_SINCE, S_PREV_K = 0, 1, 2, 3, 4, 5, 6, 7
S_PENALISED, S_REF_X, S_REF_Y, S_LENGTH, S_STEPS = 8, 9, 10, 11, 12
STATE_SIZE = 13
# What stopped :func:`advance`.
DUE, REACHED, CAPPED = 0, 1, 2


@jit
def new_state(x, y, psi, prm):
    """The state of an episode starting at (x, y) with heading psi; a learning step comes first."""
    st = np.zeros(STATE_SIZE)
    st[S_X] = x
    st[S_Y] = y
    st[S_PSI] = psi
    st[S_MODE] = NORMAL
    st[S_SIDE] = 1.0
    st[S_SINCE] = prm.learning_interval
    st[S_PREV_K] = -1.0
    st[S_REF_X] = x
    st[S_REF_Y] = y
    return st


@jit
def advance(st, counters, weights, net, geo, prm, learn, rng, path, scratch, near, memory, stop_when_due):
    """Run simulation steps t_s from state ``st`` until the target, the step cap or, with
    ``stop_when_due``, the moment the next learning step is due; returns REACHED, CAPPED or DUE.

    Every simulation step the robot reads its forward sensor; an obstacle on
    its way within ``sensor_range`` stops it and triggers the reflex (turn
    +-135 degrees at random, go straight ``reflex_steps``) or, if configured,
    the bypass. Every ``learning_interval`` undisturbed steps comes a
    learning step (unless ``stop_when_due``): equation (6) for the previous
    learning-step state, then the greedy search for a new heading. ``path``
    receives the position after every simulation step (row = step count).
    ``st`` and ``counters`` ([learning steps, reflexes, bypasses, stuck
    escapes]) are updated in place, so a caller can stop and go on. With the
    options beyond the paper the learning step is :func:`sensed_step`, which
    records into ``memory``, and Dyna planning (:func:`plan`) runs every
    ``dyna_every`` learning steps.
    """
    x = st[S_X]
    y = st[S_Y]
    psi = st[S_PSI]
    mode = int(st[S_MODE])
    remaining = int(st[S_REMAINING])
    side = st[S_SIDE]
    since = int(st[S_SINCE])
    prev_k = int(st[S_PREV_K])
    penalised = st[S_PENALISED] != 0.0
    ref_x = st[S_REF_X]
    ref_y = st[S_REF_Y]
    length = st[S_LENGTH]
    step = int(st[S_STEPS])
    rho = prm.robot_radius
    _, reach = follow_reach(prm)
    tr2 = prm.target_radius * prm.target_radius
    outcome = CAPPED
    while step < prm.max_steps:
        if mode == NORMAL and since >= prm.learning_interval:
            if stop_when_due:
                outcome = DUE
                break
            # --- a learning step t (points 1-4 of section 3) ---
            r = -prm.negative_reward if penalised else 0.0
            if prm.ring != 0 or prm.lookahead != 0:
                psi, prev_k = sensed_step(
                    x, y, psi, weights, net, geo, prm, learn, prev_k, r, scratch, near, memory
                )
            else:
                psi, prev_k = learning_step(x, y, psi, weights, net, prm, learn, prev_k, r, scratch)
            penalised = False
            since = 0
            counters[0] += 1
            if learn and prm.dyna_every > 0 and memory.evidence.shape[0] > 0:
                if counters[0] % prm.dyna_every == 0:
                    plan(weights, net, prm, memory)
            if prm.stuck_check > 0 and counters[0] % prm.stuck_check == 0:
                # section 4.1: too little displacement since the last check -> escape
                if math.hypot(x - ref_x, y - ref_y) < prm.stuck_threshold:
                    mode = ESCAPE
                    remaining = prm.stuck_escape_steps
                    psi = 2.0 * math.pi * rng.random()
                    counters[3] += 1
                ref_x = x
                ref_y = y

        step += 1
        ns, nc = gather(x, y, reach, geo, near)
        if mode == BYPASS:
            psi = follow_heading(x, y, psi, side, geo, prm, near, ns, nc)
        ux = math.cos(psi)
        uy = math.sin(psi)
        free = cast_gathered(x, y, ux, uy, rho, geo, near, ns, nc)
        if mode != BYPASS and free <= prm.sensor_range:
            # an obstacle on the way: stop, then reflex or bypass
            penalised = penalised or prm.negative_reward > 0.0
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
            outcome = REACHED
            if learn and prev_k >= 0:
                r = prm.reward - (prm.negative_reward if penalised else 0.0)
                td_update(weights, prev_k, r, prm.eta)  # eq. (6), terminal: V = 0 after
            break
    st[S_X] = x
    st[S_Y] = y
    st[S_PSI] = psi
    st[S_MODE] = mode
    st[S_REMAINING] = remaining
    st[S_SIDE] = side
    st[S_SINCE] = since
    st[S_PREV_K] = prev_k
    st[S_PENALISED] = 1.0 if penalised else 0.0
    st[S_REF_X] = ref_x
    st[S_REF_Y] = ref_y
    st[S_LENGTH] = length
    st[S_STEPS] = step
    return outcome


@jit
def run_episode(x, y, psi, weights, net, geo, prm, learn, rng, path, memory):
    """One episode from (x, y) with heading psi; returns (steps, path length, success, counters).

    ``weights`` change in place when ``learn``. ``path`` (``max_steps + 1``
    rows) receives the start in row 0 and the position after every
    simulation step. The counters are [learning steps, reflexes, bypasses,
    stuck escapes]. ``memory`` (:func:`new_memory`) receives the learning
    steps for replay when the lookahead update learns. See :func:`advance` for the loop itself.
    """
    counters = np.zeros(4, dtype=np.int64)
    scratch = np.empty((3, 2 * net.window + 1))
    near = gather_buffer(geo)
    st = new_state(x, y, psi, prm)
    path[0, 0] = x
    path[0, 1] = y
    outcome = advance(
        st, counters, weights, net, geo, prm, learn, rng, path, scratch, near, memory, False
    )
    return int(st[S_STEPS]), st[S_LENGTH], outcome == REACHED, counters
