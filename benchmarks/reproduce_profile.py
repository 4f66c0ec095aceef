"""Where the time of `rbfnav reproduce` goes: training against evaluation, per variant.

    python benchmarks/reproduce_profile.py [--seeds 2] [--figures fig3 fig4 fig5 fig6]

Runs each (figure, variant, seed) exactly as `rbfnav reproduce` does (the same
criterion, the same evaluations, the same early stops), in this one process,
and times the training episodes and the criterion's evaluations separately,
counting the simulation steps of each. Prints a markdown table; the
last column scales the measured seconds to the 20 seeds of
`rbfnav reproduce all --seeds 20`.
"""

from __future__ import annotations

import argparse
import time

from rbfnav.config import Config
from rbfnav.evaluation import eval_starts, evaluate
from rbfnav.experiments.protocol import Criterion
from rbfnav.experiments.reproduce import FIGURES
from rbfnav.learner import TDLearner
from rbfnav.maps import load_map


def profile_run(world, config: Config, seed: int, criterion: Criterion) -> dict:
    """One run to the criterion, as `run_to_criterion`, with its two parts timed."""
    learner = TDLearner(world, config, seed=seed)
    starts = eval_starts(world, config, criterion.eval_starts, criterion.eval_seed)
    out = {"train_s": 0.0, "eval_s": 0.0, "train_steps": 0, "eval_steps": 0, "episodes": 0}
    while out["episodes"] < criterion.max_episodes:
        t0 = time.perf_counter()
        records = learner.learn(min(criterion.eval_every, criterion.max_episodes - out["episodes"]))
        t1 = time.perf_counter()
        ev = evaluate(
            world,
            learner.prbf,
            config,
            starts=starts,
            seed=criterion.eval_seed,
            max_failures=criterion.max_failures,
            max_slow=(criterion.path_ratio_median, criterion.max_slow),
            keep_paths=False,
            clearance=False,
        )
        t2 = time.perf_counter()
        out["train_s"] += t1 - t0
        out["eval_s"] += t2 - t1
        out["train_steps"] += sum(r.steps for r in records)
        out["eval_steps"] += sum(r.steps for r in ev.rollouts)
        out["episodes"] = learner.episodes_done
        if criterion.met(ev.success_rate, ev.path_ratio_median, ev.complete):
            break
    return out


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--seeds", type=int, default=2)
    p.add_argument("--figures", nargs="+", default=sorted(FIGURES))
    args = p.parse_args()
    criterion = Criterion()
    warm = load_map("paper-fig3")
    profile_run(warm, Config(max_steps=500), 0, Criterion(max_episodes=1, eval_starts=2))  # compile
    print(
        "| figure | variant | episodes | train s | train M steps | eval s | eval M steps | "
        "eval share | s x 20 seeds |"
    )
    print("|---|---|---|---|---|---|---|---|---|")
    total = {"train_s": 0.0, "eval_s": 0.0}
    for name in args.figures:
        fig = FIGURES[name]
        world = load_map(fig.map)
        for variant, changes in fig.variants.items():
            runs = [
                profile_run(world, Config().replace(**changes), s, criterion)
                for s in range(args.seeds)
            ]
            tr = sum(r["train_s"] for r in runs)
            ev = sum(r["eval_s"] for r in runs)
            total["train_s"] += tr
            total["eval_s"] += ev
            print(
                f"| {name} | {variant} | {sum(r['episodes'] for r in runs) / len(runs):.0f} | "
                f"{tr:.1f} | {sum(r['train_steps'] for r in runs) / 1e6:.1f} | {ev:.1f} | "
                f"{sum(r['eval_steps'] for r in runs) / 1e6:.1f} | {ev / (tr + ev):.0%} | "
                f"{(tr + ev) * 20 / args.seeds:.0f} |"
            )
    s = total["train_s"] + total["eval_s"]
    print(
        f"\nAll: training {total['train_s']:.1f} s, evaluation {total['eval_s']:.1f} s "
        f"({total['eval_s'] / s:.0%}); scaled to 20 seeds: {s * 20 / args.seeds:.0f} core-seconds"
    )


if __name__ == "__main__":
    main()
