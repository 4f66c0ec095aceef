"""The generated large worlds: what they promise of their obstacles, start and target."""

import math

import numpy as np
import pytest

from rbfnav import load_map
from rbfnav.maps import generate
from rbfnav.maps.starts import FreeSpace


def test_a_circles_world_has_its_density_and_keeps_start_and_target_clear(tmp_path):
    world = load_map(generate.circles_yaml(tmp_path, 40.0, seed=1))
    assert world.bounds == (0.0, 0.0, 40.0, 40.0) and world.target == (20.0, 20.0)
    n = len(world.circles)
    assert 0.6 * 16 <= n <= 16  # 1 per 100 m², less those near the start or target or edge
    for px, py in ((4.0, 4.0), world.target):
        gap = np.hypot(world.circles[:, 0] - px, world.circles[:, 1] - py) - world.circles[:, 2]
        assert gap.min() > 2.0
    again = load_map(generate.circles_yaml(tmp_path, 40.0, seed=1))
    assert np.array_equal(again.circles, world.circles)  # the seed decides the layout


@pytest.mark.slow
def test_a_corridors_map_is_a_ros_map_whose_target_is_reachable(tmp_path):
    world = load_map(generate.corridors_ros(tmp_path, pixels=240, seed=0, resolution=0.1))
    xmin, ymin, xmax, ymax = world.bounds
    assert math.isclose(xmax - xmin, 24.0) and math.isclose(ymax - ymin, 24.0)
    assert world.grid is not None and 0.02 < world.grid.occupied.mean() < 0.3  # thin walls
    free = FreeSpace(world, 0.1)
    assert free.mask.mean() > 0.3  # most of the free space reaches the target
