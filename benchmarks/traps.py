"""Traps for the map-free learners: the fast preset and the freespace replanner, side by side.

    python benchmarks/traps.py [MAP ...] [--seeds 3] [--episodes 30]

For each map (default: benchmarks/maps/narrow-door.yaml, depot, tb3-world) and seed: the episodes
the `fast` preset needs to meet criterion v2, evaluated after every episode (at most --episodes),
and a full evaluation where it stopped; then the replanner (`rbfnav.replanner`) after the same
number of driving episodes from seeded uniform starts (memory kept). Prints a markdown table:
success / median / 90th-percentile path ratio (failures as inf).
"""

from __future__ import annotations

import argparse
from dataclasses import replace
from pathlib import Path

import numpy as np

from rbfnav import load_map
from rbfnav.config import load_preset
from rbfnav.evaluation import drive_planner, evaluate_planner
from rbfnav.experiments.protocol import (
    Criterion,
    criterion_starts,
    full_evaluation,
    run_to_criterion,
)
from rbfnav.replanner import Replanner
from rbfnav.sim import Simulation
from rbfnav.starts import FreeSpace

HERE = Path(__file__).parent


def _fmt(ev) -> str:
    return f"{ev.success_rate:.2f} / {ev.path_ratio_quantile(0.5):.2f} / {ev.path_ratio_p90:.2f}"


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
    print(
        "| map | seed | fast: episodes to v2 | fast: where it stopped | replanner after as many episodes |"
    )
    print("|---|---|---|---|---|")
    for spec in args.maps:
        world = load_map(spec)
        starts = criterion_starts(world, config, crit)
        for seed in range(args.seeds):
            run = run_to_criterion(
                world, config, seed, replace(crit, eval_every=1, max_episodes=args.episodes)
            )
            ev = full_evaluation(world, run.learner.prbf, config, crit, starts, clearance=False)
            episodes = run.episodes_to_criterion
            planner = Replanner(world, config)
            sim = Simulation(world, config)
            free = FreeSpace(world, config.robot_radius)
            rng = np.random.default_rng([seed, 0x91A7])
            for _ in range(run.episodes):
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
            met = "not met" if episodes is None else str(episodes)
            print(
                f"| {world.name} | {seed} | {met} | {_fmt(ev)} | {_fmt(rp)} ({run.episodes} episodes) |"
            )


if __name__ == "__main__":
    main()
