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


# --- beyond the paper: ring sensors, backups, Dyna planning ---------------------------------------


def _beyond(world, **changes):
    """(config, params, prbf, memory with an obstacle memory) for ``world``."""
    from rbfnav import Config, robot
    from rbfnav.learner import TDLearner

    base = {"candidate_filter": "ring", "update": "lookahead", "eta": 1.0, "dyna": "sweep"}
    c = Config(**{**base, **changes})
    learner = TDLearner(world, c, seed=0)
    return c, robot.params(world, c), learner.prbf, learner.memory


def test_ring_scan_frees_exactly_the_ways_the_grown_body_can_take(wall_world):
    from rbfnav import robot

    c, prm, _, memory = _beyond(wall_world)
    geo = robot.geometry(wall_world, c)
    near = kernels.gather_buffer(geo)
    out = np.zeros(c.n_candidates, dtype=np.uint8)
    rho = c.robot_radius + c.ring_margin
    blocked_seen = 0
    for x, y, psi in [(4.65, 5.0, 0.3), (4.75, 2.1, 2.0), (2.5, 6.75, -1.0), (1.5, 1.6, 0.0)]:
        kernels.ring_scan(x, y, psi, geo, prm, near, out, memory, False)
        for k in range(c.n_candidates):
            a = psi + 2 * math.pi * k / c.n_candidates
            t = kernels.cast_disc(x, y, math.cos(a), math.sin(a), rho, wall_world.segments,
                                  wall_world.circles)  # fmt: skip
            assert out[k] == (t >= c.step_length), (x, y, k)
        blocked_seen += int((out == 0).sum())
    assert blocked_seen > 10  # the points were chosen near obstacles
    assert not memory.evidence.any()  # record=False remembers nothing


def test_ring_readings_mark_points_on_obstacle_surfaces_within_range(wall_world):
    from rbfnav import robot

    c, prm, _, memory = _beyond(wall_world, ring_range=1.5)
    geo = robot.geometry(wall_world, c)
    near = kernels.gather_buffer(geo)
    out = np.zeros(c.n_candidates, dtype=np.uint8)
    x, y = 4.2, 5.0
    kernels.ring_scan(x, y, 0.0, geo, prm, near, out, memory, True)
    j, i = np.nonzero(memory.evidence)
    x0, y0, h = memory.ev_geom
    px, py = x0 + (i + 0.5) * h, y0 + (j + 0.5) * h
    assert len(px) >= 10  # the thin wall 0.7 m ahead fills much of the ring's view
    assert (wall_world.clearance(px, py) <= h * math.sqrt(0.5) + 1e-9).all()
    assert (np.hypot(px - x, py - y) <= 1.5 + h).all()


def test_plan_with_an_empty_memory_gives_the_discounted_grid_distance(empty_world):
    c, prm, prbf, memory = _beyond(empty_world, grid_spacing=0.1, sigma=0.05)
    reached = kernels.plan(prbf.weights, prbf.net, prm, memory)
    n = prbf.centers.shape[0] - 1
    assert reached == n
    d_plan = np.log(prbf.weights[:n] / c.reward) / math.log(c.gamma) * c.step_length
    tx, ty = empty_world.target
    d = np.maximum(np.hypot(prbf.centers[:n, 0] - tx, prbf.centers[:n, 1] - ty) - 0.3, 0.0)
    assert (d_plan >= d - 1e-9).all()
    # 16-neighbour moves overestimate a straight line by less than 3 %, plus the first cell
    assert (d_plan <= 1.03 * d + 0.1).all()


def test_plan_goes_around_a_remembered_wall_and_zeroes_what_it_cannot_reach(empty_world):
    c, prm, prbf, memory = _beyond(empty_world, grid_spacing=0.1, sigma=0.05)
    x0, y0, h = memory.ev_geom
    ys = np.arange(0.5, 3.5, h / 2)
    memory.evidence[((ys - y0) / h).astype(int), int((3.0 - x0) / h)] = 1  # a wall at x = 3
    kernels.plan(prbf.weights, prbf.net, prm, memory)
    w = prbf.weights
    k = prbf.nearest(1.0, 2.0)  # behind the wall, seen from the target at (5, 2)
    d_plan = math.log(w[k] / c.reward) / math.log(c.gamma) * c.step_length
    rho = c.robot_radius + c.ring_margin
    around = math.hypot(2.0, 1.5 + rho) + math.hypot(2.0, 1.5 + rho) - 0.3
    assert d_plan >= 0.97 * around  # not through the wall: around one of its ends
    at_wall = np.flatnonzero(
        (np.abs(prbf.centers[:-1, 0] - 3.0) < rho - h) & (np.abs(prbf.centers[:-1, 1] - 2.0) < 1.0)
    )
    assert at_wall.size and (w[at_wall] == 0.0).all()


def test_update_at_moves_v_exactly_to_the_target_with_phi_and_eta_one(empty_world):
    _, prm, prbf, _ = _beyond(empty_world, spread="phi")
    scratch = np.empty((3, 2 * prbf.window + 1))
    before = prbf.weights.copy()
    kernels.update_at(2.3, 1.7, 0.123, prbf.weights, prbf.net, prm, scratch)
    assert prbf(2.3, 1.7) == pytest.approx(0.123, abs=1e-12)
    assert (prbf.weights != before).sum() > 9  # the neighbours moved too
    # 'nearest' moves one weight, by equation (6)
    _, prm2, prbf2, _ = _beyond(empty_world, eta=0.5)
    before = prbf2.weights.copy()
    kernels.update_at(2.3, 1.7, 0.0, prbf2.weights, prbf2.net, prm2, scratch)
    changed = np.flatnonzero(prbf2.weights != before)
    assert changed.tolist() == [prbf2.nearest(2.3, 1.7)]
    assert prbf2.weights[changed[0]] == pytest.approx(0.5 * before[changed[0]])


def test_best_candidate_skips_blocked_ways_and_scores_the_target_r(empty_world):
    c, prm, prbf, _ = _beyond(empty_world)
    scratch = np.empty((3, 2 * prbf.window + 1))
    free = np.ones(c.n_candidates, dtype=np.uint8)
    # 0.1 m from the target disc, facing it: the move reaches the target and scores r
    a, q, found = kernels.best_candidate(4.6, 2.0, 0.0, prbf.weights, prbf.net, prm, free, scratch)
    assert found and q == c.reward and math.cos(a) > 0.9
    # far away the best is gamma V(c); blocking it hands the choice to another candidate
    a, q, _ = kernels.best_candidate(1.0, 2.0, 0.0, prbf.weights, prbf.net, prm, free, scratch)
    assert q == pytest.approx(c.gamma * prbf(1.0 + 0.2 * math.cos(a), 2.0 + 0.2 * math.sin(a)))
    free[0] = 0
    a2, _, _ = kernels.best_candidate(1.0, 2.0, 0.0, prbf.weights, prbf.net, prm, free, scratch)
    assert a2 != pytest.approx(a)
    free[:] = 0
    assert not kernels.best_candidate(1.0, 2.0, 0.0, prbf.weights, prbf.net, prm, free, scratch)[2]
