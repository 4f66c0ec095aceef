"""The project's own map format (YAML): a size, a target and a list of obstacles.

    name: office                 # optional
    size: [12.0, 8.0]            # required: width, height in metres; the world is [0,w] x [0,h]
    target: [10.5, 6.5]          # required
    target_radius: 0.3           # optional, default 0.3
    obstacles:                   # optional
      - {type: rectangle, min: [4.5, 2.0], max: [5.5, 8.0]}
      - {type: circle, center: [2.0, 3.0], radius: 0.5}
      - {type: polygon, points: [[1.0, 1.0], [2.5, 1.0], [1.8, 2.4]]}

Unknown keys are errors.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import shapely
import yaml

from ..errors import MapError
from .world import Circle, Obstacle, Polygon, Rectangle, World

_TOP_KEYS = {"name", "size", "target", "target_radius", "obstacles"}
_OBSTACLE_KEYS = {
    "rectangle": {"type", "min", "max"},
    "circle": {"type", "center", "radius"},
    "polygon": {"type", "points"},
}
#: Most vertices the loader accepts in one polygon, and most obstacles in one map.
MAX_POLYGON_POINTS = 100_000
MAX_OBSTACLES = 100_000


#: PyYAML's safe loader in C (libyaml, in PyYAML's wheels) where it is there: a map of 10,000
#: obstacles parses in under a second instead of 8.5 s; the same data, and the pure-Python
#: loader where PyYAML was built without libyaml.
SAFE_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


def parse_yaml_text(path: Path) -> Any:
    """Read and parse a YAML file, turning every failure into a :class:`MapError`."""
    try:
        text = Path(path).read_text()
    except (OSError, UnicodeDecodeError) as exc:
        raise MapError(
            f"cannot read: {getattr(exc, 'strerror', None) or exc}", source=str(path)
        ) from None
    try:
        return yaml.load(text, Loader=SAFE_LOADER)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" (line {mark.line + 1}, column {mark.column + 1})" if mark else ""
        problem = getattr(exc, "problem", None) or "syntax error"
        raise MapError(f"malformed YAML: {problem}{where}", source=str(path)) from None


def number(value: Any, source: str, field: str, *, positive: bool = False) -> float:
    """A finite number (bools refused), optionally > 0."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        hint = ""
        if isinstance(value, str):
            try:
                float(value)
                hint = " (YAML reads numbers like 1e9 as text: write 1.0e+9)"
            except ValueError:
                pass
        raise MapError(f"expected a number, got {value!r}{hint}", source=source, field=field)
    value = float(value)
    if not math.isfinite(value):
        raise MapError(f"must be finite, got {value}", source=source, field=field)
    if positive and value <= 0:
        raise MapError(f"must be > 0, got {value:g}", source=source, field=field)
    return value


def point(value: Any, source: str, field: str) -> tuple[float, float]:
    """A pair of finite numbers."""
    if not isinstance(value, list | tuple) or len(value) != 2:
        raise MapError(f"expected [x, y], got {value!r}", source=source, field=field)
    return number(value[0], source, field), number(value[1], source, field)


def _obstacle(raw: Any, source: str, k: int) -> Obstacle:
    field = f"obstacles[{k}]"
    if not isinstance(raw, dict):
        raise MapError(f"expected a mapping, got {raw!r}", source=source, field=field)
    kind = raw.get("type")
    if kind not in _OBSTACLE_KEYS:
        raise MapError(
            f"type must be one of {', '.join(_OBSTACLE_KEYS)}, got {kind!r}",
            source=source,
            field=field,
        )
    keys = set(map(str, raw))
    unknown, missing = keys - _OBSTACLE_KEYS[kind], _OBSTACLE_KEYS[kind] - keys
    if unknown:
        raise MapError(
            f"unknown key(s) for a {kind}: {', '.join(sorted(unknown))}", source=source, field=field
        )
    if missing:
        raise MapError(
            f"missing key(s) for a {kind}: {', '.join(sorted(missing))}", source=source, field=field
        )
    if kind == "rectangle":
        lo, hi = (
            point(raw["min"], source, f"{field}.min"),
            point(raw["max"], source, f"{field}.max"),
        )
        if not (hi[0] > lo[0] and hi[1] > lo[1]):
            raise MapError(
                f"max {hi} must exceed min {lo} on both axes", source=source, field=field
            )
        return Rectangle(lo, hi)
    if kind == "circle":
        c = point(raw["center"], source, f"{field}.center")
        return Circle(c, number(raw["radius"], source, f"{field}.radius", positive=True))
    pts = raw["points"]
    if not isinstance(pts, list) or len(pts) < 3:
        raise MapError("a polygon needs a list of at least 3 points", source=source, field=field)
    if len(pts) > MAX_POLYGON_POINTS:
        raise MapError(
            f"too many points ({len(pts)} > {MAX_POLYGON_POINTS})", source=source, field=field
        )
    pts = tuple(point(p, source, f"{field}.points[{i}]") for i, p in enumerate(pts))
    if len(pts) > 3 and pts[0] == pts[-1]:
        pts = pts[:-1]  # an explicitly closed ring
    ring = shapely.LinearRing(pts)
    poly = shapely.Polygon(pts)
    if poly.convex_hull.area <= 1e-12:
        raise MapError("degenerate polygon (its points are collinear)", source=source, field=field)
    if not ring.is_simple:
        raise MapError("self-intersecting polygon", source=source, field=field)
    if poly.area <= 1e-12:
        raise MapError("degenerate polygon (zero area)", source=source, field=field)
    return Polygon(pts)


def world_from_data(data: Any, source: str, target: tuple[float, float] | None = None) -> World:
    """Build a world from parsed YAML in the project's format."""
    if not isinstance(data, dict):
        raise MapError("expected a mapping with keys size, target, obstacles", source=source)
    unknown = set(map(str, data)) - _TOP_KEYS
    if unknown:
        raise MapError(f"unknown key(s): {', '.join(sorted(unknown))}", source=source)
    if "size" not in data:
        raise MapError("missing required key", source=source, field="size")
    size = data["size"]
    if not isinstance(size, list | tuple) or len(size) != 2:
        raise MapError(f"expected [width, height], got {size!r}", source=source, field="size")
    w = number(size[0], source, "size", positive=True)
    h = number(size[1], source, "size", positive=True)
    if target is None:
        if "target" not in data:
            raise MapError("missing required key", source=source, field="target")
        target = point(data["target"], source, "target")
    radius = number(data.get("target_radius", 0.3), source, "target_radius", positive=True)
    raw_obs = data.get("obstacles") or []
    if not isinstance(raw_obs, list):
        raise MapError("expected a list of obstacles", source=source, field="obstacles")
    if len(raw_obs) > MAX_OBSTACLES:
        raise MapError(
            f"too many obstacles ({len(raw_obs)} > {MAX_OBSTACLES})",
            source=source,
            field="obstacles",
        )
    obstacles = [_obstacle(o, source, k) for k, o in enumerate(raw_obs)]
    name = data.get("name", Path(source).stem)
    if not isinstance(name, str):
        raise MapError(f"expected a string, got {name!r}", source=source, field="name")
    return World((0.0, 0.0, w, h), target, radius, obstacles, name=name, source=source)


def load_yaml_map(
    path: str | Path, target: tuple[float, float] | None = None, data: Any = None
) -> World:
    """Load a map in the project's YAML format."""
    path = Path(path)
    if data is None:
        data = parse_yaml_text(path)
    return world_from_data(data, str(path), target)
