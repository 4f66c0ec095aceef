"""Where the time of `rbfnav reproduce` goes: training, the criterion's checks, the final evaluation.

    python benchmarks/reproduce_profile.py [--seeds 2] [--figures fig3 ...] [--reading paper]

Runs each (figure, variant, seed) as `rbfnav reproduce` does under criterion v2 (the check before
training, an early-stopped check every 10 episodes, a full evaluation where the run stopped), in
this one process, and times the parts, counting their simulation steps. Every check runs twice,
with the cut of rollouts past the 90th percentile's threshold (as reproduce) and without it (as
before the cut), so that the two are compared in one run; the verdicts must agree. Prints a
markdown table; the last columns scale the seconds (with the cut) to the 20 seeds of
`rbfnav reproduce all --seeds 20`.
"""

from __future__ import annotations

import argparse
import time
from dataclasses import replace

from rbfnav.experiments.protocol import (
    Criterion,
    check_evaluation,
    criterion_starts,
    learner_evaluation,
)
from rbfnav.experiments.readings import load_reading
from rbfnav.experiments.reproduce import FIGURES, variant_config
from rbfnav.learning.learner import TDLearner
from rbfnav.maps import load_map


def _check(learner, crit: Criterion, starts, cut: bool):
    t0 = time.perf_counter()
    ev = check_evaluation(learner, crit, starts, cut=cut)
    return crit.judge(ev).met, time.perf_counter() - t0, sum(r.steps for r in ev.rollouts)


def profile_run(world, config, seed: int, crit: Criterion) -> dict:
    """One run to the criterion, as `run_to_criterion` and reproduce's job, with its parts timed."""
    learner = TDLearner(world, config, seed=seed)
    starts = criterion_starts(world, config, crit)
    out = dict.fromkeys(("train_s", "check_s", "nocut_s", "final_s"), 0.0)
    out.update(train_steps=0, check_steps=0, nocut_steps=0, episodes=0)

    def check() -> bool:
        met, s, steps = _check(learner, crit, starts, cut=True)
        met0, s0, steps0 = _check(learner, crit, starts, cut=False)
        assert met == met0, "the cut changed a verdict"
        out["check_s"] += s
        out["check_steps"] += steps
        out["nocut_s"] += s0
        out["nocut_steps"] += steps0
        return met

    met = check()
    while not met and out["episodes"] < crit.max_episodes:
        t0 = time.perf_counter()
        records = learner.learn(min(crit.eval_every, crit.max_episodes - out["episodes"]))
        out["train_s"] += time.perf_counter() - t0
        out["train_steps"] += sum(r.steps for r in records)
        out["episodes"] = learner.episodes_done
        met = check()
    t0 = time.perf_counter()
    learner_evaluation(learner, crit, starts)
    out["final_s"] = time.perf_counter() - t0
    return out


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--seeds", type=int, default=2)
    p.add_argument("--figures", nargs="+", default=list(FIGURES))
    p.add_argument("--reading", default="paper")
    args = p.parse_args()
    crit = Criterion()
    reading = load_reading(args.reading)
    warm = load_map("paper-fig3")
    profile_run(  # compile
        warm,
        reading.config().replace(max_steps=500),
        0,
        replace(crit, max_episodes=1, eval_starts=2),
    )
    print(
        "| figure | variant | episodes | train s | train M steps | check s | check M steps | "
        "check s without the cut | final s | s x 20 seeds |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|")
    total = dict.fromkeys(("train_s", "check_s", "nocut_s", "final_s"), 0.0)
    for name in args.figures:
        world = load_map(FIGURES[name].map)
        for variant in FIGURES[name].variants:
            config = variant_config(reading, name, variant)
            runs = [profile_run(world, config, s, crit) for s in range(args.seeds)]
            part = {k: sum(r[k] for r in runs) for k in total}
            for k in total:
                total[k] += part[k]
            own = part["train_s"] + part["check_s"] + part["final_s"]
            print(
                f"| {name} | {variant} | {sum(r['episodes'] for r in runs) / len(runs):.0f} | "
                f"{part['train_s']:.1f} | {sum(r['train_steps'] for r in runs) / 1e6:.1f} | "
                f"{part['check_s']:.1f} | {sum(r['check_steps'] for r in runs) / 1e6:.1f} | "
                f"{part['nocut_s']:.1f} | {part['final_s']:.1f} | {own * 20 / args.seeds:.0f} |"
            )
    s = total["train_s"] + total["check_s"] + total["final_s"]
    print(
        f"\nAll: training {total['train_s']:.1f} s, checks {total['check_s']:.1f} s (without the "
        f"cut {total['nocut_s']:.1f} s, {total['nocut_s'] / total['check_s']:.1f} times as long), "
        f"final evaluations {total['final_s']:.1f} s; scaled to 20 seeds: "
        f"{s * 20 / args.seeds:.0f} core-seconds"
    )


if __name__ == "__main__":
    main()
