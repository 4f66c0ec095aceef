"""V(x) of the PRBF network and its updates against direct, independent formulas."""

import numpy as np
import pytest

from rbfnav.core import value
from rbfnav.learning.prbf import PRBF, TRUNCATION_TOLERANCE, truncation_bound
from tests.helpers import beyond, direct_value


def test_prbf_value_matches_the_direct_formula():
    rng = np.random.default_rng(1)
    c = rng.uniform(0, 5, size=(60, 2))
    w = rng.normal(size=60)
    sigma = 0.7
    for x, y in rng.uniform(0, 5, size=(50, 2)):
        v = value.value_full(x, y, w, c, 1 / (2 * sigma**2))
        assert v == pytest.approx(direct_value(x, y, w, c, sigma), rel=1e-12, abs=1e-12)


def test_prbf_value_is_stable_far_from_every_centre():
    c = np.array([[0.0, 0.0], [1.0, 0.0]])
    w = np.array([2.0, 4.0])
    # exp(-d^2/2s^2) underflows for every neuron here; the stabilised sum does not
    v = value.value_full(100.0, 0.0, w, c, 1 / (2 * 0.1**2))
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
    errs = [
        abs(small(x, y) - direct_value(x, y, net.weights, net.centers, sigma))
        for x, y in rng.uniform(0, [60 * h, 46 * h], size=(50, 2))
    ]
    assert max(errs) > 1e3 * max(worst, 1e-15) or sigma < 0.3 * h


def test_move_towards_moves_v_exactly_to_the_target_with_phi_and_eta_one(empty_world):
    _, sim = beyond(empty_world, spread="phi")
    prbf = sim.prbf
    before = prbf.weights.copy()
    value.move_towards(2.3, 1.7, 0.123, sim.kit)
    assert prbf(2.3, 1.7) == pytest.approx(0.123, abs=1e-12)
    assert (prbf.weights != before).sum() > 9  # the neighbours moved too
    # 'nearest' moves one weight, by equation (6)
    _, sim2 = beyond(empty_world, eta=0.5)
    prbf2 = sim2.prbf
    before = prbf2.weights.copy()
    value.move_towards(2.3, 1.7, 0.0, sim2.kit)
    changed = np.flatnonzero(prbf2.weights != before)
    assert changed.tolist() == [prbf2.nearest(2.3, 1.7)]
    assert prbf2.weights[changed[0]] == pytest.approx(0.5 * before[changed[0]])
