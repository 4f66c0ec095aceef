"""Traps for the map-free learners: the fast preset, before and with its two fixes, and the
freespace replanner, side by side.

    python benchmarks/traps.py [MAP ...] [--seeds 3] [--episodes 30]

For each map (default: benchmarks/maps/narrow-door.yaml, depot, tb3-world) and seed: the episodes
the `fast` preset needs to meet criterion v2, evaluated after every episode (at most --episodes),
and a full evaluation where it stopped, without its two fixes for narrow passages (Dyna's margin
cut, no stall rule: the preset until they joined it) and with them (the preset: `plan_margin:
graded`, `stall_window: 6`); then the replanner (`rbfnav.planners.replanner`) after as many driving
episodes as the preset ran, from seeded uniform starts (memory kept). Prints a markdown table:
episodes to criterion, and success / median / 90th-percentile path ratio (failures as inf).
"""

from __future__ import annotations

import argparse
from dataclasses import replace
from pathlib import Path

import numpy as np

from rbfnav import load_map
from rbfnav.config import load_preset
from rbfnav.experiments.protocol import (
    Criterion,
    criterion_starts,
    learner_evaluation,
    run_to_criterion,
)
from rbfnav.maps.starts import FreeSpace
from rbfnav.planners.replanner import Replanner
from rbfnav.policy.evaluation import drive_planner, evaluate_planner
from rbfnav.sim import Simulation

HERE = Path(__file__).parent


def _fmt(ev) -> str:
    return f"{ev.success_rate:.2f} / {ev.path_ratio_quantile(0.5):.2f} / {ev.path_ratio_p90:.2f}"


def _met(episodes: int | None) -> str:
    return "not met" if episodes is None else str(episodes)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument(
        "maps", nargs="*", default=[str(HERE / "maps/narrow-door.yaml"), "depot", "tb3-world"]
    )
    p.add_argument("--seeds", type=int, default=3)
    p.add_argument("--episodes", type=int, default=30)
    args = p.parse_args()
    crit = Criterion()
    config = load_preset("fast")
    before = config.replace(plan_margin="cut", stall_window=0)
    print(
        "| map | seed | before the fixes: episodes to v2 | before: where it stopped "
        "| fast: episodes to v2 | fast: where it stopped | replanner after as many episodes "
        "as fast |"
    )
    print("|---|---|---|---|---|---|---|")
    for spec in args.maps:
        world = load_map(spec)
        starts = criterion_starts(world, config, crit)
        for seed in range(args.seeds):
            runs = [
                run_to_criterion(
                    world, c, seed, replace(crit, eval_every=1, max_episodes=args.episodes)
                )
                for c in (before, config)
            ]
            evs = [learner_evaluation(r.learner, crit, starts, clearance=False) for r in runs]
            planner = Replanner(world, config)
            sim = Simulation(world, config)
            free = FreeSpace(world, config.robot_radius)
            rng = np.random.default_rng([seed, 0x91A7])
            for _ in range(runs[1].episodes):
                drive_planner(sim, planner, free.sample(rng), rng)
            rp = evaluate_planner(
                world,
                config,
                planner.frozen(),
                starts,
                crit.eval_seed,
                keep_paths=False,
                clearance=False,
            )
            cells = [
                f"{_met(r.episodes_to_criterion)} | {_fmt(e)}"
                for r, e in zip(runs, evs, strict=True)
            ]
            print(
                f"| {world.name} | {seed} | {cells[0]} | {cells[1]} | {_fmt(rp)} "
                f"({runs[1].episodes} episodes) |"
            )


if __name__ == "__main__":
    main()
