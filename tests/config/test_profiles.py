"""Robot profiles: the shipped ones as their sources give them, and every bad figure refused in one line."""

import math

import pytest

from rbfnav.config.profiles import load_robot, robot_names
from rbfnav.errors import ConfigError


def test_the_shipped_profiles_load_and_the_point_robot_adds_nothing():
    assert robot_names() == ["point", "turtlebot3-burger", "unicycle"]
    point = load_robot("point")
    assert point.is_point and point.radius is None and point.localisation.mode == "perfect"
    assert point.sensing.sigma == 0 and point.motion_noise.alphas == (0, 0, 0, 0)
    for name in ("unicycle", "turtlebot3-burger"):
        p = load_robot(name)
        assert not p.is_point and p.kinematics.model == "differential" and p.noise == 1.0


def test_the_turtlebot3_burger_has_robotis_figures_and_a_realistic_default():
    tb3 = load_robot("turtlebot3-burger")
    k, s = tb3.kinematics, tb3.sensing
    assert (k.max_speed, k.max_turn_rate) == (0.22, 2.84)  # ROBOTIS e-Manual
    assert (s.range, s.min_range, s.beams, s.sigma, s.sigma_fraction) == (
        3.5,
        0.12,
        360,
        0.015,
        0.05,
    )
    assert math.isclose(
        tb3.radius, math.hypot(0.138, 0.178) / 2, abs_tol=5e-4
    )  # the footprint's disc
    assert tb3.localisation.mode == "localised" and tb3.noise == 1.0


def test_a_profile_scales_its_noise_and_refuses_a_negative_scale():
    tb3 = load_robot("turtlebot3-burger")
    assert tb3.scaled(2.0).noise == 2.0 and tb3.scaled(0.0).kinematics == tb3.kinematics
    with pytest.raises(ConfigError, match="noise"):
        tb3.scaled(-1.0)


def _write(tmp_path, text):
    path = tmp_path / "bot.yaml"
    path.write_text(text)
    return path


GOOD = """radius: 0.1
padding: 0.01
kinematics: {model: differential, dt: 0.1, max_speed: 0.2, max_turn_rate: 3, max_accel: 1, max_turn_accel: 5}
sensing: {range: 2.0, beams: 36, sigma: 0.01}
localisation: {mode: odometry}
"""


def test_a_users_profile_file_is_read_under_its_own_name(tmp_path):
    p = load_robot(_write(tmp_path, GOOD))
    assert p.name == "bot" and p.localisation.mode == "odometry" and p.kinematics.max_speed == 0.2


@pytest.mark.parametrize(
    "change, field",
    [
        (("max_speed: 0.2", "max_speed: 0"), "kinematics.max_speed"),
        (("max_speed: 0.2", "max_speed: -1"), "kinematics.max_speed"),
        (("sigma: 0.01", "sigma: -0.01"), "sensing.sigma"),
        (("sigma: 0.01", "sigma: .nan"), "sensing.sigma"),
        (("max_accel: 1", "max_accel: .inf"), "kinematics.max_accel"),
        (("dt: 0.1", "dt: 20.0"), "kinematics.dt"),
        (("mode: odometry", "mode: gps"), "localisation.mode"),
        (("beams: 36", "beams: 3.5"), "sensing.beams"),
        (("sigma: 0.01", "sigma: 0.01, colour: red"), "sensing.colour"),
        (("radius: 0.1", "radius: 0"), "radius"),
        (("radius: 0.1", "wheels: 2"), "wheels"),
        (("padding: 0.01", "padding: -0.01"), "padding"),
        (("padding: 0.01", "padding: .inf"), "padding"),
        (("model: differential, dt: 0.1", "model: point, dt: 0.1"), "padding"),
    ],
)
def test_a_bad_figure_is_one_line_naming_the_file_and_the_field(tmp_path, change, field):
    path = _write(tmp_path, GOOD.replace(*change))
    with pytest.raises(ConfigError) as err:
        load_robot(path)
    assert err.value.field == field and err.value.source == str(path)
    assert "\n" not in str(err.value)


def test_an_unknown_profile_lists_the_shipped_ones_and_a_missing_file_is_named(tmp_path):
    with pytest.raises(ConfigError, match=r"unknown robot profile 'roomba'.*turtlebot3-burger"):
        load_robot("roomba")
    with pytest.raises(ConfigError, match="no such robot profile file"):
        load_robot(tmp_path / "none.yaml")
    with pytest.raises(ConfigError, match="a mapping"):
        load_robot(_write(tmp_path, "- 1\n- 2\n"))
