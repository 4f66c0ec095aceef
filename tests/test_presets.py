"""The fast preset on maps the project does not ship: made fresh by the tests, in both formats."""

import numpy as np
import pytest

from rbfnav import load_map
from rbfnav.config import load_preset
from rbfnav.evaluation import eval_starts, evaluate
from rbfnav.experiments.protocol import Criterion, run_to_criterion
from tests import fresh_maps

#: The targets of the fast preset (issue: learn faster than the paper).
TARGET = Criterion(success_rate=0.98, path_ratio_median=1.12, max_episodes=30)


@pytest.mark.parametrize("layout", [0, 1])
@pytest.mark.parametrize("make", fresh_maps.MAKERS, ids=lambda f: f.__name__)
def test_fast_preset_meets_the_targets_on_a_fresh_map(tmp_path, make, layout):
    world = load_map(make(tmp_path, seed=layout))
    config = load_preset("fast")
    run = run_to_criterion(world, config, seed=7, criterion=TARGET)
    assert run.reached and run.episodes_to_criterion <= 30, run.curve
    # a full evaluation of where it stopped, with the paths
    ev = evaluate(
        world, run.learner.prbf, config, starts=eval_starts(world, config, 100, TARGET.eval_seed)
    )
    assert ev.success_rate >= 0.98 and ev.path_ratio_median <= 1.12
    # clear paths: once 0.5 m from its start, the body keeps at least 5 cm from every obstacle
    for p in ev.paths:
        away = np.hypot(p[:, 0] - p[0, 0], p[:, 1] - p[0, 1]) > 0.5
        if away.any():
            assert world.clearance(p[away, 0], p[away, 1]).min() - config.robot_radius > 0.05
