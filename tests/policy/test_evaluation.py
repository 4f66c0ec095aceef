import math

import numpy as np
import pytest

from rbfnav import Config, ConfigError, Evaluation, Rectangle, TDLearner, World, evaluate, load_map
from rbfnav.policy.evaluation import Geodesic, eval_starts, geodesic


def test_geodesic_in_free_space_is_the_straight_distance(empty_world):
    g = Geodesic(empty_world)
    for x, y in [(1.0, 2.0), (0.5, 0.5), (4.0, 3.5)]:
        expected = math.hypot(x - 5.0, y - 2.0) - 0.3
        assert g(x, y) == pytest.approx(expected, abs=0.02)


def test_geodesic_goes_round_a_wall():
    w = World((0.0, 0.0, 10.0, 10.0), (8.0, 5.0), 0.3, [Rectangle((4.9, 0.0), (5.0, 8.0))])
    g = Geodesic(w)
    # over the wall's top end (4.9..5.0, 8.0): two straight legs
    a = math.hypot(4.9 - 2.0, 8.0 - 5.0)
    b = math.hypot(8.0 - 5.0, 8.0 - 5.0) - 0.3
    assert g(2.0, 5.0) == pytest.approx(a + 0.1 + b, rel=0.01)


def test_same_seed_same_starts_and_results(wall_world):
    c = Config(max_steps=3000)
    assert eval_starts(wall_world, c, 10, 3) == eval_starts(wall_world, c, 10, 3)
    assert eval_starts(wall_world, c, 10, 3) != eval_starts(wall_world, c, 10, 4)
    learner = TDLearner(wall_world, c, seed=0)
    learner.learn(5)
    a = evaluate(wall_world, learner.prbf, c, 12, seed=2)
    b = evaluate(wall_world, learner.prbf, c, 12, seed=2)
    assert a.rollouts == b.rollouts


def test_metrics_and_success_really_end_in_the_target(wall_world):
    c = Config(max_steps=3000)
    learner = TDLearner(wall_world, c, seed=0)
    learner.learn(20)
    before = learner.prbf.weights.copy()
    ev = evaluate(wall_world, learner.prbf, c, 20, seed=0)
    np.testing.assert_array_equal(learner.prbf.weights, before)  # learning is off
    assert ev.n_starts == 20
    for r, p in zip(ev.rollouts, ev.paths, strict=True):
        assert tuple(p[0]) == r.start
        end_in_target = math.hypot(p[-1, 0] - 8.5, p[-1, 1] - 5.0) <= 0.3
        assert r.success == end_in_target
        if r.success:
            # a path can't be shorter than the geodesic (up to the raster's error)
            assert r.path_ratio >= 0.98
            assert r.path_length == pytest.approx(np.hypot(*np.diff(p, axis=0).T).sum())
        else:
            assert math.isnan(r.path_ratio) and r.steps == 3000
        # the body's clearance (0 is contact): the centre's distance less the radius
        centre = wall_world.clearance(p[:, 0], p[:, 1]).min()
        assert r.min_clearance == pytest.approx(centre - c.robot_radius, abs=1e-12)
        assert r.min_clearance >= -1e-7
    s = ev.summary()
    assert set(s) >= {
        "success_rate",
        "path_ratio_median",
        "path_ratio_mean",
        "min_clearance",
        "n_starts",
    }
    assert s["success_rate"] == np.mean([r.success for r in ev.rollouts])


# --- the pieces of criterion v2: blocked starts, quantiles with failures, the body's optimum ---


def test_blocked_starts_all_have_their_straight_way_blocked():
    import shapely

    from rbfnav.policy.evaluation import blocked_starts

    world = load_map("paper-fig5")
    c = Config()
    starts = blocked_starts(world, c, 60, seed=3)
    assert len(starts) == 60 and starts == blocked_starts(world, c, 60, seed=3)
    assert starts != blocked_starts(world, c, 60, seed=4)
    walls = shapely.union_all(
        [ob.geometry() for ob in world.obstacles] + [shapely.box(*world.bounds).exterior]
    )
    for x, y in starts:
        way = shapely.LineString([(x, y), world.target]).buffer(c.robot_radius)
        assert way.intersects(walls)
        assert world.clearance(x, y)[0] >= c.robot_radius  # and each is a free start
    # the uniform set mixes both kinds: some of its starts see the target straight ahead
    uniform = eval_starts(world, c, 60, seed=3)
    clear = [
        s
        for s in uniform
        if not shapely.LineString([s, world.target]).buffer(c.robot_radius).intersects(walls)
    ]
    assert clear  # some uniform starts see the target


def test_a_map_without_blocked_starts_is_a_clear_error(empty_world):
    from rbfnav.policy.evaluation import blocked_starts

    with pytest.raises(ConfigError, match="too few starts whose straight way"):
        blocked_starts(empty_world, Config(), 5, seed=0)


def _rollouts(ratios):
    from rbfnav.policy.evaluation import Rollout

    return [
        Rollout((0.0, 0.0), r is not None, 10, 1.0, 1.0, math.nan if r is None else r, 0.2)
        for r in ratios
    ]


def test_quantiles_count_a_failure_as_infinite():
    ev = Evaluation(_rollouts([1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, None]), [])
    assert ev.path_ratio_p90 == 9.0  # the failure is the 10 % above
    assert ev.path_ratio_median == 5.0  # today's median: over the successes
    assert ev.path_ratio_quantile(0.5) == 5.0
    two = Evaluation(_rollouts([1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, None, None]), [])
    assert two.path_ratio_p90 == math.inf and two.summary()["path_ratio_p90"] is None
    half = Evaluation(_rollouts([1.0, 1.1, None, None]), [])
    assert half.path_ratio_quantile(0.5) == 1.1 and half.path_ratio_quantile(0.51) == math.inf


def test_body_optimum_and_contacts_on_blocked_starts():
    world = load_map("paper-fig3")
    learner = TDLearner(world, Config(), seed=0)
    kw = {"start_set": "blocked", "keep_paths": False}
    point = evaluate(world, learner.prbf, learner.config, 12, seed=0, **kw)
    body = evaluate(world, learner.prbf, learner.config, 12, seed=0, optimum="body", **kw)
    assert [r.start for r in point.rollouts] == [r.start for r in body.rollouts]
    assert all(
        b.geodesic >= p.geodesic - 1e-9 for p, b in zip(point.rollouts, body.rollouts, strict=True)
    )
    assert any(
        b.geodesic > p.geodesic + 0.05 for p, b in zip(point.rollouts, body.rollouts, strict=True)
    )
    assert sum(r.contacts for r in point.rollouts) > 0  # an obstacle stands on each straight way
    assert point.contacts_per_rollout == np.mean([r.contacts for r in point.rollouts])
    with pytest.raises(ConfigError, match="optimum"):
        evaluate(world, learner.prbf, learner.config, 2, seed=0, optimum="ghost")


def test_a_planner_drives_the_learners_robot_from_the_same_starts():
    """evaluate_planner: the map-knowing descent reaches the target from blocked starts with few
    contacts; a heading straight at the target runs into the obstacle and counts contacts."""
    from rbfnav.planners.mapped import GeodesicDescent
    from rbfnav.policy.evaluation import evaluate_planner

    world = load_map("paper-fig3")
    c = Config()
    starts = eval_starts(world, c, 10, 0, "blocked")
    good = evaluate_planner(world, c, GeodesicDescent(world).heading, starts)
    assert good.success_rate == 1.0 and good.contacts_per_rollout <= 0.2
    assert 1.0 <= good.path_ratio_quantile(0.5) < 1.2
    tx, ty = world.target
    straight = evaluate_planner(world, c, lambda x, y: math.atan2(ty - y, tx - x), starts)
    assert straight.contacts_per_rollout >= 1.0
    assert straight.clearance_median < good.clearance_median + 0.1
    # the reflex stops the body within the sensor's 0.1 m of the obstacle: the body's clearance
    assert 0.0 <= straight.min_clearance <= c.sensor_range + 0.02
    assert [r.start for r in straight.rollouts] == [tuple(s) for s in starts]


def test_the_traps_map_is_as_near_by_path_as_by_straight_line():
    """paper-fig6-traps (its header): free space whose geodesic is close to the straight line,
    unlike paper-fig6's serpentine."""
    ratios = {}
    for name in ("paper-fig6", "paper-fig6-traps"):
        world = load_map(name)
        geo = geodesic(world, 0.1)
        tx, ty = world.target
        starts = eval_starts(world, Config(), 200, 1)
        ratios[name] = np.median(
            [geo(x, y) / (math.hypot(x - tx, y - ty) - world.target_radius) for x, y in starts]
        )
    assert ratios["paper-fig6-traps"] < 1.15 < 2.0 < ratios["paper-fig6"]


def test_a_cut_evaluation_decides_as_a_full_one():
    """cut_ratio: a complete evaluation is the full one, rollout for rollout; an early-stopped one
    marks its cut rollouts; and the criterion's verdict is the full evaluation's."""
    from rbfnav.experiments.protocol import Criterion, check

    crit = Criterion(eval_starts=30)
    for name, config, episodes in (
        ("paper-fig5", Config(bypass="random"), 30),
        ("paper-fig3", Config(), 0),
        ("paper-fig3", Config().replace(candidate_filter="ring"), 20),
    ):
        world = load_map(name)
        learner = TDLearner(world, config, seed=1)
        learner.learn(episodes)
        starts = eval_starts(world, config, crit.eval_starts, 0, "blocked")
        kw = dict(starts=starts, keep_paths=False, optimum="body")
        full = evaluate(world, learner.prbf, config, **kw)
        whole = evaluate(world, learner.prbf, config, **kw, cut_ratio=1.5, max_slow=(1.5, 1000))
        assert whole.records() == full.records() and whole.complete
        short = evaluate(world, learner.prbf, config, **kw, cut_ratio=1.5, max_slow=(1.5, 3))
        assert not any(r.cut for r in full.rollouts)
        if not short.complete:
            assert all(not r.success for r in short.rollouts if r.cut)
            assert all(r.cut or r in full.rollouts for r in short.rollouts)
        assert check(learner, crit, starts).met == crit.judge(full).met


def test_an_episode_stops_once_its_path_is_longer_than_max_length():
    from rbfnav.sim import Simulation

    world = load_map("paper-fig3")
    sim = Simulation(world, Config(), TDLearner(world, Config(), seed=0).prbf)
    rng = np.random.default_rng(0)
    run = sim.episode((1.0, 5.0), 0.0, rng, learn=False, max_length=1.0)
    assert not run.success and 1.0 < run.path_length <= 1.0 + Config().speed
    assert run.steps == len(run.path) - 1
    again = sim.episode((1.0, 5.0), 0.0, np.random.default_rng(0), learn=False)
    np.testing.assert_array_equal(again.path[: run.steps + 1], run.path)


def test_a_planner_is_judged_as_the_learner_is():
    """evaluate_planner's early stop and cut: a heading into the wall fails, and the evaluation
    stops once the criterion is out of reach, its cut rollouts marked."""
    from rbfnav.policy.evaluation import evaluate_planner

    world = load_map("paper-fig3")
    c = Config(max_steps=2000)
    starts = eval_starts(world, c, 20, 0, "blocked")
    tx, ty = world.target
    straight = lambda x, y: math.atan2(ty - y, tx - x)  # noqa: E731
    stopped = evaluate_planner(
        world, c, straight, starts, max_failures=1, max_slow=(1.5, 2), cut_ratio=1.5
    )
    assert not stopped.complete and len(stopped.rollouts) < 20
    assert any(r.cut for r in stopped.rollouts)
    assert all(not r.success for r in stopped.rollouts if r.cut)


@pytest.mark.slow
def test_greedy_planning_senses_and_plans_within_rollouts_and_changes_nothing():
    """greedy_planning='dyna': the untrained fast learner, planning within each greedy rollout as
    in training, reaches the target from every blocked start of paper-fig5 where its frozen V
    fails on many; the learner's weights and obstacle memory are left as they were."""
    from rbfnav.config import load_preset

    world = load_map("paper-fig5")
    frozen = load_preset("fast").replace(dyna_every=1)
    online = frozen.replace(greedy_planning="dyna")
    learner = TDLearner(world, online, seed=0)
    learner.learn(1)
    weights = learner.prbf.weights.copy()
    memory = learner.sim.memory.evidence.copy()
    fresh = TDLearner(world, online, seed=0)
    starts = eval_starts(world, online, 20, 0, "blocked")
    kw = {"starts": starts, "keep_paths": False, "clearance": False, "optimum": "body"}
    ev_frozen = evaluate(world, fresh.prbf, frozen, **kw)
    ev_online = evaluate(world, fresh.prbf, online, memory=fresh.sim.memory.evidence, **kw)
    assert ev_frozen.success_rate <= 0.8 and ev_online.success_rate == 1.0
    # each rollout starts from the same knowledge: the same result twice, nothing changed
    first = evaluate(world, learner.prbf, online, memory=learner.sim.memory.evidence, **kw)
    again = evaluate(world, learner.prbf, online, memory=learner.sim.memory.evidence, **kw)
    assert first.rollouts == again.rollouts
    np.testing.assert_array_equal(learner.prbf.weights, weights)
    np.testing.assert_array_equal(learner.sim.memory.evidence, memory)
    with pytest.raises(ConfigError, match="greedy_planning='dyna' needs the robot's obstacle"):
        evaluate(world, learner.prbf, online, **kw)
    with pytest.raises(ConfigError, match=r"the obstacle memory has shape \(3, 4\), this map"):
        evaluate(world, learner.prbf, online, memory=np.zeros((3, 4)), **kw)


@pytest.mark.parametrize("name", ["paper-fig4", "paper-fig6-traps", "depot", "tb3-world"])
def test_the_banded_geodesic_is_the_whole_rasters(name):
    from rbfnav.policy.evaluation import BandedGeodesic, Geodesic, blocked_starts

    world = load_map(name)
    starts = blocked_starts(world, Config(), 40, 0)
    whole, band = Geodesic(world, 0.1), BandedGeodesic(world, 0.1)
    band.MARGIN = 1.0  # small first boxes, so that most starts need a box to grow
    a = np.array([whole(*s) for s in starts])
    b = np.array([band(*s) for s in starts])
    assert 1 <= len(band.bands) < len(starts)  # boxes are reused for the starts they hold
    if name != "tb3-world":  # where every first box sufficed
        assert band.marches > len(band.bands)  # some boxes grew
    assert np.array_equal(np.isnan(a), np.isnan(b))
    assert np.nanmax(np.abs(a - b) / a) < 1e-3  # fast marching's stencil at a box's edge


@pytest.mark.parametrize("name", ["paper-fig4", "paper-fig6-traps", "depot", "tb3-world"])
def test_a_5_cm_raster_keeps_the_optimum_within_1_5_percent(name):
    # the raster of a large ROS map at 0.05 m: benchmarks/geodesic_error.py measures it on every
    # built-in map (1.26% at most, tb3-world) and on coarser rasters
    from rbfnav.policy.evaluation import Geodesic, blocked_starts

    world = load_map(name)
    starts = blocked_starts(world, Config(), 100, 0)
    fine, coarse = Geodesic(world, 0.1), Geodesic(world.with_raster_resolution(0.05), 0.1)
    a = np.array([fine(*s) for s in starts])
    b = np.array([coarse(*s) for s in starts])
    assert np.nanmax(np.abs(a - b) / a) < 0.015


def test_the_banded_geodesic_of_an_unreachable_start_marches_the_whole_map_once():
    from rbfnav.policy.evaluation import BandedGeodesic, Geodesic

    # a walled-off box in the corner of a 30 m world
    walls = [Rectangle((1.0, 1.0), (4.0, 1.2)), Rectangle((1.0, 3.8), (4.0, 4.0))]
    walls += [Rectangle((1.0, 1.0), (1.2, 4.0)), Rectangle((3.8, 1.0), (4.0, 4.0))]
    world = World((0, 0, 30, 30), (8, 8), obstacles=walls)
    band = BandedGeodesic(world, 0.1)
    band.MARGIN = 1.0
    assert math.isnan(band(2.5, 2.5)) and math.isnan(Geodesic(world, 0.1)(2.5, 2.5))
    marches = band.marches
    assert marches >= 2  # the first box, doubled until it was the whole map
    assert math.isnan(band(2.5, 2.6)) and band.marches == marches  # the whole map's band again
    outside = band(10.0, 10.0)
    assert band.marches == marches and outside == pytest.approx(Geodesic(world, 0.1)(10, 10))
    assert len(band.bands) == 1  # the boxes inside the whole map's were dropped


def test_a_value_function_of_another_map_is_refused_by_name():
    fig3, depot = load_map("paper-fig3"), load_map("depot")
    learner = TDLearner(fig3, Config(), seed=0)
    with pytest.raises(ConfigError, match="not one of depot: its grid spans"):
        evaluate(depot, learner.prbf, learner.config, n_starts=2)
    # the same bounds with the target elsewhere: another task too
    moved = World(fig3.bounds, (2.0, 2.0), fig3.target_radius, fig3.obstacles)
    with pytest.raises(ConfigError, match="its target is"):
        evaluate(moved, learner.prbf, learner.config, n_starts=2)
    # the same bounds and target with other obstacles: a fair test of generalisation
    open_world = World(fig3.bounds, fig3.target, fig3.target_radius, [])
    assert evaluate(open_world, learner.prbf, learner.config, n_starts=2).n_starts == 2


def test_a_rollouts_generator_gives_its_seeds_draws_every_time():
    from rbfnav.policy.evaluation import rollout_rng

    for seed, k in ((0, 3), (7, 0), (0, 3)):
        expected = np.random.default_rng([seed, k]).random(50)
        first = rollout_rng(seed, k).random(50)
        assert np.array_equal(first, expected)
        assert np.array_equal(rollout_rng(seed, k).random(50), expected)  # set back, not resumed
