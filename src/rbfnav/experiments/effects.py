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


# --- the paper's own quantities (protocol.py), each with its interval --------------------------


def per_seed(e: dict | None, get: Callable[[dict], float | None], missing: float) -> np.ndarray:
    """One figure per seed from the runs' ``quantities`` (``missing`` where ``get`` gives None:
    inf for an episode count never reached, NaN for a figure that does not exist, such as the
    trap share of a run without failures)."""
    out = []
    for q in (e or {}).get("quantities") or []:
        v = None if q is None else get(q)
        out.append(missing if v is None else float(v))
    return np.array(out, dtype=float)


def _share(part: float, whole: float) -> float | None:
    return part / whole if whole else None


def trap_rate(q: dict) -> float:
    t = q["traps"]
    return t["traps"] / t["rollouts"]


def trap_share(q: dict) -> float | None:
    t = q["traps"]
    return _share(t["traps"], t["failures"])


def door_below(room: str) -> Callable[[dict], float]:
    def get(q: dict) -> float:
        door, centre = q["doors"][room]
        return float(door < centre)

    return get


def at40(which: str, key: str) -> Callable[[dict], float | None]:
    def get(q: dict) -> float | None:
        return q[which][key]

    return get


def frozen40_trap_share(q: dict) -> float | None:
    t = q["frozen"]["traps"]
    return _share(t["traps"], t["failures"])


def band(name: str) -> Callable[[dict], float | None]:
    def get(q: dict) -> float | None:
        wins, n = q["bands"][name]
        return _share(wins, n)

    return get


def _mean(a: np.ndarray) -> np.ndarray:
    return a.mean(axis=-1)


def _knows_ratio(basic: np.ndarray, negative: np.ndarray) -> np.ndarray:
    """Basic's median over negative's, negative's counted from one episode (0 / 0 is no
    speed-up: neither robot ever had to learn the obstacle)."""
    return _ratio(_median(basic), np.maximum(_median(negative), 1.0))


def _knows_effects(b: dict, n: dict) -> list[dict[str, Any]]:
    """Fig. 3: when basic and negative know the obstacle, and their ratio."""
    knows = [per_seed(x, lambda q: q["knows_obstacle"], math.inf) for x in (b, n)]
    out = [
        _effect(
            "knows the obstacle: basic over negative",
            "median episodes until the mean reflexes over 10 training episodes stay <= 1, "
            "basic's over negative's (at least 1; never = inf)",
            10.0,
            "about 10 (Fig. 3b: negative knows the obstacle after 10 episodes)",
            _knows_ratio,
            knows,
        )
    ]
    for name, k in zip(("basic", "negative"), knows, strict=True):
        out.append(
            _effect(
                f"knows the obstacle: {name}",
                "median episodes until the mean reflexes over 10 training episodes stay <= 1 "
                "(never = inf)",
                10.0 if name == "negative" else None,
                "after 10 episodes" if name == "negative" else "(not given)",
                _median,
                [k],
            )
        )
    return out


def _trap_effects(b: dict, n: dict, s: dict) -> list[dict[str, Any]]:
    """Fig. 4: the traps of negative and negative+stuck against basic's, and the doors."""
    out = []
    for name, e in (("negative", n), ("negative+stuck", s)):
        out.append(
            _effect(
                f"trap rate of {name} minus basic's",
                "median share of the 100 frozen rollouts that are traps (circling a local "
                f"maximum of V with <= 1 contact), {name}'s minus basic's",
                None,
                f"{name} trapped in the rooms",
                _gap,
                [per_seed(e, trap_rate, math.nan), per_seed(b, trap_rate, math.nan)],
            )
        )
    for name, e in (("basic", b), ("negative", n), ("negative+stuck", s)):
        trapped = name != "basic"
        out.append(
            _effect(
                f"share of {name}'s failures that are traps",
                "median over seeds (with failures) of traps / failed frozen rollouts",
                1.0 if trapped else None,
                "the failures are traps" if trapped else "(not given)",
                _median,
                [per_seed(e, trap_share, math.nan)],
            )
        )
    for room in ("A", "B"):
        for name, e in (("negative", n), ("negative+stuck", s), ("basic", b)):
            out.append(
                _effect(
                    f"room {room}'s door below its centre, {name}",
                    "share of seeds whose final V at the door is below V at the room's centre",
                    1.0 if name == "negative" else None,
                    "local minima in the entrance (Fig. 4b)" if name == "negative" else "",
                    _mean,
                    [per_seed(e, door_below(room), math.nan)],
                )
            )
    return out


def _at40_effects(variant: str, e: dict) -> list[dict[str, Any]]:
    """Fig. 5: a bypass variant after 40 episodes, learning and frozen, and its traps."""
    out = []
    figures = (
        ("success", "success_rate", "the success rate from the 100 blocked starts",
         "reaches the target (Fig. 5b)", math.nan),
        ("median path ratio", "path_ratio_median", "the median path ratio (failures as inf)",
         "very close to optimal (Fig. 5b)", math.inf),
    )  # fmt: skip
    for which, who in (("learning", "the learning robot"), ("frozen", "frozen")):
        paper = which == "learning"
        for label, key, what, text, missing in figures:
            out.append(
                _effect(
                    f"{variant} at episode 40, {who}: {label}",
                    f"median over seeds of {what}",
                    1.0 if paper else None,
                    text if paper else "",
                    _median,
                    [per_seed(e, at40(which, key), missing)],
                )
            )
    out.append(
        _effect(
            f"{variant} at episode 40: share of frozen failures that are traps",
            "median over seeds (with failures) of traps / failed frozen rollouts",
            None,
            "(not given)",
            _median,
            [per_seed(e, frozen40_trap_share, math.nan)],
        )
    )
    return out


def _band_effects(b: dict, g: dict) -> list[dict[str, Any]]:
    """Fig. 6: training success by band of path distance, gradual against basic."""
    out = [
        _effect(
            "far starts' training success at ~500 episodes: gradual minus basic",
            "median over seeds of the training success of episodes 450-549 started in the "
            "far third of the map by path, gradual's minus basic's",
            1.0,
            "gradual reaches from far starts, basic never (1 against 0)",
            _gap,
            [per_seed(g, band("far"), math.nan), per_seed(b, band("far"), math.nan)],
        )
    ]
    for name, e in (("gradual", g), ("basic", b)):
        for third in ("near", "middle", "far"):
            out.append(
                _effect(
                    f"{name}: training success at ~500 episodes, {third} starts",
                    "median over seeds of the success of training episodes 450-549 started "
                    f"in the {third} third of the map by path",
                    None,
                    "",
                    _median,
                    [per_seed(e, band(third), math.nan)],
                )
            )
    return out


def quantities_of(claim: str, exps: dict[tuple[str, str], dict]) -> list[dict[str, Any]]:
    """The paper's own quantity of ``claim`` (protocol.py's definitions) with 95 % bootstrap
    intervals over seeds, from one reading's experiments; an empty list when they were not run
    or the runs predate the quantities."""

    def get(*variants: str) -> list[dict] | None:
        found = [exps.get((claim, v)) for v in variants]
        ok = all(e and any(q is not None for q in e.get("quantities") or []) for e in found)
        return found if ok else None  # type: ignore[return-value]

    if claim == "fig3" and (found := get("basic", "negative")):
        return _knows_effects(*found)
    if claim == "fig4" and (found := get("basic", "negative", "negative+stuck")):
        return _trap_effects(*found)
    if claim == "fig5":
        return [
            e
            for v in ("bypass-random", "bypass-fixed")
            if (f := get(v))
            for e in _at40_effects(v, f[0])
        ]
    if claim in ("fig6", "fig6-thick", "fig6-traps") and (found := get("basic", "gradual")):
        return _band_effects(*found)
    return []
