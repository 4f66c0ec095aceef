"""Why the paper reading unlearns paper-fig3: one choice of the reading at a time, seed 0.

    python benchmarks/reading_diagnosis.py [--map paper-fig3] [--episodes 200] [--seed 0]

Trains the basic learner of the reading `paper` and of `paper` with one choice changed (the width
of `wide-rbf`, the scale of `optimistic-init`, the old target-neuron tie), and prints the full
greedy evaluation (criterion v2's 100 blocked starts, failures as inf) every quarter of the
episodes: success rate / median path ratio / 90th percentile.
"""

from __future__ import annotations

import argparse

from rbfnav import TDLearner, load_map
from rbfnav.experiments.protocol import Criterion, criterion_starts, full_evaluation
from rbfnav.experiments.readings import load_reading

CHANGES = {
    "paper": {},
    "paper, sigma 0.5 (wide-rbf)": {"sigma": 0.5},
    "paper, scale 1 (optimistic-init)": {"init_scale": 1.0},
    "paper, nearest_tie grid": {"nearest_tie": "grid"},
}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--map", default="paper-fig3")
    p.add_argument("--episodes", type=int, default=200)
    p.add_argument("--seed", type=int, default=0)
    args = p.parse_args()
    world = load_map(args.map)
    crit = Criterion()
    paper = load_reading("paper").config()
    quarter = max(1, args.episodes // 4)
    marks = list(range(0, args.episodes + 1, quarter))
    print("| learner | " + " | ".join(f"after {m} episodes" for m in marks) + " |")
    print("|---|" + "---|" * len(marks))
    for name, change in CHANGES.items():
        config = paper.replace(**change)
        learner = TDLearner(world, config, seed=args.seed)
        starts = criterion_starts(world, config, crit)
        cells = []
        for m in marks:
            learner.learn(m - learner.episodes_done)
            ev = full_evaluation(world, learner.prbf, config, crit, starts, clearance=False)
            cells.append(
                f"{ev.success_rate:.2f} / {ev.path_ratio_quantile(0.5):.2f} / "
                f"{ev.path_ratio_p90:.2f}"
            )
        print(f"| {name} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
