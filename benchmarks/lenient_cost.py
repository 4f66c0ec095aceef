"""Where a reproduction run's time goes with the lenient criterion checked beside v2: training,
the v2 checks and the lenient checks, for single runs, in this one process.

    python benchmarks/lenient_cost.py [--reading paper] [--seed 0] [--runs fig6/basic ...]

The numbers of docs/performance.md ("Now 599 s") come from the default runs.
"""

from __future__ import annotations

import argparse
import time

from rbfnav.experiments import protocol
from rbfnav.experiments.readings import load_reading
from rbfnav.experiments.reproduce import FIGURES, variant_config
from rbfnav.learner import TDLearner
from rbfnav.maps import load_map


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--reading", default="paper")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument(
        "--runs", nargs="+", default=["fig6/basic", "fig5/bypass-random", "fig4/negative"]
    )
    args = p.parse_args()
    seconds: dict[str, float] = {}
    check, learn = protocol.check, TDLearner.learn

    def timed_check(learner, criterion, starts):
        t0 = time.perf_counter()
        try:
            return check(learner, criterion, starts)
        finally:
            key = "lenient checks" if criterion.name == "lenient" else "v2 checks"
            seconds[key] = seconds.get(key, 0.0) + time.perf_counter() - t0

    def timed_learn(self, *a, **k):
        t0 = time.perf_counter()
        try:
            return learn(self, *a, **k)
        finally:
            seconds["training"] = seconds.get("training", 0.0) + time.perf_counter() - t0

    protocol.check, TDLearner.learn = timed_check, timed_learn
    crit = protocol.CRITERIA["v2"]
    print("| run | seconds | training | v2 checks | lenient checks | episodes |")
    print("|---|---|---|---|---|---|")
    for run in args.runs:
        figure, variant = run.split("/")
        seconds.clear()
        world = load_map(FIGURES[figure].map)
        config = variant_config(load_reading(args.reading), figure, variant)
        t0 = time.perf_counter()
        r = protocol.run_to_criterion(
            world, config, args.seed, crit, lenient=protocol.lenient_of(crit)
        )
        total = time.perf_counter() - t0
        parts = " | ".join(
            f"{seconds.get(k, 0.0):.1f}" for k in ("training", "v2 checks", "lenient checks")
        )
        print(f"| {run} | {total:.1f} | {parts} | {r.episodes} |")


if __name__ == "__main__":
    main()
