"""The body's drive: the point robot unchanged, a differential drive within its limits."""

import dataclasses
import math

import numpy as np
import pytest

from rbfnav import Config, load_map
from rbfnav.config.profiles import load_robot
from rbfnav.core import drive
from rbfnav.learning.learner import TDLearner
from rbfnav.sim import Simulation


def _episodes(robot, n=4):
    world = load_map("paper-fig3")
    prbf = TDLearner(world, Config(), seed=0).prbf.copy()
    sim = Simulation(world, Config(), prbf, robot=robot)
    out = []
    for k in range(n):
        r = sim.episode((1.0 + k, 1.0), 0.5 * k, np.random.default_rng([5, k]), learn=True)
        out.append((r.steps, r.success, r.reflexes, r.path.copy()))
    return world, sim, out


def test_the_point_profile_runs_the_papers_robot_bit_for_bit():
    _, _, plain = _episodes(None)
    _, _, point = _episodes(load_robot("point"))
    assert all(
        a[:3] == b[:3] and np.array_equal(a[3], b[3]) for a, b in zip(plain, point, strict=True)
    )


def test_a_differential_drive_keeps_its_limits_and_never_touches_an_obstacle():
    tb3 = load_robot("turtlebot3-burger").scaled(0.0)  # motion noise would break the limits
    k = tb3.kinematics
    world, sim, episodes = _episodes(tb3)
    assert sim.prm.speed == pytest.approx(k.max_speed * k.dt) and sim.prm.robot_radius == tb3.radius
    turned = stood = 0
    for _, _, reflexes, path in episodes:
        moves = np.diff(path, axis=0)
        d = np.hypot(moves[:, 0], moves[:, 1])
        assert d.max() <= k.max_speed * k.dt + 1e-12
        # it speeds up no faster than its acceleration (it stops at once at an obstacle)
        assert np.all(np.diff(d) <= k.max_accel * k.dt * k.dt + 1e-12)
        going = np.flatnonzero(d > 1e-9)
        pairs = going[1:][np.diff(going) == 1]  # two moves in a row
        a = np.arctan2(moves[pairs, 1], moves[pairs, 0])
        b = np.arctan2(moves[pairs - 1, 1], moves[pairs - 1, 0])
        bend = np.abs((a - b + math.pi) % (2 * math.pi) - math.pi)
        assert np.all(bend <= k.max_turn_rate * k.dt + 1e-9)
        clear = world.clearance(path[:, 0], path[:, 1]) - tb3.radius
        assert clear.min() >= 0.0
        turned += reflexes
        stood += int(np.sum(d <= 1e-9))
    assert turned > 0 and stood > turned  # the reflex's 135 degrees take several standing steps


def test_the_drives_seams_run_in_compiled_code_only():
    seams = (drive.follow, drive.halt, drive.moved, drive.believed, drive.commanded)
    for seam in (*seams, drive.start_belief, drive.record, drive.sensed, drive.stop_at):
        with pytest.raises(TypeError, match="compiled code only"):
            seam(*[None] * seam.__code__.co_argcount)


def _noisy(noise, seed=5, n=4, mode="localised"):
    world = load_map("paper-fig3")
    prbf = TDLearner(world, Config(), seed=0).prbf.copy()
    robot = _mode(load_robot("turtlebot3-burger").scaled(noise), mode)
    sim = Simulation(world, Config(), prbf, robot=robot)
    out = []
    for k in range(n):
        r = sim.episode((1.0 + k, 1.0), 0.5 * k, np.random.default_rng([seed, k]), learn=True)
        clear = world.clearance(r.path[:, 0], r.path[:, 1]) - robot.radius
        out.append((r.steps, r.reflexes, float(clear.min()), r.path.tobytes(), r.believed.copy()))
    return sim, out


def _mode(robot, mode):
    return dataclasses.replace(
        robot, localisation=dataclasses.replace(robot.localisation, mode=mode)
    )


def test_a_noisy_forward_sensor_stops_the_body_early_enough_and_is_seeded():
    from rbfnav.sim import stop_margin

    tb3 = load_robot("turtlebot3-burger")
    # 3 sigma of the LDS-01 at the 0.1 m stopping distance and of a full step's translation
    # noise (10 % of 0.022 m, and 1 cm per radian of a step's 0.284 rad), a step for a lost reading
    slip = math.hypot(0.1 * 0.022, 0.01 * 0.284)
    assert stop_margin(tb3, 0.1) == pytest.approx(3 * (0.015 + slip) + 0.022)
    assert stop_margin(tb3.scaled(0.0), 0.1) == 0.0
    for noise in (1.0, 2.0):
        _, runs = _noisy(noise)
        assert all(run[2] > 0.01 for run in runs)  # never within a centimetre
        again = _noisy(noise)[1]  # the same seed, the same bits
        assert [a[:4] for a in again] == [b[:4] for b in runs]
        assert all(np.array_equal(a[4], b[4]) for a, b in zip(again, runs, strict=True))
    assert [a[:4] for a in _noisy(0.0)[1]] != [b[:4] for b in _noisy(1.0)[1]]  # noise is drawn


def _errors(runs):
    """Each episode's distance from believed to true position, step by step."""
    return [np.hypot(*(run[4] - np.frombuffer(run[3]).reshape(-1, 2)).T) for run in runs]


def test_without_noise_every_localisation_believes_the_true_pose():
    runs = {m: _noisy(0.0, mode=m)[1] for m in ("perfect", "odometry", "localised")}
    for m in ("odometry", "localised"):
        assert [a[:4] for a in runs[m]] == [b[:4] for b in runs["perfect"]]
        assert max(e.max() for e in _errors(runs[m])) == 0.0


def test_each_localisation_mode_believes_as_it_should_under_noise():
    tb3 = load_robot("turtlebot3-burger")
    perfect = _errors(_noisy(1.0, mode="perfect")[1])
    assert max(e.max() for e in perfect) == 0.0  # noisy motion, the true pose believed
    # localised: a bounded error about the truth, sigma_xy in x and y (mean radial 1.25 sigma)
    localised = np.concatenate(_errors(_noisy(1.0, mode="localised")[1]))
    s = tb3.localisation.sigma_xy
    assert 0.8 * s < localised.mean() < 1.8 * s and localised.max() < 6 * s
    # odometry: dead reckoning that drifts, further the longer it drives
    odometry = _errors(_noisy(1.0, mode="odometry")[1])
    longest = max(odometry, key=len)
    quarter = len(longest) // 4
    assert longest[-quarter:].mean() > 2 * longest[:quarter].mean() > 0.0
    again = _errors(_noisy(1.0, mode="odometry")[1])  # drawn from the seed: the same bits
    assert all(np.array_equal(a, b) for a, b in zip(again, odometry, strict=True))


def _ring(robot, x, y, psi, error, record=True, phantom=None):
    """A drive's ring reading at believed pose (x, y, psi) with the body's pose error ``error``
    (and a remembered point at ``phantom``): the free ways and the obstacle memory's cells."""
    from rbfnav.core import sensors

    world = load_map("paper-fig3")
    c = Config(candidate_filter="ring", dyna="sweep", ring_range=1.5)
    sim = Simulation(world, c, TDLearner(world, c, seed=0).prbf, remember=True, robot=robot)
    sim.kit.body.error[:] = error
    if phantom is not None:
        sensors.remember_point(sim.memory, *phantom)
    out = np.zeros(c.n_candidates, dtype=np.uint8)
    rng = np.random.default_rng(1)
    sensors.ring_scan(x, y, psi, sim.kit, out, record, c.ring_margin, rng)
    return out, np.argwhere(sim.memory.evidence)


def test_a_drives_ring_reads_from_its_true_body_and_maps_what_it_hits_where_it_believes():
    exact = load_robot("turtlebot3-burger").scaled(0.0)
    x, y, ex, ey = 4.2, 5.0, 0.25, -0.2  # 0.3 m west of the block; the belief errs by 0.32 m
    truth, cells = _ring(exact, x, y, 0.0, (0.0, 0.0, 0.0))
    believed, shifted = _ring(exact, x + ex, y + ey, 0.0, (ex, ey, 0.0))
    assert np.array_equal(believed, truth) and 0 < truth.sum() < truth.size
    h = Config().memory_cell  # the hits are put where the belief places them: shifted by the error
    assert len(shifted) == len(cells)
    assert abs(np.mean(shifted[:, 1] - cells[:, 1]) * h - ex) < h
    assert abs(np.mean(shifted[:, 0] - cells[:, 0]) * h - ey) < h
    # a heading error turns the sensors on the true body: the free ways turn with it
    turned, _ = _ring(exact, x, y, 0.5, (0.0, 0.0, 0.5))
    assert (turned == truth).mean() > 0.9
    noisy = _ring(load_robot("turtlebot3-burger").scaled(3.0), x, y, 0.0, (0.0, 0.0, 0.0))[1]
    assert not np.array_equal(noisy, cells)  # the ring reads with the profile's noise


def test_a_ring_clears_a_remembered_point_in_free_space_only_when_its_memory_can_err():
    x, y, phantom = 4.2, 5.0, (3.7, 5.0)  # half a metre behind the robot, in free space
    tb3 = load_robot("turtlebot3-burger")
    h = Config().memory_cell
    cell = [int((phantom[1] - 0.0) / h), int((phantom[0] - 0.0) / h)]

    def kept(robot):
        return cell in _ring(robot, x, y, 0.0, (0, 0, 0), True, phantom)[1].tolist()

    assert kept(tb3.scaled(0.0)) and not kept(tb3)  # exact, or a belief that errs
    # the true pose with noisy readings (a short one puts a point in free space): it clears
    assert not kept(_mode(tb3, "perfect"))
    # the true pose, exact readings and a noisy motion: nothing it remembers can be wrong
    exact = dataclasses.replace(
        _mode(tb3, "perfect"),
        sensing=dataclasses.replace(tb3.sensing, sigma=0.0, sigma_fraction=0.0, dropout=0.0),
    )
    assert kept(exact)


def _pass_a_corner(robot):
    """A drive commanded due east along a block's top edge, its body 5 mm above it; the least
    clearance of its true body, and the reflexes it made."""
    from rbfnav import Rectangle, World

    world = World((0.0, 0.0, 6.0, 6.0), (5.5, 5.5), 0.3, [Rectangle((2.5, 0.0), (3.0, 2.0))])
    prbf = TDLearner(world, Config(), seed=0).prbf.copy()
    sim = Simulation(world, Config(), prbf, robot=robot)
    y = 2.0 + robot.radius + 0.005
    sim.begin((1.0, y), 0.0)
    rng = np.random.default_rng(3)
    for _ in range(12):
        sim.drive(0.0, rng)
    path = sim._track[: sim.steps + 1, :2]
    return float((world.clearance(path[:, 0], path[:, 1]) - robot.radius).min()), sim.counters[1]


def test_a_drives_padding_stops_it_before_it_passes_an_obstacle_within_the_padding():
    exact = load_robot("turtlebot3-burger").scaled(0.0)
    assert exact.padding == 0.01  # Nav2's default footprint padding
    bare, reflexes = _pass_a_corner(dataclasses.replace(exact, padding=0.0))
    assert reflexes == 0 and 0.0 < bare < 0.006  # it slides past the corner, 5 mm off it
    padded, reflexes = _pass_a_corner(exact)
    assert reflexes >= 1 and padded >= 0.01  # its grown body stops it; the reflex turns it away
