"""The greedy policy: the best of K candidate points on the circle reachable in one learning step.

Point 1 of section 3 (Fig. 2): the robot tests V on the circle of the
positions it can reach by the next learning step and heads for the best.
:func:`best_candidate` is the one candidate loop of the project; what a
candidate scores is its V (the paper) or its one-step backup.
"""

from __future__ import annotations

import math

from . import inline, jit
from .value import _window, value_into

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
    the paper's grid (h = 0.5 m, a 0.2 m step: 18 against 15 a side). A fine grid (the bench's
    401 x 401, h = 0.025 m) goes one candidate at a time.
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

    Each candidate's factors are its own (:func:`rbfnav.core.value._window`), laid into the
    block with exact zeros outside its window; the block's sums run in each candidate's own
    order, rows then columns, and the zeros add exact zeros, so every V has the bits of
    :func:`rbfnav.core.value.value_into` at that candidate. Only the innermost loop, across
    candidates, is new: one weight read serves them all, and it vectorises.
    """
    radius = prm.speed * prm.learning_interval
    side = ring.ex.shape[0]
    nv = 0
    i_lo = j_lo = 1 << 60
    i_hi = j_hi = -1
    for k in range(prm.n_candidates):
        if free[k] == 0:
            continue
        _, cx, cy, inside = _candidate(x, y, psi, k, radius, prm)
        if not inside:
            continue
        i0, nxw, j0, nyw, phi_t = _window(cx, cy, net, scratch)
        for i in range(nxw):
            ring.own[0, nv, i] = scratch[0, i]
        for j in range(nyw):
            ring.own[1, nv, j] = scratch[1, j]
        ring.box[nv, 0] = i0
        ring.box[nv, 1] = nxw
        ring.box[nv, 2] = j0
        ring.box[nv, 3] = nyw
        ring.phi[nv] = phi_t
        ring.ks[nv] = k
        i_lo = min(i_lo, i0)
        i_hi = max(i_hi, i0 + nxw)
        j_lo = min(j_lo, j0)
        j_hi = max(j_hi, j0 + nyw)
        nv += 1
    if nv == 0:
        return True
    bw = i_hi - i_lo
    bh = j_hi - j_lo
    if bw > side or bh > side:
        return False
    _lay(ring, nv, bw, bh, i_lo, j_lo)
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
        den = sum_x[v] * sum_y[v]
        phi_t = ring.phi[v]
        if phi_t == 0.0:
            ring.v[ring.ks[v]] = num[v] / den
        else:
            ring.v[ring.ks[v]] = (num[v] + weights[t] * phi_t) / (den + phi_t)
    return True


@inline
def _lay(ring, nv, bw, bh, i_lo, j_lo):
    """Each candidate's own factors into the block's columns and rows, zeros elsewhere."""
    for i in range(bw):
        for v in range(nv):
            ring.ex[i, v] = 0.0
    for j in range(bh):
        for v in range(nv):
            ring.ey[j, v] = 0.0
    for v in range(nv):
        di = ring.box[v, 0] - i_lo
        for i in range(ring.box[v, 1]):
            ring.ex[di + i, v] = ring.own[0, v, i]
        dj = ring.box[v, 2] - j_lo
        for j in range(ring.box[v, 3]):
            ring.ey[dj + j, v] = ring.own[1, v, j]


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
        e = ey[j]
        for i in range(bw):
            w = weights[row + i]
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
    pass over their common block (:func:`ring_values`), with the same bits.
    """
    radius = prm.speed * prm.learning_interval
    if ring.ex.shape[0] > 0 and ring_values(x, y, psi, weights, net, prm, free, scratch, ring):
        return _best_of_ring(x, y, psi, radius, prm, free, score, ring.v)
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


@inline
def _best_of_ring(x, y, psi, radius, prm, free, score, v):
    """:func:`best_candidate`'s choice from the candidates' values ``v`` (:func:`ring_values`)."""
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
            q = v[k]
        elif score == SCORE_REWARD:
            q = prm.gamma * v[k]
            if _reaches_target(x, y, cx, cy, prm):
                q += prm.reward
        elif _reaches_target(x, y, cx, cy, prm):
            q = prm.reward
        else:
            q = prm.gamma * v[k]
        if not found or q > best_q + TIE_TOLERANCE * abs(best_q):
            best_q = q
            best = a
            found = True
    return best, best_q, found
