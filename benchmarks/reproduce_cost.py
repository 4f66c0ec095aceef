"""Where a reproduction run's time goes: training, the criterion's checks and the final
evaluation, for one seed of every figure's variants, in this one process.

    python benchmarks/reproduce_cost.py [--reading paper] [--seed 1] [--profile 15]

The table of docs/performance.md ("rbfnav reproduce all") comes from the defaults. Seed 1, not 0:
seed 0's runs also make the untrained evaluation and the pictures. The first run includes the
compiled core's loading, so a warm-up run goes first. With ``--profile N`` the runs after it go
under cProfile, and the N functions of most time of their own follow the table, with the share of
the compiled loop (``run_episode`` and ``advance``, which numba runs as one call each) in the
total: what the rest costs in Python.
"""

from __future__ import annotations

import argparse
import cProfile
import pstats
import time

from rbfnav.experiments import protocol, reproduce
from rbfnav.learning.learner import TDLearner

PARTS = ("training", "checks", "final")


def _compiled_loop(filename: str, line: int, name: str) -> bool:
    """Whether a profile's entry is a call of the compiled loop: through numba's dispatcher (its
    Python function's line) or its entry point (a built-in)."""
    if filename.endswith("loop.py") and name in ("run_episode", "advance"):
        return True
    return name in (
        "<built-in method rbfnav.core.loop.run_episode>",
        "<built-in method rbfnav.core.loop.advance>",
    )


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--reading", default="paper")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--profile", type=int, default=0, metavar="N")
    args = p.parse_args()
    seconds: dict[str, float] = {}

    def timed(fn, part):
        def run(*a, **k):
            t0 = time.perf_counter()
            try:
                return fn(*a, **k)
            finally:
                seconds[part] = seconds.get(part, 0.0) + time.perf_counter() - t0

        return run

    TDLearner.learn = timed(TDLearner.learn, "training")
    protocol.check_evaluation = timed(protocol.check_evaluation, "checks")
    reproduce.learner_evaluation = timed(reproduce.learner_evaluation, "final")
    crit = protocol.CRITERIA["v2"].to_dict()

    def job(figure: str, variant: str) -> dict:
        return {"reading": args.reading, "figure": figure, "variant": variant, "criterion": crit}

    reproduce._run_job({**job("fig3", "negative"), "seed": args.seed + 1})
    profiler = cProfile.Profile() if args.profile else None
    if profiler is not None:
        profiler.enable()
    totals = dict.fromkeys((*PARTS, "run"), 0.0)
    print("| run | seconds | " + " | ".join(PARTS) + " | episodes | to v2 | to lenient |")
    print("|---|---|" + "---|" * len(PARTS) + "---|---|---|")
    for figure, fig in reproduce.FIGURES.items():
        for variant in fig.variants:
            seconds.clear()
            t0 = time.perf_counter()
            out = reproduce._run_job({**job(figure, variant), "seed": args.seed})
            total = time.perf_counter() - t0
            totals["run"] += total
            for k in PARTS:
                totals[k] += seconds.get(k, 0.0)
            parts = " | ".join(f"{seconds.get(k, 0.0):.1f}" for k in PARTS)
            print(
                f"| {figure}/{variant} | {total:.1f} | {parts} | {out['episodes']} | "
                f"{out['episodes_to_criterion']} | {out.get('episodes_to_lenient')} |"
            )
    parts = " | ".join(f"{totals[k]:.1f}" for k in PARTS)
    print(f"| all | {totals['run']:.1f} | {parts} | | | |")
    if profiler is not None:
        profiler.disable()
        stats = pstats.Stats(profiler)
        loop = sum(row[2] for key, row in stats.stats.items() if _compiled_loop(*key))
        print(
            f"\ncompiled loop (run_episode, advance): {loop:.1f} s of {stats.total_tt:.1f} s "
            f"({loop / stats.total_tt:.0%}) under the profiler\n"
        )
        stats.sort_stats("tottime").print_stats(args.profile)


if __name__ == "__main__":
    main()
