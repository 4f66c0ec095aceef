import numpy as np
import pytest
import shapely

from rbfnav import Circle, MapError, Polygon, Rectangle, World, load_map
from rbfnav.maps.world import OccupancyGrid


def test_occupied_and_clearance(wall_world):
    w = wall_world
    assert w.occupied(np.array([4.95]), np.array([5.0]))[0]
    assert w.occupied(np.array([2.5]), np.array([7.5]))[0]
    assert not w.occupied(np.array([7.0]), np.array([2.0]))[0]
    assert w.occupied(np.array([-0.1, 10.1]), np.array([5.0, 5.0])).all()
    # clearance against shapely's distance to the obstacles and the border
    rng = np.random.default_rng(0)
    pts = rng.uniform(0, 10, size=(400, 2))
    pts = pts[~w.occupied(pts[:, 0], pts[:, 1])]
    shapes = shapely.union_all([ob.geometry() for ob in w.obstacles if not isinstance(ob, Circle)])
    border = shapely.box(*w.bounds).exterior
    ref = np.minimum(
        shapely.distance(shapes, shapely.points(pts)), shapely.distance(border, shapely.points(pts))
    )
    for cx, cy, r in w.circles:
        ref = np.minimum(ref, np.hypot(pts[:, 0] - cx, pts[:, 1] - cy) - r)
    np.testing.assert_allclose(w.clearance(pts[:, 0], pts[:, 1]), ref, atol=1e-9)


def test_raster_marks_obstacles(wall_world):
    r = wall_world.raster
    assert r.hx <= 0.02 and r.hy <= 0.02
    xs, ys = r.centres()
    i = np.searchsorted(xs, 4.95)
    j = np.searchsorted(ys, 5.0)
    assert r.occupied[j, i] and not r.occupied[j, i - 10]


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"target": (11.0, 5.0)}, "outside the world"),
        ({"target": (4.95, 5.0)}, "inside an obstacle"),
        ({"target": (2.5, 7.5)}, "inside an obstacle"),
        ({"target_radius": 0.0}, "> 0"),
        ({"target_radius": float("nan")}, "> 0"),
        ({"bounds": (0.0, 0.0, 0.0, 10.0)}, "width and height"),
        ({"bounds": (0.0, 0.0, float("inf"), 10.0)}, "finite"),
        ({"bounds": (0.0, 0.0, 1e9, 1e9)}, "too large"),
        ({"obstacles": [Rectangle((20.0, 20.0), (21.0, 21.0))]}, "outside the world"),
    ],
)
def test_impossible_worlds(kwargs, match):
    args = {
        "bounds": (0.0, 0.0, 10.0, 10.0),
        "target": (8.0, 5.0),
        "target_radius": 0.3,
        "obstacles": [Rectangle((4.9, 2.0), (5.0, 8.0)), Circle((2.5, 7.5), 0.6)],
    }
    args.update(kwargs)
    with pytest.raises(MapError, match=match):
        World(**args)


def test_grid_segments_trace_cell_boundaries():
    occ = np.zeros((5, 6), dtype=bool)
    occ[1:3, 2:5] = True  # a 3 x 2 block
    occ[4, 0] = True  # a corner cell
    g = OccupancyGrid(occ, (-1.0, 2.0), 0.5)
    segs = g.segments()
    total = np.hypot(segs[:, 2] - segs[:, 0], segs[:, 3] - segs[:, 1]).sum()
    assert total == pytest.approx((2 * (3 + 2) + 4) * 0.5)
    # merged runs: the block is 4 segments, the corner cell 4
    assert len(segs) == 8
    w = World((-1.0, 2.0, 2.0, 4.5), (1.8, 4.3), 0.1, grid=g)
    assert w.occupied(np.array([0.5]), np.array([2.75]))[0]
    assert not w.occupied(np.array([0.5]), np.array([3.75]))[0]


def test_round_trip_dict(wall_world):
    again = World.from_dict(wall_world.to_dict())
    np.testing.assert_array_equal(again.segments, wall_world.segments)
    np.testing.assert_array_equal(again.circles, wall_world.circles)
    assert again.target == wall_world.target


def test_polygon_segments_close_the_ring():
    segs = Polygon(((0.0, 0.0), (1.0, 0.0), (0.0, 1.0))).segments()
    np.testing.assert_array_equal(segs[-1], [0.0, 1.0, 0.0, 0.0])


def test_every_built_in_map_keeps_its_fine_raster():
    from rbfnav.maps import builtin_names
    from rbfnav.maps.world import FINE_CELLS, FINE_RESOLUTION

    for name in builtin_names():
        w = load_map(name)
        h = w.raster_resolution()
        if w.grid is None:
            assert h == FINE_RESOLUTION
        else:  # a divisor of the map's cell, of at most 2 cm
            k = w.grid.resolution / h
            assert h <= FINE_RESOLUTION and abs(k - round(k)) < 1e-9
        assert w.raster.occupied.size <= FINE_CELLS and not w.large


def test_a_large_world_gets_a_coarser_raster_that_keeps_its_thinnest_obstacle(tmp_path):
    from rbfnav.maps import generate
    from rbfnav.maps.world import FINE_CELLS

    w = load_map(generate.circles_yaml(tmp_path, 200.0))
    assert w.raster_resolution() == pytest.approx(0.1)  # 4 M cells over 200 x 200 m
    # walls 6 cm thick in a 100 m world: the cell budget alone would give 5 cm, the walls 3 cm
    walls = [Rectangle((10.0 * k, 5.0), (10.0 * k + 0.06, 95.0)) for k in range(1, 9)]
    thin = World((0, 0, 100, 100), (95, 50), obstacles=walls)
    assert World((0, 0, 100, 100), (95, 50)).raster_resolution() == pytest.approx(0.05)
    h = thin.raster_resolution()
    assert h == pytest.approx(0.03) and thin.raster_cells() > FINE_CELLS and thin.large
    r = thin.raster
    assert r.occupied.size == thin.raster_cells()
    xs, _ = r.centres()
    for wall in walls:  # each wall covers a column of cell centres along its whole length
        cols = np.flatnonzero((xs > wall.min[0]) & (xs < wall.max[0]))
        assert cols.size >= 1
        rows = r.occupied[:, cols].any(axis=1)
        assert rows.sum() >= (90 / h) - 2


def test_a_large_ros_map_is_rastered_at_its_own_resolution(tmp_path):
    from rbfnav.maps import generate

    w = load_map(generate.corridors_ros(tmp_path, 1000))  # 50 m at 0.05 m: 9 M cells at 1.7 cm
    assert w.raster_resolution() == w.grid.resolution == 0.05
    assert w.raster.occupied.shape == w.grid.occupied.shape
    assert np.array_equal(w.raster.occupied, w.grid.occupied)


@pytest.mark.parametrize("name", ["paper-fig5", "paper-fig6-traps", "depot", "circles"])
def test_the_raster_is_the_exact_point_test_at_every_cell_centre(name, tmp_path):
    from rbfnav.maps import generate

    # circles are tested only near their boxes when rastering (cheap on 10,000 of them)
    world = (
        load_map(generate.circles_yaml(tmp_path, 60.0, radius=(0.05, 1.5)))
        if name == "circles"
        else load_map(name)
    )
    r = world.raster
    xs, ys = r.centres()
    X, Y = np.meshgrid(xs, ys)
    assert np.array_equal(r.occupied, world.occupied(X, Y))


def test_occupied_and_clearance_near_each_chunk_of_points_are_those_of_every_obstacle(tmp_path):
    from rbfnav import sim
    from rbfnav.maps import generate, load_map
    from rbfnav.maps.world import NEAR_FILTER

    world = load_map(generate.circles_yaml(tmp_path, 300.0))
    assert len(world.circles) == 888 > NEAR_FILTER  # the chunked tests
    rng = np.random.default_rng(0)
    walk = np.cumsum(rng.normal(0.0, 0.3, (5000, 2)), axis=0) + 150.0  # a path's points
    points = np.vstack([walk, rng.uniform(0.0, 300.0, (3000, 2))])  # and scattered ones
    x, y = points[:, 0], points[:, 1]
    inside = world._occupied_but_circles(x, y)
    for cx, cy, r in world.circles:
        inside |= (x - cx) ** 2 + (y - cy) ** 2 <= r * r
    every = sim.clearance(world.segments, world.circles, x, y)
    every[inside] = 0.0
    assert inside.any() and not inside.all()
    assert np.array_equal(world.occupied(x, y), inside)
    assert np.array_equal(world.clearance(x, y), every)  # the same bits
    assert np.array_equal(world.occupied(x[:1], y[:1]), inside[:1])  # one point


@pytest.mark.parametrize("name", ["paper-fig5", "depot", "tb3-world", "corridors"])
def test_the_cells_clear_of_a_distance_are_those_whose_clearance_reaches_it(name, tmp_path):
    """Raster.clear_of (a dilation by a disc) keeps the cells that the distance transform says
    are at least that far from every occupied cell and the border, to the last cell, at
    distances that fall on whole cells too."""
    from rbfnav.maps import generate

    world = load_map(generate.corridors_ros(tmp_path, 600) if name == "corridors" else name)
    r = world.raster
    clearance = r.clearance()
    h = max(r.hx, r.hy)
    for d in (0.1 + h, 3 * r.hx, 2 * r.hy, 0.37, 0.5 * h):
        fits = r.clear_of(d)
        assert np.array_equal(fits, clearance >= d), d
        assert 0 < fits.sum() < fits.size
