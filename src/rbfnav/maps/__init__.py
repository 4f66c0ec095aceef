"""Map loading: the project's YAML format, ROS map_server occupancy maps, and the built-in maps.

``load_map("paper-fig3")`` loads a built-in map by name; any other string is
a path. A YAML file with an ``image`` key is a ROS map, any other is ours.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

from ..errors import MapError
from ..world import World
from .ros import load_ros
from .yaml_format import load_yaml_map, parse_yaml_text

__all__ = ["builtin_names", "builtin_path", "load_map", "load_ros", "load_yaml_map"]

_BUILTIN = resources.files(__package__) / "builtin"


def builtin_names() -> list[str]:
    """Names of the maps shipped with the package, sorted."""
    return sorted(p.name[: -len(".yaml")] for p in _BUILTIN.iterdir() if p.name.endswith(".yaml"))


def builtin_path(name: str) -> Path:
    """The file of a built-in map."""
    return Path(str(_BUILTIN / f"{name}.yaml"))


def load_map(spec: str | Path, target: tuple[float, float] | None = None) -> World:
    """Load a built-in map by name, or a map file of either format by path.

    ``target`` overrides the map's target (ROS maps usually have none).
    """
    spec = str(spec)
    if spec in builtin_names():
        path = builtin_path(spec)
        data = parse_yaml_text(path)
        if isinstance(data, dict) and "image" in data:  # a real ROS map (builtin/SOURCES.md)
            return load_ros(path, target=target, data=data)
        return load_yaml_map(path, target=target, data=data)
    path = Path(spec)
    if not path.exists():
        names = ", ".join(builtin_names())
        raise MapError(f"no such map file, and not a built-in map ({names})", source=spec)
    data = parse_yaml_text(path)
    if isinstance(data, dict) and "image" in data:
        return load_ros(path, target=target, data=data)
    return load_yaml_map(path, target=target, data=data)
