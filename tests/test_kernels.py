"""The compiled geometry and value function against direct, independent formulas."""

import math

import numpy as np
import pytest
import shapely

from rbfnav import kernels
from rbfnav.prbf import PRBF, TRUNCATION_TOLERANCE, truncation_bound


def brute_cast(px, py, psi, rho, shape, max_t=5.0, n=20001):
    """First t where the disc at p + t u touches ``shape``, by dense sampling."""
    ts = np.linspace(0.0, max_t, n)
    pts = shapely.points(px + ts * math.cos(psi), py + ts * math.sin(psi))
    hit = np.flatnonzero(shapely.distance(shape, pts) <= rho)
    return ts[hit[0]] if hit.size else math.inf


def test_cast_disc_matches_sampling(wall_world):
    w = wall_world
    shapes = shapely.union_all(
        [ob.geometry() for ob in w.obstacles] + [shapely.box(*w.bounds).exterior]
    )
    rng = np.random.default_rng(3)
    checked = 0
    while checked < 150:
        px, py = rng.uniform(0.2, 9.8, 2)
        rho = rng.uniform(0.02, 0.3)
        if w.clearance(px, py)[0] <= rho + 1e-3:
            continue
        psi = rng.uniform(0, 2 * math.pi)
        t = kernels.cast_disc(px, py, math.cos(psi), math.sin(psi), rho, w.segments, w.circles)
        ref = brute_cast(px, py, psi, rho, shapes)
        if math.isinf(ref):
            assert t > 5.0 - 1e-3
        else:
            # sampling step 2.5e-4; circles are 64-gons in shapely (error < 1e-3 m)
            assert t == pytest.approx(ref, abs=2e-3)
        checked += 1


def test_cast_head_on_and_tangent():
    segs = np.array([[2.0, -1.0, 2.0, 1.0]])
    none = np.zeros((0, 3))
    assert kernels.cast_disc(0.0, 0.0, 1.0, 0.0, 0.5, segs, none) == pytest.approx(1.5)
    # grazing past the end point, and moving away
    assert kernels.cast_disc(0.0, 1.6, 1.0, 0.0, 0.5, segs, none) == math.inf
    assert kernels.cast_disc(0.0, 0.0, -1.0, 0.0, 0.5, segs, none) == math.inf
    # towards the end point's rounded cap
    t = kernels.cast_disc(2.0, 3.0, 0.0, -1.0, 0.5, segs, none)
    assert t == pytest.approx(1.5)
    circ = np.array([[5.0, 0.0, 1.0]])
    assert kernels.cast_disc(0.0, 0.0, 1.0, 0.0, 0.5, np.zeros((0, 4)), circ) == pytest.approx(3.5)


def direct_value(x, y, w, c, sigma):
    phi = np.exp(-((x - c[:, 0]) ** 2 + (y - c[:, 1]) ** 2) / (2 * sigma**2))
    return (w * phi).sum() / phi.sum()


def test_prbf_value_matches_the_direct_formula():
    rng = np.random.default_rng(1)
    c = rng.uniform(0, 5, size=(60, 2))
    w = rng.normal(size=60)
    sigma = 0.7
    for x, y in rng.uniform(0, 5, size=(50, 2)):
        v = kernels.value_full(x, y, w, c, 1 / (2 * sigma**2))
        assert v == pytest.approx(direct_value(x, y, w, c, sigma), rel=1e-12, abs=1e-12)


def test_prbf_value_is_stable_far_from_every_centre():
    c = np.array([[0.0, 0.0], [1.0, 0.0]])
    w = np.array([2.0, 4.0])
    # exp(-d^2/2s^2) underflows for every neuron here; the stabilised sum does not
    v = kernels.value_full(100.0, 0.0, w, c, 1 / (2 * 0.1**2))
    assert v == pytest.approx(4.0)


def grid_net(nx=9, ny=7, h=0.5, sigma=0.5, target=(2.2, 1.3)):
    xs, ys = np.arange(nx) * h, np.arange(ny) * h
    X, Y = np.meshgrid(xs, ys)
    c = np.vstack([np.column_stack([X.ravel(), Y.ravel()]), [target]])
    return PRBF(c, np.zeros(len(c)), sigma, (0.0, 0.0, h, h, nx, ny))


def test_nearest_neuron_by_grid_arithmetic():
    net = grid_net()
    c = net.centers
    rng = np.random.default_rng(0)
    for x, y in rng.uniform(-0.5, 4.5, size=(300, 2)):
        k = net.nearest(x, y)
        d = np.hypot(c[:, 0] - x, c[:, 1] - y)
        assert d[k] == pytest.approx(d.min())


@pytest.mark.parametrize("h, sigma", [(0.5, 0.5), (0.5, 0.25), (0.5, 1.5), (0.1, 0.3), (1.0, 0.2)])
def test_windowed_value_is_within_the_stated_bound_of_the_full_formula(h, sigma):
    net = grid_net(nx=61, ny=47, h=h, sigma=sigma, target=(h * 30.3, h * 20.7))
    rng = np.random.default_rng(2)
    net.weights[:] = rng.uniform(-3.0, 10.0, size=net.weights.size)
    bound = truncation_bound(h, sigma, net.window) * np.ptp(net.weights)
    assert bound <= TRUNCATION_TOLERANCE * np.ptp(net.weights)
    worst = 0.0
    for x, y in rng.uniform(0, [60 * h, 46 * h], size=(300, 2)):
        full = direct_value(x, y, net.weights, net.centers, sigma)
        worst = max(worst, abs(net(x, y) - full))
    assert worst <= bound + 1e-12
    # and the window really is a truncation: a window of 1 cell is measurably worse
    small = PRBF(net.centers, net.weights, sigma, net.grid, window=1)
    errs = [abs(kernels.value(x, y, small.weights, small.net) - direct_value(x, y, net.weights, net.centers, sigma))
            for x, y in rng.uniform(0, [60 * h, 46 * h], size=(50, 2))]  # fmt: skip
    assert max(errs) > 1e3 * max(worst, 1e-15) or sigma < 0.3 * h


def test_index_cast_agrees_with_the_full_cast_within_reach(wall_world):
    """Casting against the gathered neighbours is exact within reach, and beyond it never shorter."""
    w = wall_world
    reach = 0.45
    geo = w.geometry(reach)
    near = kernels.gather_buffer(geo)
    rng = np.random.default_rng(8)
    n = 0
    while n < 2000:
        px, py = rng.uniform(0.05, 9.95, 2)
        rho = rng.uniform(0.05, 0.2)
        if w.clearance(px, py)[0] <= rho:
            continue
        psi = rng.uniform(0, 2 * math.pi)
        ux, uy = math.cos(psi), math.sin(psi)
        full = kernels.cast_disc(px, py, ux, uy, rho, w.segments, w.circles)
        ns, nc = kernels.gather(px, py, reach, geo, near)
        local = kernels.cast_gathered(px, py, ux, uy, rho, geo, near, ns, nc)
        if full <= reach - rho:
            assert local == full
        else:
            assert local > reach - rho
        n += 1
