"""The fast preset's targets of the issue on real maps: criterion v2 in a median of at most 3
episodes over 20 seeds, success >= 0.99 and median path ratio <= 1.08, on every map.

    python benchmarks/targets.py [--seeds 20] [--jobs 2] [--out DIR] [--set FIELD=VALUE ...] [MAP ...]

Maps (default): the built-in paper maps, paper-fig6-traps, the real maps depot and tb3-world,
benchmarks/maps/narrow-door.yaml, and the fresh maps of rbfnav.maps.generate (layout 0, written
into DIR/maps). Per map and seed: `run_to_criterion` with the preset, evaluated after every
episode (at most 30), then a full evaluation from the 100 blocked starts where it stopped and
another after 10 training episodes in all (the same learner trained on).
`--set` changes fields of the preset (YAML values: `--set stall_window=3`), to measure a change
of the preset against the targets before it is made. Prints a markdown table and writes
DIR/targets.json (every run) and DIR/targets.md.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

from rbfnav import load_map
from rbfnav.config import Config, from_mapping, load_preset
from rbfnav.config.yamlfile import key_values
from rbfnav.errors import RbfnavError
from rbfnav.experiments.protocol import (
    Criterion,
    learner_evaluation,
    median_none_as_inf,
    run_to_criterion,
)
from rbfnav.maps import generate as fresh_maps

HERE = Path(__file__).parent

BUILTIN = ["paper-fig3", "paper-fig4", "paper-fig5", "paper-fig6", "paper-fig6-traps"]
REAL = ["depot", "tb3-world"]
CRITERION = Criterion(eval_every=1, max_episodes=30)
#: The issue's targets.
EPISODES, SUCCESS, MEDIAN = 3, 0.99, 1.08
#: Training episodes of the second evaluation.
AFTER = 10


def preset(changes: dict) -> Config:
    """The fast preset with ``changes`` (fields and values) applied and checked."""
    return from_mapping(changes, load_preset("fast"), source="--set")


def job(spec: tuple[str, int, dict]) -> dict:
    """One map and seed: episodes to v2 and the full evaluation where the run stopped."""
    path, seed, changes = spec
    world = load_map(path)
    config = preset(changes)
    t0 = time.perf_counter()
    run = run_to_criterion(world, config, seed=seed, criterion=CRITERION)
    row = {"map": path, "seed": seed, "episodes_to_criterion": run.episodes_to_criterion}
    for when in ("", "_10"):
        if when:  # trained on to 10 episodes in all
            run.learner.learn(max(0, AFTER - run.learner.episodes_done))
        ev = learner_evaluation(run.learner, CRITERION, clearance=False)
        c = CRITERION.judge(ev)
        row[f"success{when}"] = ev.success_rate
        row[f"path_ratio_median{when}"] = c.path_ratio_median
        row[f"path_ratio_p90{when}"] = c.path_ratio_p90
    row["seconds"] = time.perf_counter() - t0
    return row


def _num(v: float | None) -> str:
    return "inf" if v is None else f"{v:.3f}"


def table(rows: list[dict], labels: dict[str, str]) -> str:
    """Per map: episodes to criterion (median, not reached as inf), success and path ratios
    (medians over seeds of the full evaluations where each run stopped, and after 10 episodes),
    and the targets (the success and path ratio ones judged after 10 episodes)."""
    out = [
        "| map | seeds | reached | median episodes to v2 | max | at v2: median success / path "
        "ratio | after 10 episodes: median success | min success | median path ratio | median "
        "p90 | targets (<= 3 episodes, >= 0.99, <= 1.08) |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for path, label in labels.items():
        mine = [r for r in rows if r["map"] == path]
        eps = [r["episodes_to_criterion"] for r in mine]
        reached = [e for e in eps if e is not None]
        med_eps = median_none_as_inf(eps)
        at_success = float(np.median([r["success"] for r in mine]))
        at_ratio = median_none_as_inf([r["path_ratio_median"] for r in mine])
        success = float(np.median([r["success_10"] for r in mine]))
        ratio = median_none_as_inf([r["path_ratio_median_10"] for r in mine])
        p90 = median_none_as_inf([r["path_ratio_p90_10"] for r in mine])
        ok = [
            med_eps is not None and med_eps <= EPISODES,
            success >= SUCCESS,
            ratio is not None and ratio <= MEDIAN,
        ]
        verdict = ", ".join(("met" if o else "not met") for o in ok)
        out.append(
            f"| {label} | {len(mine)} | {len(reached)} | "
            f"{'inf' if med_eps is None else f'{med_eps:g}'} | "
            f"{max(reached) if len(reached) == len(eps) else 'not reached'} | "
            f"{at_success:.2f} / {_num(at_ratio)} | {success:.2f} | "
            f"{min(r['success_10'] for r in mine):.2f} | {_num(ratio)} | {_num(p90)} | {verdict} |"
        )
    return "\n".join(out) + "\n"


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("maps", nargs="*", help="maps (default: see above)")
    p.add_argument("--seeds", type=int, default=20)
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument("--out", default="results/targets")
    p.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="FIELD=VALUE",
        help="change a field of the preset (repeatable)",
    )
    args = p.parse_args()
    try:
        changes = key_values(args.set)
        preset(changes)
    except RbfnavError as exc:
        p.error(str(exc))
    out = Path(args.out)
    (out / "maps").mkdir(parents=True, exist_ok=True)
    if args.maps:
        labels = {m: Path(m).stem if m.endswith(".yaml") else m for m in args.maps}
    else:
        labels = {m: m for m in BUILTIN + REAL}
        labels[str(HERE / "maps/narrow-door.yaml")] = "narrow-door"
        for make in fresh_maps.MAKERS:
            path = make(out / "maps", seed=0)
            labels[str(path)] = f"fresh: {path.stem}"
    specs = [(m, s, changes) for m in labels for s in range(args.seeds)]
    t0 = time.perf_counter()
    with ProcessPoolExecutor(args.jobs) as pool:
        rows = list(pool.map(job, specs))
    text = table(rows, labels)
    print(text)
    print(f"{len(rows)} runs in {time.perf_counter() - t0:.0f} s with {args.jobs} jobs")
    for r in rows:  # no machine paths in what is kept
        r["map"] = labels[r["map"]]
    (out / "targets.json").write_text(json.dumps(rows, indent=1) + "\n")
    (out / "targets.md").write_text(text)
    return 0 if all(math.isfinite(r["seconds"]) for r in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
