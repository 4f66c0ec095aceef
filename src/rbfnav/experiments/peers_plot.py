"""The peers benchmark's picture: success rate against environment steps, one axis per map.

Kept apart from :mod:`rbfnav.experiments.peers` so that the benchmark's logic
does not import matplotlib; the caller chooses the backend.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np


def _curve_on(grid: np.ndarray, run: dict) -> np.ndarray:
    """A run's success rate at each grid step: that of the last evaluation at or before it.

    Before the first evaluation NaN; after the run's end the last value if it
    met the criterion (it stopped because it had learned), else NaN.
    """
    steps = np.array([p[0] for p in run["curve"]], dtype=np.float64)
    rate = np.array([p[1] for p in run["curve"]], dtype=np.float64)
    idx = np.searchsorted(steps, grid, side="right") - 1
    out = np.where(idx >= 0, rate[np.clip(idx, 0, None)], np.nan)
    if run["steps_to_criterion"] is None:
        out[grid > steps[-1]] = np.nan
    return out


def plot_success(summary: dict, path: str | Path) -> None:
    """Write ``path``: per map, each learner's success rate (median over seeds, band from min to max)
    against environment steps on a log axis, the map-knowing baselines as dashed lines, and the
    criterion's success threshold dotted."""
    import matplotlib.pyplot as plt

    maps = [m["label"] for m in summary["maps"]]
    names = [c["name"] for c in summary["contenders"]]
    kinds = {c["name"]: c["kind"] for c in summary["contenders"]}
    colours = {n: plt.get_cmap("tab10")(i % 10) for i, n in enumerate(names)}
    fig, axes = plt.subplots(1, len(maps), figsize=(6.5 * len(maps), 4.8), squeeze=False,
                             sharey=True)  # fmt: skip
    threshold = summary["criterion"]["success_rate"]
    for ax, label in zip(axes[0], maps, strict=True):
        runs = [r for r in summary["runs"] if r["map"] == label]
        learned = [p[0] for r in runs if r["kind"] != "baseline" for p in r["curve"] if p[0] > 0]
        lo, hi = (min(learned), max(learned)) if learned else (1.0, 10.0)
        grid = np.geomspace(lo, max(hi, lo * 1.01), 400)
        for name in names:
            mine = [r for r in runs if r["contender"] == name]
            if not mine:
                continue
            if kinds[name] == "baseline":
                ax.axhline(mine[0]["success_rate"], color=colours[name], ls="--", lw=1.2,
                           label=f"{name} (knows the map)")  # fmt: skip
                continue
            values = np.vstack([_curve_on(grid, r) for r in mine])
            seen = np.isfinite(values).any(axis=0)
            if not seen.any():
                continue
            med, low, high = (np.full(grid.shape, np.nan) for _ in range(3))
            cols = values[:, seen]
            med[seen] = np.nanmedian(cols, axis=0)
            low[seen], high[seen] = np.nanmin(cols, axis=0), np.nanmax(cols, axis=0)
            ax.plot(grid, med, color=colours[name], lw=1.6, label=f"{name} ({len(mine)} seeds)")
            ax.fill_between(grid, low, high, color=colours[name], alpha=0.18, lw=0)
        ax.axhline(threshold, color="0.3", ls=":", lw=1)
        ax.set_xscale("log")
        ax.set_ylim(-0.02, 1.02)
        ax.set_title(label)
        ax.set_xlabel("environment steps (learning steps for our learner)")
        ax.grid(alpha=0.3, which="both")
    axes[0][0].set_ylabel("success rate of the greedy evaluation")
    axes[0][-1].legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
