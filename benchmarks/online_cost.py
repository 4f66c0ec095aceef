"""What greedy planning costs: the `fast` preset with ``greedy_planning: dyna``, two revisions turn about.

For each map, each revision's package trains the same learner (the
`fast` preset, ``greedy_planning: dyna``, ``dyna_every: 5``, the peers
benchmark's `fast-online`) for a few episodes, then times one greedy
evaluation from its obstacle memory, one Dyna plan from scratch on a copy and
the same plan again with nothing new sensed;
the rounds alternate which revision goes first. It also checks that both
revisions learned the same weights and that their evaluations agree rollout
by rollout (a faster plan must not change a path).

    python benchmarks/online_cost.py HEAD~1 --maps paper-fig5 depot --rounds 3
"""

from __future__ import annotations

import argparse
import dataclasses
import importlib
import json
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from compare_revisions import ROOT, load_revision

ONLINE = {"greedy_planning": "dyna", "dyna_every": 5}


def trained(pkg, map_name: str, episodes: int, seed: int):
    """A `fast-online` learner of ``pkg`` after ``episodes`` training episodes."""
    world = pkg.load_map(map_name)
    preset = importlib.import_module(f"{pkg.__name__}.config").load_preset("fast")
    config = dataclasses.replace(preset, **ONLINE)  # the fast-online preset, in any revision
    learner = pkg.TDLearner(world, config, seed=seed)
    learner.learn(episodes)
    return world, config, learner


def measure(pkg, learner_kit, n_starts: int) -> dict:
    """One round for one revision: seconds of a greedy evaluation and of a plan from scratch."""
    world, config, learner = learner_kit
    evaluation = importlib.import_module(f"{pkg.__name__}.evaluation")
    sim_mod = importlib.import_module(f"{pkg.__name__}.sim")
    t0 = time.perf_counter()
    ev = evaluation.evaluate(
        world,
        learner.prbf,
        config,
        n_starts,
        seed=1,
        memory=learner.sim.memory.evidence,
        keep_paths=False,
        clearance=False,
    )
    t_eval = time.perf_counter() - t0
    sim = sim_mod.Simulation(world, config, learner.prbf.copy(), remember=True)
    sim.memory.evidence[:] = learner.sim.memory.evidence
    t0 = time.perf_counter()
    sim.plan()
    t_plan = time.perf_counter() - t0
    t0 = time.perf_counter()
    sim.plan()  # again, nothing new sensed
    t_replan = time.perf_counter() - t0
    rollouts = [(r.success, r.steps, r.path_length) for r in ev.rollouts]
    return {
        "eval_seconds": t_eval,
        "plan_seconds": t_plan,
        "replan_seconds": t_replan,
        "rollouts": rollouts,
    }


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("rev", help="the reference revision (a commit, tag or HEAD~1)")
    p.add_argument("--maps", nargs="+", default=["paper-fig5", "depot"])
    p.add_argument("--episodes", type=int, default=3, help="training episodes before timing")
    p.add_argument("--starts", type=int, default=30, help="starts of the timed evaluation")
    p.add_argument("--rounds", type=int, default=3, help="rounds of both (default: 3)")
    p.add_argument("--seed", type=int, default=0)
    args = p.parse_args()
    sys.path.insert(0, str(ROOT / "src"))
    import rbfnav

    report = {"reference": args.rev, "rounds": args.rounds, "maps": {}}
    with tempfile.TemporaryDirectory(prefix="rbfnav-rev-") as tmp:
        old = load_revision(args.rev, Path(tmp))
        pkgs = {"reference": old, "current": rbfnav}
        for name in args.maps:
            kits = {k: trained(pkg, name, args.episodes, args.seed) for k, pkg in pkgs.items()}
            same_weights = bool(
                np.array_equal(kits["reference"][2].prbf.weights, kits["current"][2].prbf.weights)
            )
            runs: dict[str, list[dict]] = {"reference": [], "current": []}
            order = list(pkgs)
            for k in range(args.rounds):
                for label in order if k % 2 == 0 else order[::-1]:
                    runs[label].append(measure(pkgs[label], kits[label], args.starts))
                    r = runs[label][-1]
                    print(
                        f"{name} round {k + 1} {label:<9} evaluation {r['eval_seconds']:.2f} s, "
                        f"plan {r['plan_seconds'] * 1e3:.1f} ms",
                        file=sys.stderr,
                        flush=True,
                    )
            med = {
                label: {
                    key: float(np.median([r[key] for r in rs]))
                    for key in ("eval_seconds", "plan_seconds", "replan_seconds")
                }
                for label, rs in runs.items()
            }
            report["maps"][name] = {
                "median": med,
                "eval_reference_over_current": med["reference"]["eval_seconds"]
                / med["current"]["eval_seconds"],
                "plan_reference_over_current": med["reference"]["plan_seconds"]
                / med["current"]["plan_seconds"],
                "same_weights_after_training": same_weights,
                "same_rollouts": runs["reference"][0]["rollouts"] == runs["current"][0]["rollouts"],
                "successes": sum(s for s, _, _ in runs["current"][0]["rollouts"]),
            }
    print(json.dumps(report, indent=1))


if __name__ == "__main__":
    main()
