"""The value function V(x), a normalised RBF network, and its learning rule, equation (6).

    V(x) = sum_p y_p phi_p(x) / sum_p phi_p(x),   phi_p(x) = exp(-|x - c_p|^2 / (2 sigma^2))

V is summed over the window of grid neurons around x (plus the target
neuron); :func:`eq6` is the paper's update of one neuron's weight. The seam
here is how a value target moves the weights (:func:`move_towards`): the
nearest neuron by equation (6), or every neuron near x in proportion to its
share (normalised LMS).
"""

from __future__ import annotations

import math

import numpy as np

from . import inline, jit

INF = math.inf
#: exp(-30) < 1e-13: a target neuron this far (in units of 2 sigma^2) adds nothing to V.
TARGET_CUTOFF = 30.0

# Parts of the spreading seam (see :func:`move_towards`).
SPREAD_NEAREST, SPREAD_NLMS = 0, 1
PARTS = {"nearest": SPREAD_NEAREST, "nlms": SPREAD_NLMS}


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


@inline
def _window(x, y, net, scratch):
    """The Gaussian factors of the window around x (into scratch rows 0 and 1) and the target's.

    Returns (first column, columns, first row, rows, phi_t), where phi_t is the
    target neuron's factor on the window's scale, 0 beyond ``TARGET_CUTOFF``.
    """
    a = net.inv_two_sigma2
    i0, nxw, sx = _axis_weights(x, net.gx0, net.ghx, net.gnx, net.window, a, net.qx, scratch[0])
    j0, nyw, sy = _axis_weights(y, net.gy0, net.ghy, net.gny, net.window, a, net.qy, scratch[1])
    dx = x - net.tx
    dy = y - net.ty
    z = (dx * dx + dy * dy - sx - sy) * a
    phi_t = 0.0 if z > TARGET_CUTOFF else math.exp(-z)
    return i0, nxw, j0, nyw, phi_t


@inline
def _window_value(weights, net, scratch, i0, nxw, j0, nyw, phi_t):
    """V from the window's factors (see :func:`value_into`)."""
    ex = scratch[0]
    ey = scratch[1]
    col = scratch[2]
    for i in range(nxw):
        col[i] = 0.0
    sum_y = 0.0
    for jj in range(nyw):
        row = (j0 + jj) * net.gnx + i0
        wr = weights[row : row + nxw]  # indexed from 0 on: no wraparound test per read
        e = ey[jj]
        for i in range(nxw):
            col[i] += e * wr[i]
        sum_y += e
    num = 0.0
    sum_x = 0.0
    for i in range(nxw):
        num += col[i] * ex[i]
        sum_x += ex[i]
    den = sum_x * sum_y
    if phi_t == 0.0:  # the target neuron's share is below 1e-13
        return num / den
    return (num + weights[net.gnx * net.gny] * phi_t) / (den + phi_t)


@jit
def value_into(x, y, weights, net, scratch):
    """V(x) of the PRBF network from the neurons near x (section 3, Fig. 1).

    The grid's Gaussians are separable, phi_ij(x) = ex_i(x) ey_j(y), so only
    the (2m+1)^2 neurons of the window around the nearest one are summed,
    with 2(2m+1) one-dimensional factors; the target neuron is always
    included. The neglected neurons change V by at most
    ``truncation_bound * (max y - min y)`` (see :mod:`rbfnav.learning.prbf`).
    Cost: O(m^2), independent of the number of neurons. ``scratch`` is a
    (3, 2m + 1) work array, so that the hot loop allocates nothing.

    The rows are first folded into column sums c_i = sum_j ey_j y_ij, whose
    inner loop runs along a row (an axpy the compiler vectorises); summing
    each row against ex instead would be one long chain of dependent
    additions, about twice as slow.
    """
    i0, nxw, j0, nyw, phi_t = _window(x, y, net, scratch)
    return _window_value(weights, net, scratch, i0, nxw, j0, nyw, phi_t)


@jit
def values(xs, ys, weights, net):
    """:func:`value_into` at many points."""
    out = np.empty(xs.shape[0])
    scratch = np.empty((3, 2 * net.window + 1))
    for k in range(xs.shape[0]):
        out[k] = value_into(xs[k], ys[k], weights, net, scratch)
    return out


@jit
def value_reach(net, step):
    """How far from x the neurons lie that a learning step at x reads or moves: the window
    around each candidate on the circle of radius ``step`` (and around x itself)."""
    return step + (net.window + 2) * max(net.ghx, net.ghy)


@jit
def covered(x, y, reach, net, tiles):
    """Whether every neuron within ``reach`` of (x, y) has its weight set (``tiles``:
    :attr:`Memory.tiles`): always for a dense network; for a lazy one, whether every tile the
    square of side 2 ``reach`` meets is set."""
    if tiles.shape[0] == 0:
        return True
    t = net.tile
    i0 = max(int(math.floor((x - reach - net.gx0) / net.ghx)), 0) // t
    i1 = min(int(math.ceil((x + reach - net.gx0) / net.ghx)), net.gnx - 1) // t
    j0 = max(int(math.floor((y - reach - net.gy0) / net.ghy)), 0) // t
    j1 = min(int(math.ceil((y + reach - net.gy0) / net.ghy)), net.gny - 1) // t
    for j in range(j0, j1 + 1):
        for i in range(i0, i1 + 1):
            if tiles[j, i] == 0:
                return False
    return True


@jit
def nearest_neuron(x, y, net):
    """Index of the neuron closest to (x, y): grid arithmetic, then the target neuron.

    When the target neuron and the nearest grid neuron are equally close (the
    target on a grid node), the grid neuron wins, unless ``net.target_ties``.
    """
    i = min(max(int(math.floor((x - net.gx0) / net.ghx + 0.5)), 0), net.gnx - 1)
    j = min(max(int(math.floor((y - net.gy0) / net.ghy + 0.5)), 0), net.gny - 1)
    k = j * net.gnx + i
    t = net.gnx * net.gny
    dg = (x - net.axes[i]) ** 2 + (y - net.axes[net.gnx + j]) ** 2
    dt = (x - net.tx) ** 2 + (y - net.ty) ** 2
    if net.target_ties:
        return t if dt <= dg else k
    return t if dt < dg else k


@jit
def eq6(weights, k, target, eta):
    """Equation (6): y*_p <- (1 - eta) y*_p + eta (r + gamma max V), for neuron k.

    ``target`` is the backed-up value r_{t-1} + gamma max_psi V_t(x_t) (or r
    alone at the target, where the episode ends).
    """
    weights[k] = (1.0 - eta) * weights[k] + eta * target  # eq. (6)


@inline
def move_towards(x, y, target, kit):
    """The spreading seam: move V(x) towards ``target`` with step size eta.

    ``SPREAD_NEAREST``: equation (6) on the neuron nearest to x.
    ``SPREAD_NLMS``: :func:`nlms`.
    """
    if kit.variant.spread == SPREAD_NEAREST:
        eq6(kit.weights, nearest_neuron(x, y, kit.net), target, kit.prm.eta)
    else:
        nlms(x, y, target, kit.weights, kit.net, kit.prm.eta, kit.scratch)


@jit
def nlms(x, y, target, weights, net, eta, scratch):
    """A normalised LMS step over the window's neurons and the target neuron.

    Each neuron moves in proportion to its share g_p = phi_p / sum phi, scaled
    so that V(x) itself moves by exactly eta (target - V(x)).
    """
    i0, nxw, j0, nyw, phi_t = _window(x, y, net, scratch)
    v = _window_value(weights, net, scratch, i0, nxw, j0, nyw, phi_t)
    ex = scratch[0]
    ey = scratch[1]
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
    t = net.gnx * net.gny
    den = sum_x * sum_y + phi_t
    # g_p = phi_p / den; the step on w_p is eta * delta * g_p / sum g^2
    c = eta * (target - v) * den / (sq_x * sq_y + phi_t * phi_t)
    for j in range(nyw):
        row = (j0 + j) * net.gnx + i0
        e = c * ey[j]
        for i in range(nxw):
            weights[row + i] += e * ex[i]
    weights[t] += c * phi_t
