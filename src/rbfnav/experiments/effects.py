"""Effect sizes: how large each of the paper's effects is here, next to the paper's number.

A claim's verdict (:mod:`rbfnav.experiments.claims`) says yes or no by a rule written before
the runs; the effect size says how far the reproduction is from the paper's figure. Each is a
statistic of one reading's runs with a 95 % bootstrap percentile interval over seeds: the seeds
of each variant are resampled with replacement (:data:`RESAMPLES` times, seeded, so the same runs
give the same interval), the statistic is recomputed, and the interval is the 2.5th and 97.5th
percentiles of those values (nearest rank, so that infinite values stay infinite).

Episodes to the criterion of a run that never met it count as infinite, so a median can be
infinite, and a ratio of two infinite medians is undefined. In JSON such values are the strings
``"inf"`` and ``"undefined"``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

#: Bootstrap resamples per interval.
RESAMPLES = 10_000


def _median(a: np.ndarray) -> np.ndarray:
    """Medians along the last axis (each row a resample of the seeds)."""
    return np.median(a, axis=-1)


def _episodes(e: dict) -> np.ndarray:
    return np.array(
        [math.inf if v is None else float(v) for v in e.get("episodes_to_criterion") or []],
        dtype=float,
    )


def _success(e: dict) -> np.ndarray:
    return np.array(
        [math.nan if v is None else float(v) for v in e.get("final_success_rates") or []],
        dtype=float,
    )


def _reached(e: dict) -> np.ndarray:
    return np.isfinite(_episodes(e)).astype(float)


def _ratio(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a / b elementwise, inf / inf undefined (NaN) and x / 0 infinite."""
    with np.errstate(divide="ignore", invalid="ignore"):
        out = np.where(b == 0, math.inf, a / np.where(b == 0, 1.0, b))
    return np.where(np.isinf(a) & np.isinf(b), math.nan, out)


def _json(v: float) -> float | str:
    if math.isnan(v):
        return "undefined"
    if math.isinf(v):
        return "inf" if v > 0 else "-inf"
    return float(v)


def bootstrap(
    stat: Callable[..., np.ndarray], groups: Sequence[np.ndarray], seed: int = 0
) -> tuple[float, float, float]:
    """``stat`` of the groups and its 95 % bootstrap percentile interval, each group's values
    resampled independently. ``stat`` maps 2-D arrays (resample x seed), one per group, to a
    value per resample. Undefined (NaN) resamples are left out of the interval while they are
    fewer than 2.5 %; with more, the interval is undefined too."""
    point = float(stat(*(g[None, :] for g in groups))[0])
    rng = np.random.default_rng(seed)
    picks = [g[rng.integers(0, len(g), size=(RESAMPLES, len(g)))] for g in groups]
    values = np.asarray(stat(*picks), dtype=float)
    defined = values[~np.isnan(values)]
    # an interval over the defined resamples only if nearly all are: otherwise none
    if defined.size < 0.975 * values.size:
        return point, math.nan, math.nan
    values = np.sort(defined)
    lo = values[math.floor(0.025 * (values.size - 1))]
    hi = values[math.ceil(0.975 * (values.size - 1))]
    return point, float(lo), float(hi)


def _effect(name: str, measures: str, paper: float | None, paper_text: str, stat, groups) -> dict:
    """One effect: its description and, when every group has a defined value, the statistic
    with its interval."""
    out = {"name": name, "measures": measures, "paper": paper, "paper_text": paper_text}
    clean = [g[~np.isnan(g)] for g in groups]
    if all(len(g) for g in clean):
        value, lo, hi = bootstrap(stat, clean)
        out.update(value=_json(value), ci95=[_json(lo), _json(hi)])
    return out


def _speed_up(basic: np.ndarray, other: np.ndarray) -> np.ndarray:
    return _ratio(_median(basic), _median(other))


def _gap(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return _median(a) - _median(b)


def _mean_gap(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return a.mean(axis=-1) - b.mean(axis=-1)


def effects_of(claim: str, exps: dict[tuple[str, str], dict]) -> list[dict[str, Any]]:
    """The effect sizes of ``claim`` from one reading's experiments, keyed (figure, variant);
    an empty list when the experiments it needs were not run."""

    def get(variant: str) -> dict | None:
        return exps.get((claim, variant))

    if claim == "fig3":
        b, n = get("basic"), get("negative")
        if not (b and n):
            return []
        return [
            _effect(
                "speed-up of negative over basic",
                "median episodes to the criterion of basic over negative's (unreached = inf)",
                10.0,
                "about 10 (500 against 50 episodes)",
                _speed_up,
                [_episodes(b), _episodes(n)],
            )
        ]
    if claim == "fig4":
        b, n, s = get("basic"), get("negative"), get("negative+stuck")
        if not (b and n and s):
            return []
        return [
            _effect(
                f"success gap of {name} in rooms",
                f"median final greedy success rate of basic minus {name}'s",
                None,
                f"{name} trapped (a gap towards the whole success rate)",
                _gap,
                [_success(b), _success(e)],
            )
            for name, e in (("negative", n), ("negative+stuck", s))
        ]
    if claim == "fig5":
        out = []
        for v in ("bypass-random", "bypass-fixed"):
            e = get(v)
            if e:
                out.append(
                    _effect(
                        f"episodes to the criterion of {v}",
                        "median episodes to the criterion (unreached = inf)",
                        40.0,
                        "about 40",
                        _median,
                        [_episodes(e)],
                    )
                )
        return out
    if claim in ("fig6", "fig6-thick", "fig6-traps"):
        b, g = get("basic"), get("gradual")
        if not (b and g):
            return []
        return [
            _effect(
                "gradual against basic: reached fraction",
                "share of seeds that met the criterion with gradual learning minus basic's",
                1.0,
                "gradual learns, basic fails completely (1 against 0)",
                _mean_gap,
                [_reached(g), _reached(b)],
            ),
            _effect(
                "episodes to the criterion of gradual",
                "median episodes to the criterion (unreached = inf)",
                500.0,
                "about 500",
                _median,
                [_episodes(g)],
            ),
        ]
    return []


def format_effect(e: dict) -> str:
    """One effect as text: value [lo, hi] (or 'not run')."""
    if "value" not in e:
        return "n/a"

    def f(v: float | str) -> str:
        return v if isinstance(v, str) else f"{v:.3g}"

    lo, hi = e["ci95"]
    return f"{f(e['value'])} [{f(lo)}, {f(hi)}]"
