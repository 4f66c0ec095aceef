"""Robot profiles: what body, drive, sensor, motion noise and pose estimate a robot has, as data.

A profile is a YAML file, shipped in ``src/rbfnav/config/robots/`` (``point``, ``unicycle``,
``turtlebot3-burger``) or the user's own, read by :func:`load_robot`. ``point`` is the paper's
robot and adds nothing to the :class:`~rbfnav.config.Config`: its body, speed and sensor are the
Config's. The others describe a differential drive: a time step, limits on speed, turn rate and
both accelerations; a range sensor whose readings have Gaussian noise (a sigma that is the larger
of an absolute one and a fraction of the range) and dropouts (read as the maximum range); the
odometry motion model of Thrun et al. (Probabilistic Robotics, ch. 5.4, noise parameters
alpha1 to alpha4); and what the learner believes its pose to be (``perfect``, ``odometry``: dead
reckoning, or ``localised``: a bounded error redrawn with correlation over time).

Every figure is checked as the profile is read: a bad one is a one-line
:class:`~rbfnav.errors.ConfigError` naming the file and the field.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields, replace
from pathlib import Path
from typing import Any

from ..errors import ConfigError
from .yamlfile import read_yaml

#: The folder of the shipped profiles.
ROBOTS_DIR = Path(__file__).with_name("robots")
KINEMATIC_MODELS = ("point", "differential")
TURNING = ("in-place", "while-driving")
LOCALISATION_MODES = ("perfect", "odometry", "localised")


@dataclass(frozen=True)
class Kinematics:
    """How the body follows a commanded heading."""

    model: str = "point"
    """'point' (the paper's: any heading within one step, at the Config's constant speed) or
    'differential' (speed and turn rate within their limits and accelerations)."""
    dt: float = 0.1
    """Seconds per simulation step."""
    max_speed: float = 0.0
    """Largest forward speed (m/s)."""
    max_turn_rate: float = 0.0
    """Largest turn rate (rad/s)."""
    max_accel: float = math.inf
    """Largest change of speed (m/s^2)."""
    max_turn_accel: float = math.inf
    """Largest change of turn rate (rad/s^2)."""
    turning: str = "in-place"
    """'in-place': stop and turn on the spot while the heading error exceeds
    ``turn_in_place_above``, then drive while turning; 'while-driving': always both."""
    turn_in_place_above: float = 0.5
    """Heading error (rad) above which an 'in-place' drive turns without moving."""


@dataclass(frozen=True)
class Sensing:
    """The range sensor's readings (the collision test and the judge use the true geometry)."""

    range: float = 0.0
    """Largest range (m); a reading beyond it, or a dropout, reads as this."""
    min_range: float = 0.0
    """Smallest range (m) the sensor reports: checked and recorded as the sensor's figure, not
    simulated (a reading below it reads as the true distance with the noise)."""
    beams: int = 0
    """Beams per turn: checked and recorded, not simulated (the ring has one ray per candidate,
    ``Config.n_candidates``, and the forward sensor one)."""
    sigma: float = 0.0
    """Gaussian noise of a reading (m), at any range."""
    sigma_fraction: float = 0.0
    """Gaussian noise as a fraction of the range: a reading's sigma is the larger of this times
    the range and ``sigma``."""
    dropout: float = 0.0
    """Chance that a reading is lost (read as ``range``)."""


@dataclass(frozen=True)
class MotionNoise:
    """The odometry motion model's noise (Thrun et al., ch. 5.4): rotation from rotation,
    rotation from translation, translation from translation, translation from rotation."""

    alphas: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)
    """alpha1 to alpha4."""


@dataclass(frozen=True)
class Localisation:
    """What the learner believes its pose to be: V is read and learned there."""

    mode: str = "perfect"
    """'perfect' (the true pose), 'odometry' (dead reckoning, which drifts without bound) or
    'localised' (a bounded error about the truth, as an AMCL estimate)."""
    sigma_xy: float = 0.0
    """'localised': the error's standard deviation in x and in y (m)."""
    sigma_theta: float = 0.0
    """'localised': the error's standard deviation in heading (rad)."""
    correlation: float = 1.0
    """'localised': the time (s) over which the error is redrawn (an AR(1) process)."""


@dataclass(frozen=True)
class RobotProfile:
    """A robot: its body, drive, sensor, motion noise and pose estimate."""

    name: str
    """The profile's name (a shipped file's stem, or the user's file's)."""
    description: str = ""
    """One line on what the robot is."""
    radius: float | None = None
    """Body radius (m); None: the Config's ``robot_radius`` (the point robot)."""
    kinematics: Kinematics = field(default_factory=Kinematics)
    sensing: Sensing = field(default_factory=Sensing)
    motion_noise: MotionNoise = field(default_factory=MotionNoise)
    localisation: Localisation = field(default_factory=Localisation)
    padding: float = 0.0
    """Metres a drive's forward sensor grows its body by (a footprint padding, as Nav2's
    costmaps pad a footprint, by 0.01 m by default): it stops the body before the grown body
    would touch an obstacle, so a way that a lost ring reading shows free, or one that passes an
    obstacle's corner, cannot bring the body within this of it. Where a move truly ends, and
    every metric, is the true body's. Not scaled by ``noise``."""
    noise: float = 1.0
    """Scale of every noise (sensing, motion, localisation): 0 is a noiseless robot of the same
    drive, 1 the profile's own."""

    @property
    def is_point(self) -> bool:
        """Whether this is the paper's robot, which runs today's episodes bit for bit."""
        return self.kinematics.model == "point"

    def scaled(self, noise: float) -> RobotProfile:
        """The same robot with every noise times ``noise`` (0.5, 1, 2 for the robustness study)."""
        _at_least(noise, 0.0, self.name, "noise")
        return replace(self, noise=noise)


def robot_names() -> list[str]:
    """The names of the shipped profiles."""
    return sorted(p.stem for p in ROBOTS_DIR.glob("*.yaml"))


def load_robot(spec: str | Path) -> RobotProfile:
    """A profile by the name of a shipped one (``turtlebot3-burger``) or a path to a YAML file."""
    text = str(spec)
    path = Path(text)
    if not (text.endswith((".yaml", ".yml")) or path.is_file()):
        if text not in robot_names():
            raise ConfigError(
                f"unknown robot profile {text!r} (shipped: {', '.join(robot_names())}; or a "
                "FILE.yaml)",
                field="robot",
            )
        path = ROBOTS_DIR / f"{text}.yaml"
    data = read_yaml(path) if path.is_file() else _missing(path)
    return robot_from_mapping(data, name=path.stem, source=str(path))


def _missing(path: Path) -> Any:
    raise ConfigError("no such robot profile file", source=str(path))


_SECTIONS = {
    "kinematics": Kinematics,
    "sensing": Sensing,
    "motion_noise": MotionNoise,
    "localisation": Localisation,
}


def robot_from_mapping(data: Any, *, name: str, source: str) -> RobotProfile:
    """A profile from a YAML file's data; ConfigError naming ``source`` and the field at fault."""
    if not isinstance(data, dict):
        raise ConfigError("a robot profile is a mapping", source=source)
    known = {f.name for f in fields(RobotProfile)} - {"name"}
    for key in data:
        if key not in known:
            raise ConfigError(
                f"unknown field (known: {', '.join(sorted(known))})", source=source, field=str(key)
            )
    parts: dict[str, Any] = {}
    for key, kind in _SECTIONS.items():
        parts[key] = _section(data.get(key) or {}, kind, source, key)
    profile = RobotProfile(
        name=name,
        description=str(data.get("description", "")),
        radius=_number(data["radius"], source, "radius")
        if data.get("radius") is not None
        else None,
        padding=_number(data.get("padding", 0.0), source, "padding"),
        noise=_number(data.get("noise", 1.0), source, "noise"),
        **parts,
    )
    check_robot(profile, source)
    return profile


def _section(data: Any, kind: type, source: str, key: str) -> Any:
    """One section of a profile (``kinematics``, ...) as its dataclass."""
    if not isinstance(data, dict):
        raise ConfigError("a mapping of fields", source=source, field=key)
    names = {f.name: f for f in fields(kind)}
    values: dict[str, Any] = {}
    for k, v in data.items():
        if k not in names:
            raise ConfigError(
                f"unknown field (known: {', '.join(names)})", source=source, field=f"{key}.{k}"
            )
        default = getattr(kind(), k)
        where = f"{key}.{k}"
        if isinstance(default, str):
            values[k] = str(v)
        elif isinstance(default, tuple):
            if not isinstance(v, list | tuple) or len(v) != len(default):
                raise ConfigError(f"a list of {len(default)} numbers", source=source, field=where)
            values[k] = tuple(_number(x, source, where) for x in v)
        elif isinstance(default, int) and not isinstance(default, bool):
            if isinstance(v, bool) or not isinstance(v, int):
                raise ConfigError(f"a whole number, not {v!r}", source=source, field=where)
            values[k] = v
        else:
            values[k] = _number(v, source, where)
    return kind(**values)


def _number(v: Any, source: str, where: str) -> float:
    if isinstance(v, bool) or not isinstance(v, int | float):
        raise ConfigError(f"a number, not {v!r}", source=source, field=where)
    return float(v)


def _at_least(v: float, low: float, source: str, where: str) -> None:
    """Refuse a non-finite value, or one below ``low``."""
    if not math.isfinite(v):
        raise ConfigError(f"must be finite, not {v}", source=source, field=where)
    if v < low:
        raise ConfigError(f"must be >= {low:g}, not {v:g}", source=source, field=where)


def check_robot(p: RobotProfile, source: str = "robot profile") -> None:
    """Refuse a profile that cannot be simulated: a negative or non-finite noise or limit, a zero
    top speed, a step that carries the body past its sensor's reach, an unknown mode."""
    k, s, m, loc = p.kinematics, p.sensing, p.motion_noise, p.localisation
    _choice(k.model, KINEMATIC_MODELS, source, "kinematics.model")
    _choice(k.turning, TURNING, source, "kinematics.turning")
    _choice(loc.mode, LOCALISATION_MODES, source, "localisation.mode")
    _at_least(p.noise, 0.0, source, "noise")
    _at_least(p.padding, 0.0, source, "padding")
    if p.radius is not None and not (math.isfinite(p.radius) and p.radius > 0):
        raise ConfigError(
            f"must be > 0 and finite, not {p.radius:g}", source=source, field="radius"
        )
    for name in ("sigma_xy", "sigma_theta"):
        _at_least(getattr(loc, name), 0.0, source, f"localisation.{name}")
    if not (math.isfinite(loc.correlation) and loc.correlation > 0):
        raise ConfigError("must be > 0 seconds", source=source, field="localisation.correlation")
    for i, a in enumerate(m.alphas):
        _at_least(a, 0.0, source, f"motion_noise.alphas[{i}]")
    if k.model == "point":
        if p.padding:
            raise ConfigError(
                "the point robot's body is the Config's: no padding", source=source, field="padding"
            )
        return
    if p.radius is None:
        raise ConfigError(
            "a differential drive needs its body radius", source=source, field="radius"
        )
    for name in ("dt", "max_speed", "max_turn_rate", "max_accel", "max_turn_accel"):
        value = getattr(k, name)
        _at_least(value, 0.0, source, f"kinematics.{name}")
        if value == 0.0:
            raise ConfigError("must be > 0", source=source, field=f"kinematics.{name}")
    _at_least(k.turn_in_place_above, 0.0, source, "kinematics.turn_in_place_above")
    for name in ("range", "min_range", "sigma", "sigma_fraction", "dropout"):
        _at_least(getattr(s, name), 0.0, source, f"sensing.{name}")
    if s.range <= 0:
        raise ConfigError("must be > 0", source=source, field="sensing.range")
    if s.min_range >= s.range:
        raise ConfigError("must be below sensing.range", source=source, field="sensing.min_range")
    if s.beams < 1:
        raise ConfigError("must be >= 1", source=source, field="sensing.beams")
    if s.dropout >= 1.0:
        raise ConfigError("must be below 1", source=source, field="sensing.dropout")
    reach = k.max_speed * k.dt
    if reach >= s.range:
        raise ConfigError(
            f"one step at the top speed ({reach:g} m) carries the body past its sensor's range "
            f"({s.range:g} m): a smaller dt",
            source=source,
            field="kinematics.dt",
        )


def _choice(value: str, allowed: tuple[str, ...], source: str, where: str) -> None:
    if value not in allowed:
        raise ConfigError(
            f"{value!r} is not one of {', '.join(allowed)}", source=source, field=where
        )
