"""Map loading: the project's YAML format, ROS map_server occupancy maps, and the built-in maps.

``load_map("paper-fig3")`` loads a built-in map by name; any other string is
a path. A YAML file with an ``image`` key is a ROS map, any other is ours.
"""

from __future__ import annotations

from functools import lru_cache
from importlib import resources
from pathlib import Path

from ..errors import MapError
from .ros import load_ros
from .world import World
from .yaml_format import load_yaml_map, parse_yaml_text

__all__ = [
    "builtin_names",
    "builtin_path",
    "load_map",
    "load_ref",
    "load_ros",
    "load_yaml_map",
    "map_ref",
]

_BUILTIN = resources.files(__package__) / "builtin"


def builtin_names() -> list[str]:
    """Names of the maps shipped with the package, sorted."""
    return sorted(p.name[: -len(".yaml")] for p in _BUILTIN.iterdir() if p.name.endswith(".yaml"))


def builtin_path(name: str) -> Path:
    """The file of a built-in map."""
    return Path(str(_BUILTIN / f"{name}.yaml"))


#: Where each built-in map comes from, in a line (the licences of the two drawn by other projects:
#: SOURCES.md; each drawn here is described in its file and in docs/maps.md).
SOURCES = {
    "depot": "ros-navigation/navigation2's depot (ROS map_server, Apache-2.0; SOURCES.md)",
    "paper-fig3": "drawn for the paper's Fig. 3: one block between the starts and the target",
    "paper-fig4": "drawn for the paper's Fig. 4: bounded rooms whose doors face away",
    "paper-fig5": "drawn for the paper's Fig. 5: a block, a disc and a polygon to bypass",
    "paper-fig6": "drawn for the paper's Fig. 6: a serpentine of four bands with clutter",
    "paper-fig6-thick": "paper-fig6 with walls 0.5 m thick (twice the paper reading's sigma)",
    "paper-fig6-traps": "drawn for the paper's Fig. 6: eight cups opening away from the target",
    "tb3-world": "ROBOTIS-GIT/turtlebot3's TurtleBot3 world (ROS map_server, Apache-2.0; SOURCES.md)",
}


def builtin_info(name: str) -> dict:
    """A built-in map's name, size (metres), source (:data:`SOURCES`) and whether the untrained learner meets criterion v2 on it (from
    ``builtin/untrained.json``, which ``benchmarks/untrained_criteria.py --write`` makes; None
    when the file lacks it)."""
    import json

    world = load_map(name)
    xmin, ymin, xmax, ymax = world.bounds
    source = SOURCES.get(name, "drawn for this project (see its file)")
    verdicts = json.loads((_BUILTIN / "untrained.json").read_text())
    return {
        "name": name,
        "size": f"{xmax - xmin:g} x {ymax - ymin:g}",
        "source": source,
        "untrained_v2": (verdicts.get(name) or {}).get("met"),
    }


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


def map_ref(name: str, world: World, path: str | Path | None = None) -> dict[str, str | None]:
    """A job's reference to a map, as plain JSON: the name a spec gave it, the digest of what it
    is, and, for a map file, where to load it (``_path``, absolute).

    Jobs of a study carry this instead of the world itself, so that they stay small and JSON
    (a ROS map's cells are an array) and a worker rebuilds the world with :func:`load_ref`. A
    study's journal leaves keys that start with ``_`` out of a job's identity: a folder of maps
    that moved is still the same study, as long as the maps are the same.
    """
    return {
        "name": name,
        "sha256": world.digest(),
        "_path": None if path is None else str(Path(path).resolve()),
    }


@lru_cache(maxsize=16)
def _load_checked(spec: str, digest: str) -> World:
    world = load_map(spec)
    if world.digest() != digest:
        raise MapError("changed since the study started: its digest differs", source=spec)
    return world


def load_ref(ref: dict) -> World:
    """The world a :func:`map_ref` names, loaded once per process and checked against its
    digest (a map file edited since the study started is refused)."""
    return _load_checked(ref.get("_path") or ref["name"], ref["sha256"])
