"""What a Dyna plan costs on a large map: a search from scratch against one that repairs what a
new obstacle cell changes (the plans within an episode).

    python benchmarks/plan_cost.py [--ros PIXELS | --size METRES] [--episodes N] [--repeats K]

Makes the map of ``benchmarks/large_maps.py`` (the ROS corridors of 8000 px by default), builds
the `fast-online` learner (a lazy network), trains ``--episodes`` episodes from that benchmark's
start, then times ``planning.search`` ``--repeats`` times each way: after one new obstacle cell
(at a set neuron drawn at random, as the ring's readings add them) and from scratch. Prints the
set neurons, the neurons the first pass reached, the median milliseconds of each and their ratio.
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
from rbfnav.core.sensors import remember_point
from rbfnav.learning.learner import TDLearner
from rbfnav.maps import generate, load_map


def _timed(sim, repeats: int, scratch: bool, rng: np.random.Generator) -> float:
    """Median milliseconds of a search from scratch (``scratch``) or after one new cell."""
    net, memory = sim.kit.net, sim.memory
    members = planning.nodes(net, memory.tiles)
    times = []
    for _ in range(repeats):
        if scratch:
            memory.plan.valid[0] = 0
        else:
            p = int(members[rng.integers(members.size)])
            x, y = net.axes[p % net.gnx] + 0.03, net.axes[net.gnx + p // net.gnx] + 0.03
            assert remember_point(memory, x, y)
        t = time.perf_counter()
        planning.search(net, sim.prm, memory)
        times.append((time.perf_counter() - t) * 1e3)
    return statistics.median(times)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--ros", type=int, default=None, help="a ROS map of this many pixels a side")
    p.add_argument("--size", type=float, default=None, help="a circles world of this side (m)")
    p.add_argument("--episodes", type=int, default=2)
    p.add_argument("--repeats", type=int, default=9)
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
    rng = np.random.default_rng(0)
    one_cell = _timed(sim, args.repeats, False, rng)
    scratch = _timed(sim, args.repeats, True, rng)
    out = {
        "set_neurons": int(members.size),
        "first_pass_reached": reached,
        "one_new_cell_ms": one_cell,
        "from_scratch_ms": scratch,
        "scratch_over_one_cell": scratch / one_cell,
    }
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
