"""Readings: named interpretations of the paper, each a shipped YAML file of Config fields.

The paper leaves choices open (the scale of the initial V, the RBF width, which
points of the greedy circle are candidates, the discount across a reflex, the
bypass duration). A reading fixes them. ``paper`` is the one argued most
faithful in ``docs/algorithm.md``; each other reading changes one choice of
``paper`` (``based_on: paper``), so that a verdict can be checked against the
readings that are as plausible as ours. ``defaults`` is the library's Config
defaults, the reproduction before readings existed.

A file has ``summary`` (one line), ``choice`` (what it reads differently),
optionally ``based_on`` (another reading) and ``config`` (Config fields).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from ...config import Config, from_mapping
from ...errors import ConfigError

READINGS_DIR = Path(__file__).parent
#: The reading a reproduction uses unless told otherwise.
DEFAULT = "paper"
_KEYS = {"summary", "choice", "based_on", "config"}


@dataclass(frozen=True)
class Reading:
    """One interpretation of the paper: a name, what it changes, and its Config fields."""

    name: str
    summary: str
    """One line: what this reading takes the paper to mean."""
    choice: str
    """The open choice it reads differently from the one it is based on."""
    based_on: str | None
    """The reading whose fields it starts from (None: the library's Config defaults)."""
    fields: dict[str, Any]
    """Every Config field it sets, its base's included (its own win)."""

    def config(self, base: Config | None = None) -> Config:
        """The reading's configuration over ``base`` (the library's defaults by default)."""
        return from_mapping(self.fields, base, source=f"reading {self.name}")

    @property
    def own(self) -> dict[str, Any]:
        """The fields this reading sets itself, not inherited from its base."""
        return _raw(self.name)["config"] or {}


def reading_names() -> list[str]:
    """The shipped readings, ``paper`` first, then the rest sorted."""
    names = sorted(p.stem for p in READINGS_DIR.glob("*.yaml"))
    return sorted(names, key=lambda n: (n != DEFAULT, n))


def _raw(name: str) -> dict:
    if name not in reading_names():
        raise ConfigError(
            f"unknown reading {name!r} (readings: {', '.join(reading_names())})", field="reading"
        )
    path = READINGS_DIR / f"{name}.yaml"
    data = yaml.safe_load(path.read_text())
    if not isinstance(data, dict) or set(data) - _KEYS or not {"summary", "choice"} <= set(data):
        raise ConfigError(f"a reading has {sorted(_KEYS)} keys", source=str(path))
    if not isinstance(data.get("config") or {}, dict):
        raise ConfigError("'config' must be a mapping of Config fields", source=str(path))
    return data


def load_reading(name: str) -> Reading:
    """A shipped reading by name, its base's fields merged under its own (validated)."""
    data = _raw(name)
    base = data.get("based_on")
    fields: dict[str, Any] = {}
    if base is not None:
        if base == name:
            raise ConfigError("a reading cannot be based on itself", field=name)
        fields.update(load_reading(base).fields)
    fields.update(data.get("config") or {})
    reading = Reading(name, str(data["summary"]), str(data["choice"]), base, fields)
    reading.config()  # validate now, with the reading's name in the message
    return reading


def reading_list(which: str) -> list[Reading]:
    """``all`` or one reading's name, as readings."""
    if which == "all":
        return [load_reading(n) for n in reading_names()]
    return [load_reading(which)]
