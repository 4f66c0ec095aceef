"""Where a Dyna plan's time goes on a large map: a search with nothing to repair, with and
without the graded second pass.

    python benchmarks/plan_cost.py [--ros PIXELS | --size METRES] [--episodes N] [--repeats K]

Makes the map of ``benchmarks/large_maps.py`` (the ROS corridors of 8000 px by default), builds
the `fast-online` learner (a lazy network), trains ``--episodes`` episodes from that benchmark's
start, then times ``planning.search`` ``--repeats`` times with the plan cache marked to be
repaired but nothing to repair: as it runs (the graded pass with ``plan_inner`` = the robot's
radius) and with ``plan_inner`` 0 (the first pass only). Prints the set neurons, the neurons the
first pass reached and the median milliseconds of each.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import large_maps

from rbfnav.config import load_preset
from rbfnav.core import planning
from rbfnav.learning.learner import TDLearner
from rbfnav.maps import generate, load_map


def _timed(sim, prm, repeats: int) -> float:
    """Median milliseconds of a search that has nothing to repair (cache marked to repair)."""
    times = []
    for _ in range(repeats):
        sim.memory.plan.valid[0] = 2
        t = time.perf_counter()
        planning.search(sim.kit.net, prm, sim.memory)
        times.append((time.perf_counter() - t) * 1e3)
    return statistics.median(times)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--ros", type=int, default=None, help="a ROS map of this many pixels a side")
    p.add_argument("--size", type=float, default=None, help="a circles world of this side (m)")
    p.add_argument("--episodes", type=int, default=2)
    p.add_argument("--repeats", type=int, default=5)
    args = p.parse_args()
    folder = Path(tempfile.mkdtemp(prefix="rbfnav-plan-"))
    if args.size is not None:
        path, reach = generate.circles_yaml(folder, args.size), args.size / 2
    else:
        path, reach = generate.corridors_ros(folder, args.ros or 8000), 200.0
    learner = TDLearner(load_map(path), load_preset("fast-online"), seed=0)
    start, _ = large_maps._starts(learner, reach, 0)
    for _ in range(args.episodes):
        learner.episode(start)
    sim = learner.sim
    sim.plan()
    members = planning.nodes(sim.kit.net, sim.memory.tiles)
    reached = int((sim.memory.plan.dist[members] < np.inf).sum())
    out = {
        "set_neurons": int(members.size),
        "first_pass_reached": reached,
        "search_ms": _timed(sim, sim.prm, args.repeats),
        "search_ms_without_graded_pass": _timed(
            sim, sim.prm._replace(plan_inner=0.0), args.repeats
        ),
    }
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
