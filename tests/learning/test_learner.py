"""TD learning: equation (6) by hand, determinism, and each improvement's behaviour."""

import math

import numpy as np
import pytest
from scipy import ndimage

from rbfnav import Config, Rectangle, TDLearner, World
from rbfnav.learning.prbf import PRBF
from tests.helpers import direct_value, run, sense


def test_equation_6_on_a_hand_computed_case(empty_world):
    """Two learning steps in an empty world: the first neuron's weight moves as eq. (6) says."""
    c = Config(learning_interval=1, max_steps=1, eta=0.25, gamma=0.8)
    net = PRBF.for_world(empty_world, c, np.random.default_rng(0))
    before = net.weights.copy()
    start = (1.1, 1.9)
    k = net.nearest(*start)
    # step 1: learning step at the start (heading chosen), then one move of `speed`
    run(empty_world, net, c, start, 0.0, np.random.default_rng(0), learn=True)
    np.testing.assert_array_equal(net.weights, before)  # no previous state yet: nothing learned
    c2 = c.replace(max_steps=2)
    net2 = PRBF.for_world(empty_world, c2, np.random.default_rng(0))
    path2 = run(empty_world, net2, c2, start, 0.0, np.random.default_rng(0), learn=True).path
    x1, y1 = path2[1]
    v1 = direct_value(x1, y1, before, net.centers, c.sigma)
    expected = (1 - 0.25) * before[k] + 0.25 * (0.0 + 0.8 * v1)
    assert net2.weights[k] == pytest.approx(expected, rel=1e-12)
    changed = np.flatnonzero(net2.weights != before)
    assert changed.tolist() == [k]


def test_reaching_the_target_gives_the_reward():
    w = World((0.0, 0.0, 4.0, 2.0), (2.0, 1.0), 0.3)
    c = Config(init="constant", init_scale=1e-12, eta=0.5, n_candidates=4)
    net = PRBF.for_world(w, c, np.random.default_rng(0))
    r = run(w, net, c, (1.0, 1.0), 0.0, np.random.default_rng(0), learn=True)
    length, success, path = r.path_length, r.success, r.path
    assert success and np.hypot(*(path[-1] - (2.0, 1.0))) <= 0.3
    assert length == pytest.approx(0.7 + c.speed, abs=c.speed)
    # the last learning-step state's neuron got eta * r
    assert net.weights.max() == pytest.approx(0.5 * c.reward)


def test_same_seed_same_weights_and_records(wall_world):
    c = Config(max_steps=3000, bypass="random", negative_reward=1e-4, stuck_check=50)
    runs = []
    for _ in range(2):
        learner = TDLearner(wall_world, c, seed=11)
        runs.append((learner.learn(8), learner.prbf.weights.copy()))
    assert runs[0][0] == runs[1][0]
    np.testing.assert_array_equal(runs[0][1], runs[1][1])
    other = TDLearner(wall_world, c, seed=12)
    assert other.learn(8) != runs[0][0]


def test_learning_improves_on_a_wall_map():
    w = World((0.0, 0.0, 10.0, 10.0), (8.5, 5.0), 0.3, [Rectangle((4.5, 2.5), (5.5, 7.5))])
    learner = TDLearner(w, Config(), seed=1)
    first = learner.learn(10)
    later = learner.learn(30)
    assert np.mean([r.steps for r in later[-10:]]) < np.mean([r.steps for r in first])
    assert sum(r.success for r in later[-10:]) >= 8


def test_negative_reinforcement_lowers_values_near_obstacles():
    w = World((0.0, 0.0, 10.0, 10.0), (8.5, 5.0), 0.3, [Rectangle((4.5, 2.5), (5.5, 7.5))])
    vals = []
    for neg in (0.0, 0.05):
        learner = TDLearner(w, Config(negative_reward=neg, max_steps=5000), seed=3)
        learner.learn(15)
        vals.append(learner.prbf(np.full(9, 4.2), np.linspace(3, 7, 9)).mean())
    assert vals[1] < vals[0]


def test_stuck_check_fires_and_escapes():
    """A robot in a box around a wall-facing trap: the stuck check sends it off at random."""
    w = World(
        (0.0, 0.0, 6.0, 6.0),
        (5.0, 3.0),
        0.3,
        [
            Rectangle((2.0, 1.0), (2.1, 5.0)),
            Rectangle((0.5, 1.0), (2.1, 1.1)),
            Rectangle((0.5, 4.9), (2.1, 5.0)),
        ],
    )
    c = Config(stuck_check=20, stuck_threshold=1.0, max_steps=6000)
    learner = TDLearner(w, c, seed=0)
    record, _ = learner.episode(start=(1.5, 3.0))
    assert record.escapes >= 1
    off = TDLearner(w, c.replace(stuck_check=0), seed=0).episode(start=(1.5, 3.0))[0]
    assert off.escapes == 0


@pytest.mark.parametrize("mode", ["fixed", "random"])
def test_bypass_follows_the_boundary(mode):
    """Bypassing a long wall keeps the body near its boundary and gets round it."""
    w = World((0.0, 0.0, 10.0, 10.0), (8.5, 5.0), 0.3, [Rectangle((4.5, 1.0), (5.0, 9.0))])
    c = Config(
        bypass=mode,
        bypass_steps=600,
        bypass_min_steps=500,
        bypass_max_steps=700,
        init="target",
        max_steps=4000,
    )
    learner = TDLearner(w, c, seed=4)
    record, path = learner.episode(start=(2.0, 5.0), learn=False)
    assert record.bypasses >= 1 and record.reflexes == 0
    assert record.success
    clear = w.clearance(path[:, 0], path[:, 1])
    near_wall = (path[:, 0] > 4.0) & (path[:, 0] < 5.5)
    # while passing the wall, the body stays within about sensor_range of it
    assert clear[near_wall].max() < c.robot_radius + 3 * c.sensor_range + 0.3
    assert clear.min() >= c.robot_radius


def test_bypass_duration_is_capped():
    """Following a closed boundary stops after bypass_steps: it never loops for ever."""
    w = World((0.0, 0.0, 10.0, 10.0), (9.0, 9.0), 0.3, [Rectangle((4.0, 4.0), (6.0, 6.0))])
    c = Config(bypass="fixed", bypass_steps=150, init="constant", max_steps=400)
    learner = TDLearner(w, c, seed=0)
    # constant V and heading east from the block's left: it meets the block and follows it
    record, _ = learner.episode(start=(3.5, 5.0), learn=False)
    assert record.bypasses >= 1
    # about 15 steps before the block, 150 following it, then learning steps every 10 again
    assert record.learning_steps >= 20


def test_gradual_starts_grow_from_the_target(wall_world):
    c = Config(gradual_r0=1.0, gradual_dr=0.5, max_steps=500)
    learner = TDLearner(wall_world, c, seed=0)
    recs = learner.learn(6)
    for r in recs:
        d = math.hypot(r.start_x - 8.5, r.start_y - 5.0)
        assert wall_world.target_radius < d <= r.start_radius + 0.03
    assert [r.start_radius for r in recs] == [1.0, 1.5, 2.0, 2.5, 3.0, 3.5]
    assert learner.starts.radius(100) == math.inf


def test_uniform_starts_avoid_obstacles_and_the_target(wall_world):
    learner = TDLearner(wall_world, Config(), seed=0)
    rng = np.random.default_rng(0)
    pts = np.array([learner.free.sample(rng) for _ in range(300)])
    assert (wall_world.clearance(pts[:, 0], pts[:, 1]) >= 0.1).all()
    assert (np.hypot(pts[:, 0] - 8.5, pts[:, 1] - 5.0) > 0.3).all()
    assert pts[:, 0].min() < 2 and pts[:, 0].max() > 8  # spread over the world


def test_unreachable_target_is_refused():
    from rbfnav import ConfigError

    # a small target disc in a corner: the body (radius 0.1) cannot get its centre into it
    cornered = World((0.0, 0.0, 6.0, 6.0), (0.04, 0.04), 0.05)
    with pytest.raises(ConfigError, match="cannot be reached"):
        TDLearner(cornered, Config())


def test_a_learner_validates_its_configuration_once_up_to_its_first_episode(monkeypatch):
    """Building a learner, warming the core up and the first episode check the configuration
    once (they did five times), and the warm-up leaves the learner as it was."""
    import rbfnav.config
    import rbfnav.learning.learner
    import rbfnav.sim
    from rbfnav import load_map
    from rbfnav.config import load_preset, validate

    config = load_preset("fast-online").replace(max_steps=500)  # replay, Dyna, the ring
    calls = []

    def counted(c, source="config"):
        calls.append(c)
        return validate(c, source)

    for module in (rbfnav.config, rbfnav.learning.learner, rbfnav.sim):
        monkeypatch.setattr(module, "validate", counted)
    learner = TDLearner(load_map("paper-fig3"), config, seed=0)
    weights, rng = learner.prbf.weights.copy(), learner.rng.bit_generator.state
    memory = learner.sim.memory.evidence.copy()
    rbfnav.sim.warm_up(learner.sim)
    np.testing.assert_array_equal(learner.prbf.weights, weights)
    np.testing.assert_array_equal(learner.sim.memory.evidence, memory)
    assert learner.rng.bit_generator.state == rng
    learner.episode()
    assert calls == [config]


def test_a_simulation_built_on_its_own_still_refuses_a_bad_configuration():
    from rbfnav import ConfigError, load_map
    from rbfnav.sim import Simulation

    with pytest.raises(ConfigError, match="eta: must lie in"):
        Simulation(load_map("paper-fig3"), Config(eta=2.0))


# --- beyond the paper ---------------------------------------------------------------------------


def _fast(**changes):
    from rbfnav.config import load_preset

    return load_preset("fast").replace(**changes)


def test_fast_preset_is_deterministic_and_resumes_bit_for_bit():
    from rbfnav import load_map

    world = load_map("paper-fig4")
    c = _fast(max_steps=3000)
    once = TDLearner(world, c, seed=5)
    once.learn(6)
    first = TDLearner(world, c, seed=5)
    first.learn(3)
    state = first.training_state()
    assert state["memory"]["evidence"] and state["memory"]["visited"]  # it remembers
    again = TDLearner.resume(
        world,
        c,
        PRBF(first.prbf.centers, first.prbf.weights.copy(), first.prbf.sigma, first.prbf.grid),
        state,
    )
    again.learn(3)
    np.testing.assert_array_equal(once.prbf.weights, again.prbf.weights)
    np.testing.assert_array_equal(once.sim.memory.evidence, again.sim.memory.evidence)
    assert [r.as_row() for r in once.history] == [r.as_row() for r in again.history]


def test_exploring_starts_take_the_offer_farthest_from_where_training_has_been():
    from rbfnav import load_map

    world = load_map("paper-fig3")
    learner = TDLearner(world, _fast(start_offers=6, max_steps=2000), seed=1)
    learner.learn(3)
    visited = learner.novelty.visited.copy()
    state = learner.rng.bit_generator.state
    offers = [learner.starts(learner.episodes_done, learner.rng) for _ in range(6)]
    learner.rng.bit_generator.state = state
    record, _ = learner.episode()
    dist = ndimage.distance_transform_edt(~visited)
    cell = learner.novelty.cell
    far = [dist[int(y / cell), int(x / cell)] for x, y in offers]
    assert (record.start_x, record.start_y) == offers[int(np.argmax(far))]


def test_replay_sweeps_are_deterministic_and_change_what_is_learned():
    from rbfnav import load_map

    world = load_map("paper-fig3")
    c = Config(candidate_filter="ring", update="lookahead", eta=1.0, max_steps=2000)
    a = TDLearner(world, c.replace(replay_sweeps=2), seed=2)
    b = TDLearner(world, c.replace(replay_sweeps=2), seed=2)
    plain = TDLearner(world, c, seed=2)
    for learner in (a, b, plain):
        learner.learn(3)
    np.testing.assert_array_equal(a.prbf.weights, b.prbf.weights)
    # every learning step with a free candidate is remembered
    assert 0 < a.sim.memory.count[0] <= sum(r.learning_steps for r in a.history)
    assert not np.array_equal(a.prbf.weights, plain.prbf.weights)


def test_the_ring_keeps_the_greedy_policy_out_of_walls():
    """In front of fig. 3's block, facing the target behind it, the paper's greedy heading runs into
    the block; with the ring sensors it never does."""
    from rbfnav import PRBFAgent

    agent = PRBFAgent("paper-fig3", seed=0, candidate_filter="ring")
    paper = PRBFAgent("paper-fig3", seed=0)
    world = agent.world
    x, y = 4.25, 5.0
    xmin, ymin, xmax, ymax = world.bounds
    obs = np.array(
        [2 * (x - xmin) / (xmax - xmin) - 1, 2 * (y - ymin) / (ymax - ymin) - 1, 0, 0],
        dtype=np.float32,
    )

    def way(a):
        heading = math.pi * float(a[0])
        return sense(world, agent.config, x, y, heading)

    assert way(paper.predict(obs)[0]) < agent.config.step_length
    assert way(agent.predict(obs)[0]) >= agent.config.step_length


@pytest.mark.parametrize("seed", [-1, 1.5, "0", True])
def test_a_seed_that_numpy_cannot_take_is_refused_by_name(seed):
    world = World((0.0, 0.0, 4.0, 4.0), (3.0, 2.0), 0.3, [])
    with pytest.raises(ValueError, match=r"^seed must be"):
        TDLearner(world, seed=seed)
    assert TDLearner(world, seed=np.int64(3)).seed == 3
