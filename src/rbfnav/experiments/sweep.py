"""Parameter sweeps: a small YAML grid of (map, configuration, seed) jobs, run in parallel.

    maps: [paper-fig3, path/to/map.yaml]   # built-in names or paths (relative to the spec)
    seeds: [1, 2, 3]                        # a list, or a count (seeds: 20 means 0..19)
    episodes: 200
    grid:                                   # optional: parameter -> values, all combinations
      eta: [0.05, 0.1]
      negative_reward: [0.0, 0.0001]
    config: {bypass: random}                # optional: fixed parameters for every job
    eval_starts: 100                        # optional
    eval_seed: 0                            # optional

Each job trains for ``episodes`` episodes and then runs the greedy evaluation.
``results.csv`` has one row per job; ``summary.md`` aggregates each cell (map
x grid point) over seeds: mean, median and a 95% confidence interval.
"""

from __future__ import annotations

import csv
import io
import itertools
import math
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from ..config import from_mapping
from ..errors import ConfigError
from ..files import atomic_write
from ..learning.learner import TDLearner
from ..maps import load_map, load_ref, map_ref
from ..maps.world import World
from ..policy.evaluation import evaluate
from . import report
from .study import Study, run_study

_KEYS = {"maps", "seeds", "episodes", "grid", "config", "eval_starts", "eval_seed"}
METRICS = (
    "episodes",
    "success_rate",
    "path_ratio_median",
    "path_ratio_mean",
    "min_clearance",
    "train_steps",
    "train_success_rate",
)
TIMINGS = ("train_seconds", "eval_seconds")


@dataclass(frozen=True)
class Spec:
    """A parsed sweep: maps, seeds, the grid and the evaluation."""

    maps: list[tuple[str, World, dict]]
    seeds: list[int]
    episodes: int
    grid: dict[str, list[Any]]
    base: dict[str, Any]
    eval_starts: int = 100
    eval_seed: int = 0

    def points(self) -> list[dict[str, Any]]:
        """Every combination of the grid's values."""
        names = list(self.grid)
        return [
            dict(zip(names, values, strict=True))
            for values in itertools.product(*self.grid.values())
        ]


def _int(value: Any, source: str, field: str, least: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < least:
        raise ConfigError(
            f"expected an integer >= {least}, got {value!r}", source=source, field=field
        )
    return value


def read_spec(path: Path, keys: set[str], required: tuple[str, ...]) -> dict[str, Any]:
    """A spec file's mapping, with only ``keys`` and every ``required`` key (else ConfigError)."""
    src = str(path)
    try:
        data = yaml.safe_load(path.read_text())
    except OSError as exc:
        raise ConfigError(f"cannot read: {exc.strerror or exc}", source=src) from None
    except yaml.YAMLError as exc:
        raise ConfigError(f"malformed YAML: {getattr(exc, 'problem', exc)}", source=src) from None
    if not isinstance(data, dict):
        raise ConfigError(f"expected a mapping with keys {', '.join(required)}", source=src)
    unknown = set(map(str, data)) - keys
    if unknown:
        raise ConfigError(f"unknown key(s): {', '.join(sorted(unknown))}", source=src)
    for key in required:
        if key not in data:
            raise ConfigError("missing required key", source=src, field=key)
    return data


def spec_maps(value: Any, path: Path) -> list[tuple[str, World, dict]]:
    """A spec's ``maps``: built-in names or paths relative to the spec file, each loaded, with
    the reference its jobs carry (:func:`rbfnav.maps.map_ref`)."""
    src = str(path)
    if not isinstance(value, list) or not value:
        raise ConfigError("expected a non-empty list of maps", source=src, field="maps")
    maps = []
    for m in value:
        if not isinstance(m, str):
            raise ConfigError(f"expected a map name or path, got {m!r}", source=src, field="maps")
        candidate = path.parent / m
        file = candidate if candidate.exists() else None
        world = load_map(file or m)
        maps.append((m, world, map_ref(m, world, file)))
    return maps


def spec_seeds(value: Any, src: str) -> list[int]:
    """A spec's ``seeds``: a count N (0..N-1) or a non-empty list of seeds."""
    if isinstance(value, int) and not isinstance(value, bool):
        return list(range(_int(value, src, "seeds", 1)))
    if isinstance(value, list) and value:
        return [_int(s, src, "seeds", 0) for s in value]
    raise ConfigError("expected a count or a non-empty list of seeds", source=src, field="seeds")


def load_spec(path: str | Path) -> Spec:
    """Read and check a sweep spec; every configuration it makes is validated before anything runs."""
    path = Path(path)
    src = str(path)
    data = read_spec(path, _KEYS, ("maps", "seeds", "episodes"))
    maps = spec_maps(data["maps"], path)
    seeds = spec_seeds(data["seeds"], src)
    grid = data.get("grid") or {}
    if not isinstance(grid, dict) or not all(isinstance(v, list) and v for v in grid.values()):
        raise ConfigError(
            "expected a mapping of parameter -> non-empty list", source=src, field="grid"
        )
    base = data.get("config") or {}
    if not isinstance(base, dict):
        raise ConfigError("expected a mapping of parameters", source=src, field="config")
    spec = Spec(
        maps,
        seeds,
        _int(data["episodes"], src, "episodes", 1),
        {str(k): v for k, v in grid.items()},
        base,
        _int(data.get("eval_starts", 100), src, "eval_starts", 1),
        _int(data.get("eval_seed", 0), src, "eval_seed", 0),
    )
    for point in spec.points():
        from_mapping({**base, **point}, source=src)
    return spec


def _run_job(job: dict) -> dict:
    """Train one (map, configuration, seed) job and evaluate it; the row of results.csv."""
    world = load_ref(job["map_ref"])
    config = from_mapping(job["config"])
    t0 = time.perf_counter()
    learner = TDLearner(world, config, seed=job["seed"])
    records = learner.learn(job["episodes"])
    t1 = time.perf_counter()
    ev = evaluate(
        world,
        learner.prbf,
        config,
        job["eval_starts"],
        job["eval_seed"],
        keep_paths=False,
        memory=learner.sim.memory.evidence,
    )
    s = ev.summary()
    row = {"map": job["map"], "seed": job["seed"], **job["point"]}
    row.update(
        {
            "episodes": job["episodes"],
            "success_rate": s["success_rate"],
            "path_ratio_median": s["path_ratio_median"],
            "path_ratio_mean": s["path_ratio_mean"],
            "min_clearance": s["min_clearance"],
            "train_steps": sum(r.steps for r in records),
            "train_success_rate": float(np.mean([r.success for r in records])),
            "train_seconds": t1 - t0,
            "eval_seconds": time.perf_counter() - t1,
        }
    )
    return row


def jobs_of(spec: Spec) -> list[dict]:
    """The sweep's jobs, in a fixed order: map, then grid point, then seed."""
    out = []
    for name, _, ref in spec.maps:
        for point in spec.points():
            for seed in spec.seeds:
                out.append(
                    {
                        "map": name,
                        "map_ref": ref,
                        "point": point,
                        "config": {**spec.base, **point},
                        "seed": seed,
                        "episodes": spec.episodes,
                        "eval_starts": spec.eval_starts,
                        "eval_seed": spec.eval_seed,
                    }
                )
    return out


def _cell(value: Any) -> str:
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return ""
    return repr(value) if isinstance(value, float) else str(value)


def results_csv(rows: list[dict], params: list[str]) -> str:
    """The rows as CSV text: map, seed, the grid's parameters, the metrics, the timings."""
    columns = ["map", "seed", *params, *METRICS, *TIMINGS]
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(columns)
    for row in rows:
        w.writerow([_cell(row.get(c)) for c in columns])
    return buf.getvalue()


#: Resamples of the bootstrap interval.
BOOTSTRAP = 10_000


def _ci(values: list[float]) -> tuple[float, float, float | None, float | None]:
    """Mean, median and a 95 % bootstrap percentile interval of the mean over the values.

    The interval resamples the values themselves (seeded, so the same values give the same
    interval), so it never leaves their range: a rate's interval stays within [0, 1]. With
    fewer than two values there is no interval (None, None).
    """
    a = np.asarray(values, dtype=float)
    mean, median = float(a.mean()), float(np.median(a))
    if a.size < 2:
        return mean, median, None, None
    rng = np.random.default_rng(0)
    means = a[rng.integers(0, a.size, size=(BOOTSTRAP, a.size))].mean(axis=1)
    lo, hi = np.percentile(means, [2.5, 97.5])
    return mean, median, float(lo), float(hi)


def _statistics(vals: list[float]) -> list[str]:
    """Mean, median, 95% CI and count of one metric over a cell's seeds, as table cells."""
    if not vals:
        return [report.MISSING] * 3 + ["0"]
    mean, median, lo, hi = _ci(vals)
    ci = f"{report.MISSING} (one value)" if lo is None else f"[{lo:.3f}, {hi:.3f}]"
    return [report.fixed(mean, 3), report.fixed(median, 3), ci, str(len(vals))]


def summary_markdown(rows: list[dict], params: list[str], command: str) -> str:
    """Each cell (map x grid point) over seeds: mean, median and 95% CI of the main metrics."""
    lines = ["# Sweep summary", "", f"Made by `{command}`.", ""]
    head = ["map", *params, "seeds"]
    for m in ("success_rate", "path_ratio_median"):
        head += [f"{m} mean", "median", "95% CI", "n"]
    cells: dict[tuple, list[dict]] = {}
    for r in rows:
        cells.setdefault((r["map"], *(repr(r[p]) for p in params)), []).append(r)
    table = []
    for key, rs in cells.items():
        out = [key[0], *(str(rs[0][p]) for p in params), str(len(rs))]
        for m in ("success_rate", "path_ratio_median"):
            out += _statistics([r[m] for r in rs if r[m] is not None and math.isfinite(r[m])])
        table.append(out)
    lines += report.table(head, table)
    lines += [
        "",
        "The path ratio is over each job's successful rollouts; a job with none is left out "
        "of that column's statistics, and *n* counts the values each statistic is over. The 95% "
        "CI is a bootstrap percentile interval of the mean over those values (10,000 seeded "
        "resamples), so it stays within their range: within [0, 1] for the success rate.",
    ]
    return "\n".join(lines) + "\n"


def sweep(
    spec_path: str | Path,
    out: str | Path,
    *,
    backend: str = "local",
    n_jobs: int | None = None,
    address: str | None = None,
    progress_bar: bool = True,
    command: str = "rbfnav sweep",
    resume: bool = False,
    options: dict | None = None,
) -> list[dict]:
    """Run a sweep and write ``results.csv`` and ``summary.md`` into ``out`` (``options``: the
    command's, kept in the journal for a resume).

    Each finished job is written to ``out/jobs.jsonl`` as it lands; ``resume`` runs only the
    jobs it lacks (:mod:`rbfnav.experiments.journal`).
    """
    spec = load_spec(spec_path)
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise ConfigError("exists and is not a folder", source=str(out))
    jobs = jobs_of(spec)
    rows = run_study(
        Study("sweep", jobs, _run_job, desc="sweeping", options=options),
        out,
        resume=resume,
        backend=backend,
        n_jobs=n_jobs,
        address=address,
        progress_bar=progress_bar,
    )
    params = list(spec.grid)
    out.mkdir(parents=True, exist_ok=True)
    atomic_write(out / "results.csv", lambda f: f.write(results_csv(rows, params).encode()))
    atomic_write(
        out / "summary.md", lambda f: f.write(summary_markdown(rows, params, command).encode())
    )
    return rows
