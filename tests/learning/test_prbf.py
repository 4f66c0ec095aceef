import numpy as np
import pytest

from rbfnav import PRBF, Config


def test_centres_cover_the_world_and_the_target(empty_world):
    net = PRBF.for_world(empty_world, Config(grid_spacing=0.5), np.random.default_rng(0))
    assert net.shape == (9, 13)
    assert len(net.centers) == 9 * 13 + 1
    assert tuple(net.centers[-1]) == empty_world.target
    assert net.centers[:-1, 0].min() == 0.0 and net.centers[:-1, 0].max() == 6.0


def test_target_initialisation_puts_the_maximum_at_the_target(empty_world):
    c = Config()
    net = PRBF.for_world(empty_world, c, np.random.default_rng(0))
    xs, ys = np.meshgrid(np.linspace(0.1, 5.9, 59), np.linspace(0.1, 3.9, 39))
    v = net(xs, ys)
    j, i = np.unravel_index(np.argmax(v), v.shape)
    assert np.hypot(xs[j, i] - 5.0, ys[j, i] - 2.0) < 0.3
    assert net.weights[-1] == c.reward
    # a neuron 2 m away: 2 - 0.3 m outside the disc = 8.5 learning steps of 0.2 m
    k = net.nearest(3.0, 2.0)
    assert net.weights[k] == pytest.approx(10 * 0.9**8.5)


def test_a_scaled_target_initialisation_keeps_the_shape_and_the_target_at_r(empty_world):
    full = PRBF.for_world(empty_world, Config(), np.random.default_rng(0))
    low = PRBF.for_world(empty_world, Config(init_scale=1e-3), np.random.default_rng(0))
    tx, ty = empty_world.target
    inside = np.hypot(full.centers[:, 0] - tx, full.centers[:, 1] - ty) <= empty_world.target_radius
    assert inside[:-1].any()  # a grid node in the disc (the target on the grid)
    np.testing.assert_allclose(low.weights[~inside], 1e-3 * full.weights[~inside], rtol=1e-12)
    assert np.all(low.weights[inside] == 10.0) and full.weights[-1] == 10.0
    dip = PRBF.for_world(
        empty_world, Config(init_scale=1e-3, disc_init="scaled"), np.random.default_rng(0)
    )
    np.testing.assert_allclose(dip.weights[:-1], 1e-3 * full.weights[:-1], rtol=1e-12)
    # the greedy direction is unchanged far from the target, V is small there, large at it
    assert np.argmax(low(np.array([1.0, 2.0, 3.0]), 2.0)) == 2
    assert low(1.0, 2.0) < 1e-3 * 10 and low(5.0, 2.0) > 1.0


def test_constant_and_random_initialisation(empty_world):
    const = PRBF.for_world(
        empty_world, Config(init="constant", init_scale=2.5), np.random.default_rng(0)
    )
    assert np.all(const.weights == 2.5)
    assert const(1.234, 3.21) == pytest.approx(2.5)
    a = PRBF.for_world(empty_world, Config(init="random"), np.random.default_rng(7))
    b = PRBF.for_world(empty_world, Config(init="random"), np.random.default_rng(7))
    np.testing.assert_array_equal(a.weights, b.weights)
    assert 0 <= a.weights.min() and a.weights.max() <= 1 and a.weights.std() > 0.1
