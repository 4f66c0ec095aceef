"""The peers benchmark's picture: success rate (and median path ratio) against environment steps.

Kept apart from :mod:`rbfnav.experiments.peers` so that the benchmark's logic
does not import matplotlib; the caller chooses the backend.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

_RATIO_TOP = 2.0
"""Upper limit of the path-ratio axis (larger values are drawn at the edge)."""


def _curve_on(grid: np.ndarray, run: dict, column: int = 1) -> np.ndarray:
    """A run's ``column`` of its curve (1: success rate, 2: median path ratio) at each grid step.

    The value is that of the last evaluation at or before the step. Before
    the first evaluation NaN; after the run's end the last value if it met the
    criterion (it stopped because it had learned), else NaN.
    """
    steps = np.array([p[0] for p in run["curve"]], dtype=np.float64)
    value = np.array(
        [np.nan if p[column] is None else p[column] for p in run["curve"]], dtype=np.float64
    )
    idx = np.searchsorted(steps, grid, side="right") - 1
    out = np.where(idx >= 0, value[np.clip(idx, 0, None)], np.nan)
    if run["steps_to_criterion"] is None:
        out[grid > steps[-1]] = np.nan
    return out


def _band(values: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Median, minimum and maximum over the rows (seeds), NaN where no row has a value."""
    seen = np.isfinite(values).any(axis=0)
    med, low, high = (np.full(values.shape[1], np.nan) for _ in range(3))
    cols = values[:, seen]
    med[seen] = np.nanmedian(cols, axis=0)
    low[seen], high[seen] = np.nanmin(cols, axis=0), np.nanmax(cols, axis=0)
    return med, low, high


def _baseline_label(spec: dict) -> str:
    if spec.get("untrained"):
        note = "no learning"
    elif spec.get("memory") is False:
        note = "no memory"
    else:
        note = "knows the map"
    return f"{spec['name']} ({note})"


def _legend_right(fig, axes, width: float = 2.2) -> None:
    """One legend entry per label of ``axes`` (from whichever axes has it), right of the plots,
    in a margin of ``width`` inches; lays the figure out."""
    seen: dict[str, object] = {}
    for ax in axes:
        for handle, label in zip(*ax.get_legend_handles_labels(), strict=True):
            seen.setdefault(label, handle)
    fig.tight_layout(rect=(0, 0, 1.0 - width / fig.get_figwidth(), 1))
    fig.legend(list(seen.values()), list(seen.keys()), fontsize=8, loc="center right")


def _level_lines(top, bottom, run: dict, spec: dict, colour) -> None:
    """A contender that does not learn: its success rate and median path ratio as dashed levels."""
    kw = {"color": colour, "ls": (0, (5, 3)), "lw": 1.0}
    top.axhline(run["success_rate"], label=_baseline_label(spec), **kw)
    if run["path_ratio_median"] is not None:
        bottom.axhline(min(run["path_ratio_median"], _RATIO_TOP), **kw)


def _learning_bands(top, bottom, grid: np.ndarray, mine: Sequence[dict], name: str, **kw) -> None:
    """A learner's success rate (top) and median path ratio (bottom) on ``grid``: the median over
    its runs, and a band from the lowest to the highest; ``kw``: colour, line style and width."""
    for ax, column in ((top, 1), (bottom, 2)):
        values = np.vstack([_curve_on(grid, r, column) for r in mine])
        if column == 2:
            values = np.minimum(values, _RATIO_TOP)
        med, low, high = _band(values)
        ax.plot(grid, med, **kw, label=name if column == 1 else None)
        ax.fill_between(grid, low, high, color=kw["color"], alpha=0.15, lw=0)


def _step_grid(here: Sequence[dict]) -> np.ndarray:
    """Log-spaced environment steps over the checks of the learners' runs."""
    learned = [p[0] for r in here if r["budget"] > 0 for p in r["curve"] if p[0] > 0]
    lo, hi = (min(learned), max(learned)) if learned else (1.0, 10.0)
    return np.geomspace(lo, max(hi, lo * 1.01), 400)


def _finish_panels(top, bottom, label: str, xlabel: str) -> None:
    """A map's column: its title, the axes' limits, the log step axis and the grid."""
    top.set_title(label)
    top.set_ylim(-0.02, 1.02)
    bottom.set_ylim(0.95, _RATIO_TOP + 0.05)
    bottom.set_xscale("log")
    bottom.set_xlabel(xlabel)
    for ax in (top, bottom):
        ax.grid(alpha=0.3, which="both")


def _success_column(top, bottom, here: Sequence[dict], specs: dict, colours: dict, styles: dict):
    """One map's runs ``here``: every contender's curve or level, in the contenders' order."""
    grid = _step_grid(here)
    for name, spec in specs.items():
        mine = [r for r in here if r["contender"] == name]
        if not mine:
            continue
        if not spec.get("budget"):  # does not learn
            _level_lines(top, bottom, mine[0], spec, colours[name])
            continue
        lw = 2.2 if spec["kind"] == "ours" else 1.6
        style = {"color": colours[name], "ls": styles.get(name, "-"), "lw": lw}
        _learning_bands(top, bottom, grid, mine, name, **style)


def plot_success(summary: dict, runs: Sequence[dict], path: str | Path) -> None:
    """Write ``path`` from a :func:`peers.summarise_peers` summary and the runs (``PeerRun.to_dict()``,
    with their curves): one column per map; top, each
    learner's success rate, bottom its median path ratio, median over seeds with a band from the
    lowest to the highest seed, against environment steps on a log axis; the contenders that do
    not learn as dashed lines and the criterion's thresholds dotted."""
    import matplotlib.pyplot as plt

    maps = [m["label"] for m in summary["maps"]]
    specs = {c["name"]: c for c in summary["contenders"]}
    colours = {n: plt.get_cmap("tab10")(i % 10) for i, n in enumerate(specs)}
    styles = {
        n: ("-", "--", "-.", ":")[i % 4]
        for i, n in enumerate(n for n, c in specs.items() if c["kind"] == "ours")
    }
    fig, axes = plt.subplots(
        2,
        len(maps),
        figsize=(6.5 * len(maps) + 2.2, 8.0),
        squeeze=False,
        sharex="col",
        sharey="row",
        height_ratios=[3, 2],
    )
    crit = summary["criterion"]
    for col, label in enumerate(maps):
        top, bottom = axes[0][col], axes[1][col]
        here = [r for r in runs if r["map"] == label]
        _success_column(top, bottom, here, specs, colours, styles)
        if here and all(r.get("steps_to_criterion") == 0 for r in here):
            # nothing was learned: the curves are one point each at step 0, off the log axis
            top.text(
                0.5,
                0.5,
                "every run of every contender met the criterion\nat its first evaluation, "
                "before learning:\nthis map tells them apart by nothing",
                transform=top.transAxes,
                ha="center",
                va="center",
                fontsize=11,
                bbox={"facecolor": "white", "edgecolor": "0.5"},
            )
        top.axhline(crit["success_rate"], color="0.3", ls=":", lw=1)
        bottom.axhline(crit["path_ratio_median"], color="0.3", ls=":", lw=1)
        _finish_panels(top, bottom, label, "environment steps (learning steps for our learner)")
    axes[0][0].set_ylabel("success rate of the greedy evaluation")
    axes[1][0].set_ylabel("median path ratio (failures as inf)")
    _legend_right(fig, axes[0])
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _checkpoint_lines(top, bottom, row: dict, episodes: Sequence[int], spec: dict, colour) -> None:
    """One row of the summary: its success rate (top) and median path ratio (bottom) after each
    checkpoint a run got to; a dashed line without markers for a contender that does not learn."""
    points = [row["checkpoints"].get(str(e), {"runs": 0}) for e in episodes]
    there = [(e, p) for e, p in zip(episodes, points, strict=True) if p["runs"]]
    if not there:
        return
    learns = bool(spec.get("budget"))
    kw = {"color": colour, "lw": 2.4 if spec.get("kind") == "ours" else 1.5}
    kw["ls"] = "-" if learns else (0, (5, 3))
    xs = [e for e, _ in there]
    succ = [p["success"] for _, p in there]
    ratio = [
        _RATIO_TOP if p["path_ratio"] is None else min(p["path_ratio"], _RATIO_TOP)
        for _, p in there
    ]
    marker = "o" if learns else None
    top.plot(xs, succ, marker=marker, ms=3, label=row["contender"], **kw)
    bottom.plot(xs, ratio, marker=marker, ms=3, **kw)


def plot_checkpoints(summary: dict, path: str | Path) -> None:
    """Write ``path``: per map (columns), the greedy success rate (top) and median path ratio
    (bottom, failures as inf, drawn at the top edge when infinite) after each checkpoint's
    training episodes, medians over seeds, one line per contender; a contender that does not
    learn is a dashed level line."""
    import matplotlib.pyplot as plt

    maps = [m["label"] for m in summary["maps"]]
    episodes = summary.get("checkpoints") or []
    specs = {c["name"]: c for c in summary["contenders"]}
    colours = {n: plt.get_cmap("tab20")((2 * i) % 20 + (i // 10)) for i, n in enumerate(specs)}
    fig, axes = plt.subplots(
        2,
        len(maps),
        figsize=(5.5 * len(maps) + 2.2, 7.5),
        squeeze=False,
        sharex=True,
        sharey="row",
        height_ratios=[3, 2],
    )
    for col, label in enumerate(maps):
        top, bottom = axes[0][col], axes[1][col]
        for row in (r for r in summary["rows"] if r["map"] == label):
            spec = specs.get(row["contender"], {})
            _checkpoint_lines(top, bottom, row, episodes, spec, colours[row["contender"]])
        _finish_panels(top, bottom, label, "training episodes")
        bottom.set_xticks(episodes, [str(e) for e in episodes])
    axes[0][0].set_ylabel("greedy success rate (full evaluation)")
    axes[1][0].set_ylabel(f"median path ratio (failures as inf, drawn at {_RATIO_TOP:g})")
    _legend_right(fig, axes[0])
    fig.savefig(path, dpi=110)
    plt.close(fig)
