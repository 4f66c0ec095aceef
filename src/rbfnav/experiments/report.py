"""The cells and tables of every study's report: one formatter per kind of value.

A value that is missing (not measured, not defined, a statistic over nothing) reads
:data:`MISSING` in every table. Two kinds of ``None`` are not missing and say what they mean: a
quantile of path ratios whose failures count as infinitely long (:func:`or_inf`), and episodes to
a criterion that was not reached (:func:`episodes`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

#: How every table spells a missing value.
MISSING = "n/a"


def _absent(v: float | None) -> bool:
    return v is None or (isinstance(v, float) and math.isnan(v))


def fixed(v: float | None, digits: int = 2) -> str:
    """A number with ``digits`` decimals (a rate, a ratio, metres)."""
    return MISSING if _absent(v) else f"{v:.{digits}f}"


def _short(v: float) -> str:
    """A whole number as it is (1234567), else its shortest form (``%g``; one decimal from
    100,000 on, where ``%g`` would turn to powers of ten)."""
    if float(v).is_integer():
        return f"{v:.0f}"
    return f"{v:.1f}" if abs(v) >= 1e5 else f"{v:g}"


def general(v: float | None) -> str:
    """A number in its shortest form: counts that may be medians (12.5), thresholds."""
    return MISSING if _absent(v) else _short(v)


def whole(v: float | None) -> str:
    """A count, with thousands separated (``12,345``)."""
    return MISSING if _absent(v) else f"{v:,.0f}"


def or_inf(v: float | None, digits: int = 2) -> str:
    """A path ratio where ``None`` stands for infinite (failures count as infinitely long)."""
    if v is None or (isinstance(v, float) and math.isinf(v)):
        return "inf"
    return MISSING if math.isnan(v) else f"{v:.{digits}f}"


def episodes(v: float | None) -> str:
    """Episodes (or steps) to a criterion; ``None``: it was not reached."""
    if v is None:
        return "not reached"
    return MISSING if math.isnan(v) else _short(v)


def seconds(v: float | None) -> str:
    """Wall seconds: one decimal below 10 s, whole seconds above."""
    return MISSING if _absent(v) else format(v, ".1f" if v < 10 else ",.0f")


def significant(v: float | None, digits: int = 3) -> str:
    """A small positive figure to ``digits`` significant digits (milliseconds); whole above 100."""
    return MISSING if _absent(v) else format(v, f".{digits}g" if v < 100 else ",.0f")


def table(head: Sequence[str], rows: Sequence[Sequence[str]]) -> list[str]:
    """A markdown table, as lines: the header, its rule, a line per row."""
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    lines += ["| " + " | ".join(row) + " |" for row in rows]
    return lines
