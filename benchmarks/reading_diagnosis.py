"""Why the grid-dip reading unlearns paper-fig3: one choice of the reading at a time, seed 0.

    python benchmarks/reading_diagnosis.py [--reading grid-dip] [--map paper-fig3]
        [--episodes 200] [--seed 0]

Trains the basic learner of a reading (`grid-dip` by default: the paper reading before the
correction of V at the target) and of that reading with one choice changed (the disc at r, which
makes it the `paper` reading; the width of `wide-rbf`; the scale of `optimistic-init`; the old
target-neuron tie), and prints the full greedy evaluation (criterion v2's 100 blocked starts,
failures as inf) every quarter of the episodes: success rate / median path ratio / 90th
percentile. Then, for the reading itself after the last quarter, where its failed rollouts end
and the weights of the neurons at and around the target.
"""

from __future__ import annotations

import argparse
import math

import numpy as np

from rbfnav import TDLearner, load_map
from rbfnav.experiments.protocol import Criterion, criterion_starts, learner_evaluation
from rbfnav.experiments.readings import load_reading

CHANGES = {
    "": {},
    ", the disc at r (paper)": {"disc_init": "reward"},
    ", sigma 0.5 (wide-rbf)": {"sigma": 0.5},
    ", scale 1 (optimistic-init)": {"init_scale": 1.0},
    ", nearest_tie grid": {"nearest_tie": "grid"},
}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--reading", default="grid-dip")
    p.add_argument("--map", default="paper-fig3")
    p.add_argument("--episodes", type=int, default=200)
    p.add_argument("--seed", type=int, default=0)
    args = p.parse_args()
    world = load_map(args.map)
    crit = Criterion()
    paper = load_reading(args.reading).config()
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
            ev = learner_evaluation(learner, crit, starts, clearance=False)
            cells.append(
                f"{ev.success_rate:.2f} / {ev.path_ratio_quantile(0.5):.2f} / "
                f"{ev.path_ratio_p90:.2f}"
            )
        print(f"| {args.reading}{name} | " + " | ".join(cells) + " |")
        if not change:
            paper_learner, paper_starts = learner, starts
    _where_it_fails(args.reading, world, paper, crit, paper_learner, paper_starts)


def _where_it_fails(reading, world, config, crit, learner, starts) -> None:
    """Where the failed rollouts of ``learner`` end, and the weights at and around the target."""
    ev = learner_evaluation(learner, crit, starts, keep_paths=True)
    tx, ty = world.target
    fails = [p for r, p in zip(ev.rollouts, ev.paths, strict=True) if not r.success]
    if not fails:
        print(f"\n{reading}: no rollout failed")
        return
    ends = [math.hypot(p[-1, 0] - tx, p[-1, 1] - ty) for p in fails]
    spans = [float(np.ptp(p[-2000:], axis=0).max()) for p in fails]
    prbf = learner.prbf
    w = prbf.weights
    grid = prbf.centers[:-1]
    d = np.hypot(grid[:, 0] - tx, grid[:, 1] - ty)
    at = w[:-1][d < 1e-9]
    ring = w[:-1][np.abs(d - config.grid_spacing) < 1e-9]
    print(
        f"\n{reading} after {learner.episodes_done} episodes: {len(fails)} failed rollouts end a median "
        f"{np.median(ends):.2f} m from the target's centre (target radius {world.target_radius}), "
        f"within a median {np.median(spans):.2f} m over their last 2000 steps; weights: target "
        f"neuron {w[-1]:.3g}, grid neuron at the target "
        + (f"{at[0]:.3g}" if len(at) else "none")
        + f", the {len(ring)} grid neurons {config.grid_spacing} m from it median {np.median(ring):.3g}"
        f"; V at the target {float(prbf(tx, ty)):.3g}, at the failed rollouts' end points median "
        f"{float(np.median([prbf(p[-1, 0], p[-1, 1]) for p in fails])):.3g}"
    )


if __name__ == "__main__":
    main()
