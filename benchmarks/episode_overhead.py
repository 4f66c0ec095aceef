"""What an episode costs beyond its simulation: the calls around the compiled loop, per episode.

    python benchmarks/episode_overhead.py [--rounds 7] [--calls 2000]

A criterion's check runs up to 100 greedy rollouts every 10 training episodes, many of them a few
hundred steps long, so what each costs in Python matters as much as its steps. Each round times,
in turn, on paper-fig3 under the paper's defaults:

- ``dispatcher``: ``run_episode`` called through numba's dispatcher, from the target (an episode
  of no step: the call alone);
- ``entry``: the same call through the compiled entry point a Simulation keeps
  (``rbfnav.sim.entry_point``);
- ``episode``: ``Simulation.episode`` from the target (the entry point, and the result's making);
- ``default_rng``: ``np.random.default_rng([0, k])``, a rollout's generator made from its seed;
- ``rollout_rng``: ``rbfnav.policy.evaluation.rollout_rng(0, k)``, the kept generator set back;
- ``geodesic``: the body's geodesic at a start, interpolated in the fast-marching field;
- ``geodesic kept``: the same start asked again (the value a Geodesic keeps).

Prints the median over rounds of each call's microseconds, and each pair's ratio within rounds.
"""

from __future__ import annotations

import argparse
import math
import statistics
import time

import numpy as np

from rbfnav import Config, TDLearner, load_map
from rbfnav.core.loop import STATE_SIZE, run_episode
from rbfnav.policy.evaluation import Geodesic, rollout_rng
from rbfnav.sim import entry_point


def _per_call(fn, calls: int) -> float:
    t0 = time.perf_counter()
    for k in range(calls):
        fn(k)
    return (time.perf_counter() - t0) / calls * 1e6


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=7)
    ap.add_argument("--calls", type=int, default=2000)
    a = ap.parse_args()
    world = load_map("paper-fig3")
    sim = TDLearner(world, Config(), seed=0).sim
    tx, ty = world.target
    st = np.empty(STATE_SIZE)
    rng = np.random.default_rng(1)
    args = (tx, ty, 0.0, sim.kit, False, rng, sim._track, sim.counters, math.inf, st)
    run_episode(*args)  # compile or load
    entry = entry_point(run_episode, sim.kit)
    if entry is None:
        raise SystemExit("no single compiled signature of run_episode for this Kit")
    geo = Geodesic(world, Config().robot_radius)
    starts = [(1.0 + 8.0 * (k % 97) / 97, 1.0 + 8.0 * (k % 89) / 89) for k in range(a.calls)]
    for s in starts:
        geo(*s)  # kept from here on
    fresh_geo = Geodesic(world, Config().robot_radius)
    fresh_geo.KEPT = 0  # keeps nothing: every call interpolates

    calls = {
        "dispatcher": lambda k: run_episode(*args),
        "entry": lambda k: entry(*args),
        "episode": lambda k: sim.episode((tx, ty), 0.0, rng, learn=False),
        "default_rng": lambda k: np.random.default_rng([0, k]),
        "rollout_rng": lambda k: rollout_rng(0, k % 100),
        "geodesic": lambda k: fresh_geo(*starts[k]),
        "geodesic kept": lambda k: geo(*starts[k]),
    }
    for k in range(100):
        rollout_rng(0, k)  # kept from here on
    times: dict[str, list[float]] = {name: [] for name in calls}
    for _ in range(a.rounds):
        for name, fn in calls.items():
            times[name].append(_per_call(fn, a.calls))
    print("| call | us per call (median of rounds) |")
    print("|---|---|")
    for name, ts in times.items():
        print(f"| {name} | {statistics.median(ts):.1f} |")
    for slow, fast in (
        ("dispatcher", "entry"),
        ("default_rng", "rollout_rng"),
        ("geodesic", "geodesic kept"),
    ):
        ratio = statistics.median(s / f for s, f in zip(times[slow], times[fast], strict=True))
        print(f"{slow} / {fast}: {ratio:.2f}x (median of the rounds' ratios)")


if __name__ == "__main__":
    main()
