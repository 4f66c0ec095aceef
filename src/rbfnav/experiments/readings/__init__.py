"""Readings: named interpretations of the paper, each a shipped YAML file of Config fields.

The paper leaves choices open (the scale of the initial V, the RBF width, which
points of the greedy circle are candidates, the discount across a reflex, the
bypass duration). A reading fixes them. ``paper`` is the one argued most
faithful in ``docs/algorithm.md``; each other reading changes one choice of
``paper`` (``extends: paper``), so that a verdict can be checked against the
readings that are as plausible as ours. ``defaults`` is the library's Config
defaults, the reproduction before readings existed.

A file has ``summary`` (one line), ``choice`` (what it reads differently),
optionally ``extends`` (another reading) and ``config`` (Config fields); the
overlay is the presets' (:func:`rbfnav.config.overlay`).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ...config import Config, from_mapping, overlay, read_yaml
from ...errors import ConfigError

READINGS_DIR = Path(__file__).parent
#: The reading a reproduction uses unless told otherwise.
DEFAULT = "paper"
_KEYS = {"summary", "choice", "extends", "config"}


@dataclass(frozen=True)
class Reading:
    """One interpretation of the paper: a name, what it changes, and its Config fields."""

    name: str
    summary: str
    """One line: what this reading takes the paper to mean."""
    choice: str
    """The open choice it reads differently from the one it is based on."""
    based_on: str | None
    """The reading whose fields it starts from, its ``extends`` (None: the library's Config
    defaults)."""
    fields: dict[str, Any]
    """Every Config field it sets, its base's included (its own win)."""

    def config(self, base: Config | None = None) -> Config:
        """The reading's configuration over ``base`` (the library's defaults by default)."""
        return from_mapping(self.fields, base, source=f"reading {self.name}")

    @property
    def own(self) -> dict[str, Any]:
        """The fields this reading sets itself, not inherited from its base."""
        path = READINGS_DIR / f"{self.name}.yaml"
        return _own(read_yaml(path), path)


def reading_names() -> list[str]:
    """The shipped readings, ``paper`` first, then the rest sorted."""
    names = sorted(p.stem for p in READINGS_DIR.glob("*.yaml"))
    return sorted(names, key=lambda n: (n != DEFAULT, n))


def _checked(data: Any, path: Path) -> dict:
    """A reading file's data (without ``extends``), refused unless it has the reading's keys."""
    if not isinstance(data, dict) or set(data) - _KEYS or not {"summary", "choice"} <= set(data):
        raise ConfigError(f"a reading has {sorted(_KEYS)} keys", source=str(path))
    if not isinstance(data.get("config") or {}, dict):
        raise ConfigError("'config' must be a mapping of Config fields", source=str(path))
    return data


def _own(data: Any, path: Path) -> dict[str, Any]:
    """The Config fields a reading file sets itself."""
    return dict(
        _checked({k: v for k, v in data.items() if k != "extends"}, path).get("config") or {}
    )


def load_reading(name: str) -> Reading:
    """A shipped reading by name, its base's fields merged under its own (validated)."""
    fields, chain = overlay(READINGS_DIR, name, "reading", _own)
    data = read_yaml(READINGS_DIR / f"{name}.yaml")
    base = chain[1] if len(chain) > 1 else None
    reading = Reading(name, str(data["summary"]), str(data["choice"]), base, fields)
    reading.config()  # validate now, with the reading's name in the message
    return reading


def reading_list(which: str) -> list[Reading]:
    """``all`` or one reading's name, as readings."""
    if which == "all":
        return [load_reading(n) for n in reading_names()]
    return [load_reading(which)]
