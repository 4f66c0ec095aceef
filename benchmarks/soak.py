"""Soak: train many episodes on one map and watch the process's memory.

    python benchmarks/soak.py [--episodes 10000] [--map paper-fig6] [--json]

Reports the resident memory (from /proc/self/statm) after a warm-up of 100
episodes and at the end, and the growth between them. Not a test: it takes
about a minute per 10,000 episodes on paper-fig6.
"""

from __future__ import annotations

import argparse
import json
import os
import time

import rbfnav


def rss_mib() -> float:
    """Resident set size of this process, in MiB (Linux)."""
    with open("/proc/self/statm") as f:
        pages = int(f.read().split()[1])
    return pages * os.sysconf("SC_PAGE_SIZE") / 2**20


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--episodes", type=int, default=10_000)
    p.add_argument("--map", default="paper-fig6")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--json", action="store_true")
    args = p.parse_args()
    learner = rbfnav.TDLearner(rbfnav.load_map(args.map), rbfnav.Config(), seed=args.seed)
    warm_up = min(100, args.episodes)
    learner.learn(warm_up)
    after_warm_up = rss_mib()
    t0 = time.perf_counter()
    samples = []
    step = max(1, (args.episodes - warm_up) // 10)
    done = warm_up
    while done < args.episodes:
        n = min(step, args.episodes - done)
        learner.learn(n)
        done += n
        samples.append((done, round(rss_mib(), 1)))
    end = rss_mib()
    result = {
        "map": args.map,
        "episodes": done,
        "seconds": time.perf_counter() - t0,
        "rss_after_warm_up_mib": after_warm_up,
        "rss_end_mib": end,
        "growth_fraction": (end - after_warm_up) / after_warm_up,
        "simulation_steps": sum(r.steps for r in learner.history),
        "samples": samples,
    }
    if args.json:
        print(json.dumps(result))
    else:
        print(
            f"{done} episodes on {args.map} in {result['seconds']:.0f} s; RSS {after_warm_up:.1f} MiB "
            f"after warm-up, {end:.1f} MiB at the end ({100 * result['growth_fraction']:+.1f}%)"
        )


if __name__ == "__main__":
    main()
