"""Reading YAML of the user's or of the package's (a file, or ``KEY=VALUE`` items), with a
one-line error naming where it came from."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

from ..errors import ConfigError


def read_yaml(path: Path) -> Any:
    """The data of a YAML file; ConfigError naming the file when it cannot be read or parsed."""
    try:
        text = path.read_text()
    except OSError as exc:
        raise ConfigError(f"cannot read: {exc.strerror or exc}", source=str(path)) from None
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise ConfigError(f"malformed YAML: {_yaml_problem(exc)}", source=str(path)) from None


def key_values(items: list[str], source: str = "--set") -> dict[str, Any]:
    """``KEY=VALUE`` items as a mapping, each value read as YAML (``ring_range=1.5`` gives a
    float, ``bypass=random`` a string); ConfigError naming ``source`` for an item without ``=``
    or a value that is not YAML. The fields are not checked here: :func:`from_mapping` does."""
    out: dict[str, Any] = {}
    for item in items:
        key, sep, value = item.partition("=")
        if not sep or not key:
            raise ConfigError(f"{item!r}: expected KEY=VALUE", source=source)
        try:
            out[key] = yaml.safe_load(value)
        except yaml.YAMLError as exc:
            raise ConfigError(f"{item!r}: {_yaml_problem(exc)}", source=source) from None
    return out


def _yaml_problem(exc: yaml.YAMLError) -> str:
    """A one-line description of a YAML syntax error."""
    mark = getattr(exc, "problem_mark", None)
    problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
    if mark is not None:
        return f"{problem} (line {mark.line + 1}, column {mark.column + 1})"
    return str(problem)
