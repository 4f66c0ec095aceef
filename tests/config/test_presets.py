"""The fast presets on maps the project does not ship: made fresh by the tests, in both formats."""

import numpy as np
import pytest

from rbfnav import TDLearner, load_map
from rbfnav.config import load_preset
from rbfnav.experiments.protocol import (
    Criterion,
    full_evaluation,
    learner_evaluation,
    run_to_criterion,
)
from rbfnav.maps import generate as fresh_maps

#: The targets of the fast preset (issue: learn faster than the paper): criterion v2 with stricter
#: success and median thresholds, at most 30 episodes.
TARGET = Criterion(success_rate=0.98, path_ratio_median=1.12, max_episodes=30)


@pytest.mark.parametrize("layout", [0, 1])
@pytest.mark.parametrize("make", fresh_maps.MAKERS, ids=lambda f: f.__name__)
def test_fast_preset_meets_the_targets_on_a_fresh_map(tmp_path, make, layout):
    world = load_map(make(tmp_path, seed=layout))
    config = load_preset("fast")
    run = run_to_criterion(world, config, seed=7, criterion=TARGET)
    assert run.reached and run.episodes_to_criterion <= 30, run.curve
    # a full evaluation of where it stopped, with the paths
    ev = full_evaluation(world, run.learner.prbf, config, TARGET, keep_paths=True)
    assert TARGET.judge(ev).met
    # clear paths: once 0.5 m from its start, the body never touches an obstacle, and keeps at
    # least 5 cm from every obstacle on 95% of the paths (the stall rule drops the ring's 10 cm
    # margin where the robot cannot get on with it, e.g. in a passage 2 diameters wide)
    gaps = []
    for p in ev.paths:
        away = np.hypot(p[:, 0] - p[0, 0], p[:, 1] - p[0, 1]) > 0.5
        if away.any():
            gaps.append(world.clearance(p[away, 0], p[away, 1]).min() - config.robot_radius)
    assert min(gaps) > 0.0 and np.mean(np.array(gaps) > 0.05) >= 0.95, sorted(gaps)[:5]


@pytest.mark.parametrize("layout", [0, 1])
def test_no_trap_at_a_too_narrow_slit_in_front_of_a_wider_door(tmp_path, layout):
    """The trap of the issue on real maps, generated: a slit narrower than the body on the straight
    way, a door 2 to 3 diameters wide beside it. After 10 training episodes the greedy policy
    reaches the target from at least 99 of the 100 blocked starts."""
    world = load_map(fresh_maps.door_trap_yaml(tmp_path, seed=layout))
    config = load_preset("fast")
    learner = TDLearner(world, config, seed=0)
    learner.learn(10)
    ev = full_evaluation(world, learner.prbf, config, Criterion(), clearance=False)
    assert ev.success_rate >= 0.99
    # without the graded margin and the stall rule the same robot is trapped (the finding)
    old = config.replace(plan_margin="cut", stall_window=0)
    learner = TDLearner(world, old, seed=0)
    learner.learn(10)
    assert (
        full_evaluation(world, learner.prbf, old, Criterion(), clearance=False).success_rate < 0.5
    )


@pytest.mark.parametrize("name", ["depot", "tb3-world"])
def test_fast_preset_learns_the_real_maps_of_other_projects(name):
    """The Nav2 depot and the TurtleBot3 world (builtin/SOURCES.md): criterion v2 met within 5
    episodes, evaluated after every episode (the TurtleBot3 arena's pillars are met before
    learning: its blocked starts are blocked by a pillar the ring sees at once)."""
    world = load_map(name)
    crit = Criterion(eval_every=1, max_episodes=5)
    run = run_to_criterion(world, load_preset("fast"), seed=0, criterion=crit)
    assert run.reached and run.episodes_to_criterion <= 5, run.curve


@pytest.mark.slow
@pytest.mark.parametrize("preset", ["fast", "fast-online"])
@pytest.mark.parametrize("name", ["depot", "tb3-world"])
def test_rbfnav_train_with_the_preset_meets_criterion_v2_on_the_real_maps(tmp_path, name, preset):
    """The command a user types: `rbfnav train MAP --preset fast` (or `fast-online`) on the real
    maps of other projects (builtin/SOURCES.md), 5 episodes; its model.npz meets criterion v2
    (`fast-online`'s judged with the obstacle memory the file keeps)."""
    from rbfnav import load_model
    from rbfnav.cli import main

    out = tmp_path / "run"
    argv = ["train", name, "--preset", preset, "--episodes", "5", "--seed", "1", "--out", str(out)]
    assert main([*argv, "--quiet"]) == 0
    model = load_model(out / "model.npz")
    assert (model.memory is not None) == (preset == "fast-online")
    crit = Criterion()
    ev = full_evaluation(
        model.world, model.prbf, model.config, crit, clearance=False, memory=model.memory
    )
    assert crit.judge(ev).met, (ev.success_rate, ev.path_ratio_median, ev.path_ratio_p90)


@pytest.mark.parametrize(
    "make", [fresh_maps.rooms_yaml, fresh_maps.narrow_passage_yaml], ids=lambda f: f.__name__
)
@pytest.mark.slow
def test_fast_online_meets_the_episodes_target_where_the_frozen_preset_does_not(tmp_path, make):
    """Two fresh maps where `fast`, judged frozen, needs a median of 5 episodes over 20 seeds
    (docs/beyond/targets): `fast-online`, judged with its planner on, meets criterion v2 within
    3 episodes (evaluated after every one), with success 1.00 after 10 in all."""
    world = load_map(make(tmp_path, seed=0))
    config = load_preset("fast-online")
    crit = Criterion(eval_every=1, max_episodes=3)
    run = run_to_criterion(world, config, seed=3, criterion=crit)
    assert run.reached and run.episodes_to_criterion <= 3, run.curve
    run.learner.learn(10 - run.learner.episodes_done)
    assert learner_evaluation(run.learner, Criterion(), clearance=False).success_rate == 1.0
    frozen = run_to_criterion(world, load_preset("fast"), seed=3, criterion=crit)
    assert not frozen.reached, frozen.curve  # the same seed judged frozen: 5 episodes
