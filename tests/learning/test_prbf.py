import numpy as np
import pytest

from rbfnav import PRBF, Config, load_map
from rbfnav.maps import builtin_names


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


# --- lazy networks: weights set in tiles when first touched ----------------------------------

LAZY_CONFIGS = [
    Config(),
    Config(grid_spacing=0.1, sigma=0.05),
    Config(init_scale=0.3, disc_init="reward"),
    Config(init="constant", init_scale=0.5),
]


def _set_mask(prbf):
    """Which weights of a lazy network are set (the target neuron always is)."""
    _, _, _, _, nx, ny = prbf.grid
    mask = np.zeros(len(prbf.weights), dtype=bool)
    grid = mask[:-1].reshape(int(ny), int(nx))
    for rows, cols in prbf.set_tiles():
        grid[rows, cols] = True
    mask[-1] = True
    return mask


@pytest.mark.parametrize("config", LAZY_CONFIGS, ids=["default", "fine", "scaled", "constant"])
def test_a_lazy_network_sets_a_tile_to_the_dense_networks_bits(config):
    for name in builtin_names():
        world = load_map(name)
        dense = PRBF.for_world(world, config, np.random.default_rng(0))
        lazy = PRBF.for_world(world, config, np.random.default_rng(0), lazy=True, tile=8)
        assert lazy.lazy and not dense.lazy and lazy.tiles.sum() == 0
        x, y = world.target
        assert len(lazy.materialise(x, y, 1.0)) > 0
        assert len(lazy.materialise(x, y, 1.0)) == 0  # set once
        mask = _set_mask(lazy)
        assert 1 < mask.sum() < len(mask)
        assert np.array_equal(lazy.weights[mask], dense.weights[mask]), name
        lazy.materialise(x, y, 1e9)
        assert np.array_equal(lazy.weights, dense.weights), name
        assert np.array_equal(lazy.centers, dense.centers)


def test_a_lazy_copy_holds_the_set_tiles_and_nothing_else():
    world = load_map("depot")
    net = PRBF.for_world(world, Config(), np.random.default_rng(0), lazy=True, tile=4)
    net.materialise(*world.target, 1.0)
    net.weights[_set_mask(net)] += 0.25
    other = net.copy()
    assert np.array_equal(other.tiles, net.tiles) and other.tiles is not net.tiles
    assert np.array_equal(other.weights, net.weights)  # unset weights are 0 in both
    other.materialise(0.5, 0.5, 0.5)
    assert other.tiles.sum() > net.tiles.sum()
    other.set_weights(net)
    assert np.array_equal(other.tiles, net.tiles)
    assert np.array_equal(other.weights[_set_mask(net)], net.weights[_set_mask(net)])


def test_v_of_a_lazy_network_reads_the_tiles_not_set_at_their_initial_weights():
    world = load_map("depot")
    config = Config(grid_spacing=0.1, sigma=0.05)
    dense = PRBF.for_world(world, config, np.random.default_rng(0))
    lazy = PRBF.for_world(world, config, np.random.default_rng(0), lazy=True, tile=8)
    lazy.materialise(*world.target, 1.0)
    xmin, ymin, xmax, ymax = world.bounds
    X, Y = np.meshgrid(np.linspace(xmin, xmax, 23), np.linspace(ymin, ymax, 17))
    before = lazy.tiles.copy()
    assert np.array_equal(lazy(X, Y), dense(X, Y))
    assert np.array_equal(lazy.tiles, before)  # read from a copy: the network sets nothing
