"""The sensor, the 135-degree reflex and collision safety."""

import math

import numpy as np
import pytest
import shapely
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from rbfnav import Circle, Config, ConfigError, MapError, Polygon, Rectangle, TDLearner, World
from rbfnav.learning.prbf import PRBF
from rbfnav.robot import step_cap
from tests.helpers import blocked, run, sense


def test_sensor_reads_the_free_distance(empty_world):
    c = Config()
    # 6 m wide world, robot radius 0.1: from x = 1 heading east the body meets the wall at x = 5.9
    assert sense(empty_world, c, 1.0, 2.0, 0.0) == 4.9
    assert not blocked(empty_world, c, 1.0, 2.0, 0.0)
    assert blocked(empty_world, c, 5.85, 2.0, 0.0)


def test_reflex_turns_by_135_degrees():
    """A robot driven straight at a wall stops at it and leaves at +-135 degrees."""
    w = World((0.0, 0.0, 4.0, 4.0), (0.5, 3.5), 0.2, [Rectangle((2.0, 0.0), (2.1, 3.0))])
    c = Config(max_steps=60, reflex_steps=20, init="constant")  # flat V: greedy keeps heading
    prbf = PRBF.for_world(w, c, np.random.default_rng(0))
    turns = set()
    for seed in range(12):
        r = run(w, prbf, c, (1.0, 1.0), 0.0, np.random.default_rng(seed), learn=False)
        path = r.path
        assert r.reflexes >= 1
        d = np.diff(path, axis=0)
        moving = np.hypot(d[:, 0], d[:, 1]) > 0
        headings = np.arctan2(d[moving, 1], d[moving, 0])
        before = headings[0]
        after = headings[np.argmax(np.abs(headings - before) > 1e-9)]
        turn = math.degrees((after - before + math.pi) % (2 * math.pi) - math.pi)
        turns.add(round(turn, 6))
        # it stopped within sensor range of the wall (body at <= 0.1 m)
        assert 2.0 - 0.1 - c.sensor_range - c.speed <= path[:, 0].max() <= 2.0 - 0.1
    assert turns == {135.0, -135.0}


def _assert_never_inside(world: World, config: Config, path: np.ndarray) -> None:
    shapes = [ob.geometry() for ob in world.obstacles] + [shapely.box(*world.bounds).exterior]
    union = shapely.union_all(shapes)
    moves = shapely.linestrings(np.stack([path[:-1], path[1:]], axis=1))
    moved = shapely.length(moves) > 0
    # the swept body never overlaps an obstacle (1e-7 m of floating-point slack); GEOS may warn of
    # a division by zero on moves only a few ulps long, so the distances are checked to be finite
    with np.errstate(divide="ignore"):
        gaps = shapely.distance(union, moves[moved])
    assert np.isfinite(gaps).all()
    assert gaps.min() >= config.robot_radius - 1e-7
    inside = shapely.contains_xy(shapely.box(*world.bounds), path[:, 0], path[:, 1])
    assert inside.all()


def test_never_passes_through_thin_walls_or_polygon_corners(wall_world):
    """Erratic motion (random weights, all behaviours) against thin walls and sharp corners."""
    for extra in [{}, {"bypass": "random"}, {"negative_reward": 0.001, "stuck_check": 20}]:
        c = Config(init="random", max_steps=4000, **extra)
        learner = TDLearner(wall_world, c, seed=5)
        for _ in range(6):
            _, path = learner.episode()
            _assert_never_inside(wall_world, c, path)


def test_corridor_of_zero_thickness_walls():
    """Walls as thin as a polygon sliver, approached at grazing angles."""
    sliver = Polygon(((3.0, 0.5), (3.001, 0.5), (3.0005, 5.5)))
    w = World((0.0, 0.0, 6.0, 6.0), (5.0, 3.0), 0.3, [sliver, Rectangle((1.0, 4.0), (5.0, 4.0005))])
    c = Config(init="random", max_steps=5000)
    learner = TDLearner(w, c, seed=2)
    for _ in range(5):
        _, path = learner.episode()
        _assert_never_inside(w, c, path)


rects = st.builds(
    lambda x, y, w, h: Rectangle((x, y), (x + w, y + h)),
    st.floats(0.0, 5.5),
    st.floats(0.0, 5.5),
    st.floats(0.02, 2.0),
    st.floats(0.02, 2.0),
)
discs = st.builds(
    lambda x, y, r: Circle((x, y), r),
    st.floats(0.3, 5.7),
    st.floats(0.3, 5.7),
    st.floats(0.05, 0.8),
)


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    obstacles=st.lists(st.one_of(rects, discs), max_size=6),
    target=st.tuples(st.floats(0.5, 5.5), st.floats(0.5, 5.5)),
    seed=st.integers(0, 10_000),
    bypass=st.sampled_from(["off", "random"]),
)
@pytest.mark.slow
def test_random_maps_keep_the_robot_out_of_obstacles(obstacles, target, seed, bypass):
    """Random valid maps and seeds: never inside an obstacle, V finite, every episode ends properly."""
    try:
        world = World((0.0, 0.0, 6.0, 6.0), target, 0.3, obstacles)
        learner = TDLearner(world, Config(init="random", max_steps=1500, bypass=bypass), seed=seed)
    except (MapError, ConfigError):
        assume(False)  # an impossible map: the loaders' tests cover the message
        return
    cap = step_cap(world, learner.config)
    for _ in range(4):
        record, path = learner.episode()
        _assert_never_inside(world, learner.config, path)
        assert not world.occupied(path[:, 0], path[:, 1]).any()
        assert record.success or record.steps == cap
        if record.success:
            assert np.hypot(*(path[-1] - world.target)) <= world.target_radius
    assert np.isfinite(learner.prbf.weights).all()
    assert np.isfinite(learner.prbf(path[:, 0], path[:, 1])).all()
