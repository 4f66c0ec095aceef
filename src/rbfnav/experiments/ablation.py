"""Ablations: named variants of the learner, each run to a criterion on several maps and seeds.

    maps: [paper-fig3, paper-fig4, path/to/map.yaml]   # built-in names or paths (relative to the spec)
    seeds: 20                                           # a count (0..19) or a list
    base: fast                                          # optional: a preset the variants start from
                                                        # (or preset: fast; a variant may name its own)
    criterion: {success_rate: 0.98, path_ratio_median: 1.12, max_episodes: 100}  # over v2
    variants:                                           # name -> parameters over the base
      fast: {}
      no-dyna: {dyna: "off"}

Every (map, variant, seed) job trains until the criterion is met (or
``max_episodes``), then evaluates the learner as it stopped from the
criterion's 100 starts in full, with clearance. ``results.csv`` has a row per
job, ``summary.md`` a row per (map, variant).
"""

from __future__ import annotations

import csv
import io
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..config import Config, from_mapping, load_preset
from ..errors import ConfigError
from ..files import atomic_write
from ..maps import load_ref
from ..maps.world import World
from . import report
from .protocol import (
    Criterion,
    criterion_from,
    finite_median,
    learner_evaluation,
    median_none_as_inf,
    run_to_criterion,
    summarise,
)
from .study import Study, run_study
from .sweep import read_spec, spec_maps, spec_seeds

_KEYS = {"maps", "seeds", "base", "preset", "criterion", "variants"}
COLUMNS = (
    "map",
    "variant",
    "seed",
    "episodes_to_criterion",
    "met_before_learning",
    "learning_steps_to_criterion",
    "episodes",
    "learning_steps",
    "success_rate",
    "path_ratio_median",
    "path_ratio_p90",
    "contacts_per_rollout",
    "min_clearance",
    "path_clearance",
    "train_seconds",
)
#: Metres from the start after which ``path_clearance`` counts.
AWAY_FROM_START = 0.5


@dataclass(frozen=True)
class AblationSpec:
    """A parsed ablation: maps, seeds, the criterion and the variants' configurations."""

    maps: list[tuple[str, World, dict]]
    seeds: list[int]
    criterion: Criterion
    variants: dict[str, Config]


def load_ablation(path: str | Path, seeds: int | None = None) -> AblationSpec:
    """Read and check an ablation spec (see the module docstring); ``seeds`` overrides its count."""
    path = Path(path)
    src = str(path)
    data = read_spec(path, _KEYS, ("maps", "variants"))
    if not isinstance(data["variants"], dict) or not data["variants"]:
        raise ConfigError("expected a mapping of name -> parameters", source=src, field="variants")
    seed_list = spec_seeds(seeds if seeds is not None else data.get("seeds", 20), src)
    if data.get("base") and data.get("preset"):
        raise ConfigError("give the variants' preset as 'preset' or 'base', not both", source=src)
    named = data.get("preset") or data.get("base")
    base = load_preset(str(named)) if named else Config()
    crit = data.get("criterion") or {}
    if not isinstance(crit, dict):
        raise ConfigError("'criterion' must be a mapping", source=src)
    try:
        criterion = criterion_from(crit)
    except (TypeError, ValueError) as exc:
        raise ConfigError(f"bad criterion: {exc}", source=src) from None
    variants = {}
    for name, params in data["variants"].items():
        variants[str(name)] = from_mapping(params or {}, base, source=f"{src}: variant {name}")
    return AblationSpec(spec_maps(data["maps"], path), seed_list, criterion, variants)


def _run_job(job: dict) -> dict:
    """One (map, variant, seed) run to the criterion and a full evaluation of where it stopped."""
    world = load_ref(job["map_ref"])
    config = from_mapping(job["config"])
    criterion = criterion_from(job["criterion"])
    r = run_to_criterion(world, config, job["seed"], criterion)
    full = learner_evaluation(r.learner, criterion, keep_paths=True)
    ev = full.summary()
    # the body's least clearance once the robot is AWAY_FROM_START metres from its start (a start
    # may lie closer to an obstacle than any path would go)
    away = [
        float(world.clearance(p[far, 0], p[far, 1]).min())
        for p in full.paths
        if (far := np.hypot(p[:, 0] - p[0, 0], p[:, 1] - p[0, 1]) > AWAY_FROM_START).any()
    ]
    return {
        "map": job["map"],
        "variant": job["variant"],
        "seed": job["seed"],
        "episodes_to_criterion": r.episodes_to_criterion,
        "met_before_learning": r.met_before_learning,
        "learning_steps_to_criterion": r.learning_steps_to_criterion,
        "episodes": r.episodes,
        "learning_steps": r.learning_steps,
        "success_rate": ev["success_rate"],
        "path_ratio_median": ev["path_ratio_median"],
        "path_ratio_p90": ev["path_ratio_p90"],
        "contacts_per_rollout": ev["contacts_per_rollout"],
        "min_clearance": ev["min_clearance"],  # the body's, as every clearance (evaluation.py)
        "path_clearance": min(away) - config.robot_radius if away else None,
        "train_seconds": r.seconds,
    }


def jobs_of(spec: AblationSpec) -> list[dict]:
    """The jobs in a fixed order: map, variant, seed."""
    return [
        {
            "map": name,
            "map_ref": ref,
            "variant": v,
            "config": cfg.to_dict(),
            "seed": s,
            "criterion": spec.criterion.to_dict(),
        }
        for name, _, ref in spec.maps
        for v, cfg in spec.variants.items()
        for s in spec.seeds
    ]


def summarise_rows(rows: list[dict]) -> list[dict]:
    """One summary per (map, variant), in the rows' order."""
    cells: dict[tuple[str, str], list[dict]] = {}
    for r in rows:
        cells.setdefault((r["map"], r["variant"]), []).append(r)
    out = []
    for (m, v), rs in cells.items():
        ep = summarise([r["episodes_to_criterion"] for r in rs])
        steps = summarise([r["learning_steps_to_criterion"] for r in rs])
        clear = [r["min_clearance"] for r in rs if r["min_clearance"] is not None]
        away = [r["path_clearance"] for r in rs if r["path_clearance"] is not None]
        out.append(
            {
                "map": m,
                "variant": v,
                "seeds": len(rs),
                "reached": sum(r["episodes_to_criterion"] is not None for r in rs),
                "episodes_median": ep["median"],
                "episodes_q1": ep["q1"],
                "episodes_q3": ep["q3"],
                "learning_steps_median": steps["median"],
                "success_rate_median": finite_median([r["success_rate"] for r in rs]),
                "success_rate_min": min(r["success_rate"] for r in rs),
                "path_ratio_median": finite_median([r["path_ratio_median"] for r in rs]),
                "path_ratio_p90": median_none_as_inf([r.get("path_ratio_p90") for r in rs]),
                "contacts_per_rollout": finite_median([r.get("contacts_per_rollout") for r in rs]),
                "met_before_learning": sum(bool(r.get("met_before_learning")) for r in rs),
                "min_clearance": min(clear) if clear else None,
                "path_clearance": min(away) if away else None,
                "seconds_median": finite_median([r["train_seconds"] for r in rs]),
            }
        )
    return out


#: The columns of the ablation's table.
HEAD = (
    "map",
    "variant",
    "reached (met before learning)",
    "episodes to criterion, median [IQR]",
    "learning steps to criterion",
    "success (median / worst)",
    "path ratio",
    "p90 path ratio",
    "contacts per rollout",
    "clearance, body to obstacle (path / away from start)",
    "seconds",
)


def _row(c: dict) -> str:
    """One (map, variant) cell of the ablation as a table row."""
    q = report.episodes
    cells = [
        c["map"],
        c["variant"],
        f"{c['reached']}/{c['seeds']} ({c.get('met_before_learning', 0)})",
        f"{q(c['episodes_median'])} [{q(c['episodes_q1'])}, {q(c['episodes_q3'])}]",
        q(c["learning_steps_median"]),
        f"{report.fixed(c['success_rate_median'])} / {report.fixed(c['success_rate_min'])}",
        report.fixed(c["path_ratio_median"], 3),
        report.or_inf(c.get("path_ratio_p90"), 3),
        report.fixed(c.get("contacts_per_rollout")),
        f"{report.fixed(c['min_clearance'], 3)} / {report.fixed(c['path_clearance'], 3)}",
        report.fixed(c["seconds_median"], 1),
    ]
    return report.table(HEAD, [cells])[2]


def summary_markdown(cells: list[dict], criterion: Criterion, command: str) -> str:
    """The ablation table: one row per (map, variant)."""
    crit = criterion
    p90 = (
        f", its 90th percentile <= {crit.path_ratio_p90}" if crit.path_ratio_p90 is not None else ""
    )
    lines = [
        f"Criterion {crit.name}: success rate >= {crit.success_rate} and median path ratio <= "
        f"{crit.path_ratio_median}{p90}"
        + (" (failures as +inf)" if crit.failures_in_quantiles else " (over successes)")
        + f" over {crit.eval_starts} seeded {crit.starts} starts (path ratios against the "
        f"{crit.optimum}'s geodesic), evaluated every {crit.eval_every} episodes"
        + (" and before training" if crit.untrained else "")
        + f", at most {crit.max_episodes} episodes. "
        "Success, path ratios, contacts and clearance: a full evaluation of the learner where it "
        "stopped (medians over seeds; the path ratio median over successful rollouts, the p90 "
        "with failures as inf; contacts: reflexes and bypasses per rollout). Clearance: the least body-to-obstacle distance over all runs and "
        f"rollouts, in metres, over whole paths and over the parts more than {AWAY_FROM_START} m "
        "from the start (a start may lie closer to an obstacle than the path then goes).",
        "",
        f"Command: `{command}`",
        "",
        *report.table(HEAD, [])[:2],
    ]
    lines += [_row(c) for c in cells]
    lines += uninformative_maps(cells)
    return "\n".join(lines) + "\n"


def uninformative_maps(cells: list[dict]) -> list[str]:
    """A paragraph per map on which every variant met the criterion before learning on every
    seed: there the table tells the variants apart by nothing but time."""
    maps = dict.fromkeys(c["map"] for c in cells)
    blind = [
        m
        for m in maps
        if all(c["met_before_learning"] == c["seeds"] for c in cells if c["map"] == m)
    ]
    return (
        [
            "",
            *(
                f"**{m} tells the variants apart by nothing:** every variant met the criterion before "
                "learning, on every seed, so its episodes to criterion are all 0 and its figures are "
                "the untrained policy's. Judge the variants on a map whose untrained policy fails the "
                "criterion (`rbfnav maps` says it for the library's default learner)."
                for m in blind
            ),
        ]
        if blind
        else []
    )


def ablate(
    spec: AblationSpec,
    out: Path,
    command: str,
    *,
    backend: str = "local",
    n_jobs: int | None = None,
    address: str | None = None,
    progress_bar: bool = True,
    resume: bool = False,
    options: dict | None = None,
) -> list[dict]:
    """Run every job of ``spec``; write results.csv, summary.json and summary.md into ``out``
    (``options``: the command's, kept in the journal for a resume).

    Each finished job is written to ``out/jobs.jsonl`` as it lands; ``resume`` runs only the
    jobs it lacks (:mod:`rbfnav.experiments.journal`).
    """
    rows = run_study(
        Study("ablation", jobs_of(spec), _run_job, desc="ablation", options=options),
        out,
        resume=resume,
        backend=backend,
        n_jobs=n_jobs,
        address=address,
        progress_bar=progress_bar,
    )
    cells = summarise_rows(rows)
    out.mkdir(parents=True, exist_ok=True)
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=COLUMNS, lineterminator="\n")
    w.writeheader()
    for r in rows:
        w.writerow({k: ("" if r[k] is None else r[k]) for k in COLUMNS})
    atomic_write(out / "results.csv", lambda f: f.write(buf.getvalue().encode()))
    doc = {
        "criterion": spec.criterion.to_dict(),
        "command": command,
        "cells": cells,
        "variants": {k: v.to_dict() for k, v in spec.variants.items()},
    }
    atomic_write(out / "summary.json", lambda f: f.write(json.dumps(doc, indent=1).encode()))
    md = summary_markdown(cells, spec.criterion, command)
    atomic_write(out / "summary.md", lambda f: f.write(md.encode()))
    return cells
