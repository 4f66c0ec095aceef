"""The greedy policy: the best of K candidate points on the circle reachable in one learning step.

Point 1 of section 3 (Fig. 2): the robot tests V on the circle of the
positions it can reach by the next learning step and heads for the best.
:func:`best_candidate` is the one candidate loop of the project; what a
candidate scores is its V (the paper) or its one-step backup.
"""

from __future__ import annotations

import math

import numpy as np

from . import inline, jit
from .value import TARGET_CUTOFF, value_into

#: Candidates whose values differ by less than this fraction count as tied in the greedy search.
TIE_TOLERANCE = 1e-12

# What a candidate scores (see :func:`best_candidate`).
SCORE_VALUE, SCORE_BACKUP, SCORE_REWARD = 0, 1, 2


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


def ring_block(window: int, hx: float, hy: float, step: float) -> int:
    """The side (neurons) of the block that holds every candidate's window at one learning step,
    or 0 when the batched search does not pay there (decided once, before the first search).

    A candidate one ``step`` from the robot has its nearest grid line at most ceil(step / h)
    lines from the robot's, so the windows (2m + 1 lines each) of all the candidates lie within
    2m + 1 + 2 ceil(step / h) + 1 lines. The block is summed once for all candidates, a
    vectorised sum across them; it pays while its area is at most twice one window's, as on
    the paper's grid (h = 0.5 m, a 0.2 m step: 18 against 15 a side). On a finer grid (the
    bench's 401 x 401, h = 0.025 m) the candidates' factors are still made side by side, and
    each candidate's own window is summed on its own (:func:`_own_windows`).
    """
    side = 2 * window + 1
    block = side + 2 * math.ceil(step / min(hx, hy)) + 1
    return block if block * block <= 2 * side * side else 0


@inline
def _candidate(x, y, psi, k, radius, prm):
    """Candidate k: its heading, its point, and whether it lies inside the world's rectangle."""
    a = psi + 2.0 * math.pi * k / prm.n_candidates
    cx = x + radius * math.cos(a)
    cy = y + radius * math.sin(a)
    inside = not (cx <= prm.xmin or cx >= prm.xmax or cy <= prm.ymin or cy >= prm.ymax)
    return a, cx, cy, inside


@jit
def ring_values(x, y, psi, weights, net, prm, free, scratch, ring):
    """V at every free candidate inside the world, into ``ring.v`` (by candidate index), summed
    over the candidates' common block at once; False (nothing written) when the block would be
    wider than ``ring``'s.

    Each candidate's factors are its own, computed as :func:`rbfnav.core.value._window` computes
    them (the candidates side by side, each with its own operations) and laid into the block
    with exact zeros outside its window; the block's sums run in each candidate's own order,
    rows then columns, and the zeros add exact zeros, so every V has the bits of
    :func:`rbfnav.core.value.value_into` at that candidate. Only the loops' nesting is new: the
    candidates innermost, so that one weight read serves them all and the loops vectorise.
    A ring of the candidates' own windows (``ring.own``, a grid too fine for a common block)
    sums each window on its own (:func:`_own_windows`), and always succeeds.
    """
    radius = prm.speed * prm.learning_interval
    if ring.own[0] == 1:
        return _own_windows(x, y, psi, weights, net, prm, free, scratch, ring)
    side = ring.ex.shape[0]
    m = net.window
    # the block: every candidate lies within the step of (x, y), its nearest line between those
    # of x - step and x + step (the rounding is monotone), its window within m lines of that
    i_lo, i_hi = _lines(x - radius, x + radius, net.gx0, net.ghx, net.gnx, m)
    j_lo, j_hi = _lines(y - radius, y + radius, net.gy0, net.ghy, net.gny, m)
    bw = i_hi - i_lo + 1
    bh = j_hi - j_lo + 1
    if bw > side or bh > side:
        return False
    nv = _gather_candidates(x, y, psi, prm, free, radius, ring)
    if nv == 0:
        return True
    a = net.inv_two_sigma2
    x_axis, y_axis = np.int64(0), np.int64(1)  # one compile for both axes
    _axis_block(ring, x_axis, nv, bw, net.gx0, net.ghx, net.gnx, m, a, net.qx, i_lo, ring.ex, False)
    _axis_block(ring, y_axis, nv, bh, net.gy0, net.ghy, net.gny, m, a, net.qy, j_lo, ring.ey, False)
    _block_sums(weights, net.gnx, ring, nv, bw, bh, i_lo, j_lo)
    # num_v = sum_i c_iv ex_iv, sum_x and sum_y: each in its candidate's order, candidates innermost
    num, sum_x, sum_y = ring.acc[0], ring.acc[1], ring.acc[2]
    for v in range(nv):
        num[v] = 0.0
        sum_x[v] = 0.0
        sum_y[v] = 0.0
    for i in range(bw):
        c = ring.col[i]
        e = ring.ex[i]
        for v in range(nv):
            num[v] += c[v] * e[v]
            sum_x[v] += e[v]
    for j in range(bh):
        e = ring.ey[j]
        for v in range(nv):
            sum_y[v] += e[v]
    t = net.gnx * net.gny
    for v in range(nv):
        dx = ring.pos[0, v] - net.tx
        dy = ring.pos[1, v] - net.ty
        z = (dx * dx + dy * dy - ring.sq[0, v] - ring.sq[1, v]) * a
        den = sum_x[v] * sum_y[v]
        if z > TARGET_CUTOFF:  # the target neuron's share is below 1e-13
            ring.v[ring.ks[v]] = num[v] / den
        else:
            phi_t = math.exp(-z)
            ring.v[ring.ks[v]] = (num[v] + weights[t] * phi_t) / (den + phi_t)
    return True


@jit
def _gather_candidates(x, y, psi, prm, free, radius, ring):
    """The free candidates inside the world into the ring's columns, in candidate order (their
    points, indices and headings); returns how many."""
    nv = 0
    for k in range(prm.n_candidates):
        if free[k] == 0:
            continue
        a, cx, cy, inside = _candidate(x, y, psi, k, radius, prm)
        if inside:
            ring.pos[0, nv] = cx
            ring.pos[1, nv] = cy
            ring.ks[nv] = k
            ring.heading[nv] = a
            nv += 1
    ring.count[0] = nv
    return nv


@inline
def _own_windows(x, y, psi, weights, net, prm, free, scratch, ring):
    """:func:`ring_values` on a grid too fine for a common block: the candidates' factors side
    by side (:func:`_axis_block`, each column its candidate's own window), then each
    candidate's window summed as :func:`rbfnav.core.value._window_value` sums it, with the same
    bits. What is shared is the factors' chains, which one candidate at a time waits on."""
    radius = prm.speed * prm.learning_interval
    nv = _gather_candidates(x, y, psi, prm, free, radius, ring)
    if nv == 0:
        return True
    m = net.window
    side = ring.ex.shape[0]
    a = net.inv_two_sigma2
    x_axis, y_axis, first = np.int64(0), np.int64(1), np.int64(0)
    _axis_block(
        ring, x_axis, nv, side, net.gx0, net.ghx, net.gnx, m, a, net.qx, first, ring.ex, True
    )
    _axis_block(
        ring, y_axis, nv, side, net.gy0, net.ghy, net.gny, m, a, net.qy, first, ring.ey, True
    )
    col = scratch[2]
    ex = ring.ex
    ey = ring.ey
    gnx = net.gnx
    t = gnx * net.gny
    # value._window_value's sum, kept here rather than shared: the shared one (strided column
    # views, or the factors copied into contiguous rows) cost 3 to 5 % of both grids' learning
    # step (docs/performance.md, "What was tried")
    for v in range(nv):
        i0 = ring.lim[0, 1, v]
        nxw = ring.lim[0, 2, v] - i0 + 1
        j0 = ring.lim[1, 1, v]
        nyw = ring.lim[1, 2, v] - j0 + 1
        for i in range(nxw):
            col[i] = 0.0
        sum_y = 0.0
        for jj in range(nyw):
            row = (j0 + jj) * gnx + i0
            wr = weights[row : row + nxw]  # indexed from 0 on: no wraparound test per read
            e = ey[jj, v]
            for i in range(nxw):
                col[i] += e * wr[i]
            sum_y += e
        num = 0.0
        sum_x = 0.0
        for i in range(nxw):
            num += col[i] * ex[i, v]
            sum_x += ex[i, v]
        den = sum_x * sum_y
        dx = ring.pos[0, v] - net.tx
        dy = ring.pos[1, v] - net.ty
        z = (dx * dx + dy * dy - ring.sq[0, v] - ring.sq[1, v]) * a
        if z > TARGET_CUTOFF:  # the target neuron's share is below 1e-13
            ring.v[ring.ks[v]] = num / den
        else:
            phi_t = math.exp(-z)
            ring.v[ring.ks[v]] = (num + weights[t] * phi_t) / (den + phi_t)
    return True


@inline
def _nearest_line(u, u0, h, n):
    """The grid line nearest u (as :func:`rbfnav.core.value._axis_weights` finds it)."""
    return min(max(int(math.floor((u - u0) / h + 0.5)), 0), n - 1)


@inline
def _lines(lo, hi, u0, h, n, m):
    """The first and last grid lines of the windows of every point between lo and hi."""
    return max(_nearest_line(lo, u0, h, n) - m, 0), min(_nearest_line(hi, u0, h, n) + m, n - 1)


@jit
def _axis_block(ring, axis, nv, rows, u0, h, n, m, a, q, first, out, own):
    """Each candidate's Gaussian factors along one axis into its column of ``out``: the block's
    rows (the block's line ``first`` its row 0), zeros elsewhere; with ``own``, its own window's
    (row 0 its window's first line; nothing else written).

    :func:`rbfnav.core.value._axis_weights`'s operations for each candidate, in three passes:
    each candidate's ratios (one exponential each); then the chains of powers, row j of
    ``ring.chain`` the j-th factor up and down of every candidate, a loop across candidates
    that vectorises (a chain is a run of dependent products, which one candidate at a time
    would wait on); then each candidate's factors laid into its column."""
    pos = ring.pos[axis]
    near = ring.lim[axis, 0]
    lo = ring.lim[axis, 1]
    hi = ring.lim[axis, 2]
    f = ring.fac[0]
    g = ring.fac[1]
    up = ring.fac[2]
    down = ring.fac[3]
    sq = ring.sq[axis]
    reach = 0
    for v in range(nv):  # each candidate's nearest line and offset from it
        nr = _nearest_line(pos[v], u0, h, n)
        near[v] = nr
        lo[v] = max(nr - m, 0)
        hi[v] = min(nr + m, n - 1)
        dn = pos[v] - (u0 + nr * h)
        up[v] = dn  # for the next loop
        sq[v] = dn * dn
        reach = max(reach, hi[v] - nr, nr - lo[v])
    for v in range(nv):  # the ratios, the exponentials alone in their loop
        f[v] = math.exp(2.0 * up[v] * h * a)
    for v in range(nv):
        g[v] = 1.0 / f[v]
        up[v] = 1.0
        down[v] = 1.0
    above = ring.chain[0]
    below = ring.chain[1]
    for j in range(1, reach + 1):
        row = above[j]
        qj = q[m + j]
        for v in range(nv):
            up[v] *= f[v]
            row[v] = up[v] * qj
        row = below[j]
        qj = q[m - j]
        for v in range(nv):
            down[v] *= g[v]
            row[v] = down[v] * qj
    qm = q[m]
    for v in range(nv):
        start = lo[v] if own else first
        c = near[v] - start
        r0 = lo[v] - start
        r1 = hi[v] - start
        if not own:
            for r in range(r0):
                out[r, v] = 0.0
            for r in range(r1 + 1, rows):
                out[r, v] = 0.0
        out[c, v] = qm
        for j in range(1, r1 - c + 1):
            out[c + j, v] = above[j, v]
        for j in range(1, c - r0 + 1):
            out[c - j, v] = below[j, v]


@inline
def _block_sums(weights, gnx, ring, nv, bw, bh, i_lo, j_lo):
    """The block's column sums per candidate, c_iv = sum_j ey_jv y_ij, rows in order (the sum
    of :func:`rbfnav.core.value._window_value`, with the candidates innermost)."""
    col = ring.col
    ey = ring.ey
    for i in range(bw):
        for v in range(nv):
            col[i, v] = 0.0
    for j in range(bh):
        row = (j_lo + j) * gnx + i_lo
        wr = weights[row : row + bw]
        e = ey[j]
        for i in range(bw):
            w = wr[i]
            c = col[i]
            for v in range(nv):
                c[v] += e[v] * w


@jit
def best_candidate(x, y, psi, weights, net, prm, free, scratch, score, ring):
    """The greedy search over the free candidates; returns (heading, score, found).

    Candidate k lies at heading psi + 2 pi k / K, one step length away.
    ``SCORE_VALUE`` (the paper's step 1) scores it V(c); ``SCORE_BACKUP`` scores
    it r when the move to it passes through the target disc and gamma V(c)
    otherwise: the one-step Bellman backup; ``SCORE_REWARD`` (section 2's greedy
    policy) scores it gamma V(c), plus r when the move passes through the disc. Candidates with ``free[k] == 0``
    and those outside the world's outer rectangle are skipped. Candidates
    start at the current heading, and a later one wins only if it beats the
    best so far by more than ``TIE_TOLERANCE`` (relative), so ties keep the
    robot going straight whatever the rounding of V. ``found`` is False when
    no candidate is left (the heading is then psi).

    With a non-empty ``ring`` (:func:`ring_block`) the candidates' values are summed in one
    pass over their common block, or window by window from factors made side by side
    (:func:`ring_values`), with the same bits; an empty one goes one candidate at a time.
    """
    radius = prm.speed * prm.learning_interval
    if ring.ex.shape[0] > 0 and ring_values(x, y, psi, weights, net, prm, free, scratch, ring):
        return _best_of_ring(x, y, psi, prm, score, ring)
    # one candidate at a time: _best_of_ring's loop with V summed as it goes (not first into
    # ring.v, which would cost a fine grid a second pass over the candidates' headings)
    best_q = 0.0
    found = False
    best = psi
    for k in range(prm.n_candidates):
        if free[k] == 0:
            continue
        a, cx, cy, inside = _candidate(x, y, psi, k, radius, prm)
        if not inside:
            continue
        if score == SCORE_VALUE:
            q = value_into(cx, cy, weights, net, scratch)
        elif score == SCORE_REWARD:
            q = prm.gamma * value_into(cx, cy, weights, net, scratch)
            if _reaches_target(x, y, cx, cy, prm):
                q += prm.reward
        elif _reaches_target(x, y, cx, cy, prm):
            q = prm.reward
        else:
            q = prm.gamma * value_into(cx, cy, weights, net, scratch)
        if not found or q > best_q + TIE_TOLERANCE * abs(best_q):
            best_q = q
            best = a
            found = True
    return best, best_q, found


@jit
def _best_of_ring(x, y, psi, prm, score, ring):
    """:func:`best_candidate`'s choice among the candidates :func:`ring_values` valued, in
    candidate order, from the headings, points and values it kept."""
    best_q = 0.0
    found = False
    best = psi
    for u in range(ring.count[0]):
        v = ring.v[ring.ks[u]]
        cx = ring.pos[0, u]
        cy = ring.pos[1, u]
        if score == SCORE_VALUE:
            q = v
        elif score == SCORE_REWARD:
            q = prm.gamma * v
            if _reaches_target(x, y, cx, cy, prm):
                q += prm.reward
        elif _reaches_target(x, y, cx, cy, prm):
            q = prm.reward
        else:
            q = prm.gamma * v
        if not found or q > best_q + TIE_TOLERANCE * abs(best_q):
            best_q = q
            best = ring.heading[u]
            found = True
    return best, best_q, found
