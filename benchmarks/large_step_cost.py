"""What a simulation step costs on the 1 km world, by learner: the set-up, then the seconds per step.

    python benchmarks/large_step_cost.py [--size 1000 | --ros 8000] [--grid-spacing 0.8]
                                         [--steps 5000] [--learners paper fast]

The generated square world of ``--size`` metres with circles at 1 per 100 m²
(``rbfnav.maps.generate.circles_yaml``), or with ``--ros N`` the generated ROS map of N x N
pixels at 0.05 m (``corridors_ros``), a value function of ``--grid-spacing`` (coarse enough for
the network's 2 M-neuron limit) and sigma half of it. For each learner (the paper's, the ``fast``
preset): the learner's set-up, then two episodes capped at ``--steps`` simulation steps (the
first compiles or loads the core), each as microseconds per step, and the process's peak RSS
after loading the map, making its raster and the raster's clearance, after the set-up and after
the episodes; with ``--evaluate N``, a greedy evaluation from N starts after them.
"""

from __future__ import annotations

import argparse
import resource
import tempfile
import time
from pathlib import Path

from rbfnav.config import Config, load_preset
from rbfnav.learning.learner import TDLearner
from rbfnav.maps import generate, load_map
from rbfnav.policy.evaluation import evaluate, geodesic


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--size", type=float, default=1000.0)
    p.add_argument("--ros", type=int, default=None, metavar="PIXELS")
    p.add_argument("--learners", nargs="+", default=["paper", "fast"], choices=["paper", "fast"])
    p.add_argument(
        "--evaluate",
        type=int,
        default=0,
        metavar="N",
        help="then a greedy evaluation from N starts",
    )
    p.add_argument("--grid-spacing", type=float, default=0.8)
    p.add_argument("--steps", type=int, default=5000)
    args = p.parse_args()
    folder = Path(tempfile.mkdtemp())
    made = generate.corridors_ros(folder, args.ros) if args.ros else None
    made = made or generate.circles_yaml(folder, args.size)
    t = time.perf_counter()
    world = load_map(made)
    print(f"map: loaded in {time.perf_counter() - t:.1f} s, peak RSS {_peak_mb():.0f} MB")
    t = time.perf_counter()
    cells = world.raster.occupied.size
    print(
        f"raster: {cells / 1e6:.1f} M cells in {time.perf_counter() - t:.1f} s, peak {_peak_mb():.0f} MB"
    )
    t = time.perf_counter()
    world.raster_clearance  # noqa: B018 - made once per world; the start sampler needs it
    print(f"its clearance: {time.perf_counter() - t:.1f} s, peak RSS {_peak_mb():.0f} MB")
    h = args.grid_spacing
    learners = {
        "paper": Config(grid_spacing=h, sigma=h / 2, max_steps=args.steps),
        "fast": load_preset("fast").replace(grid_spacing=h, sigma=h / 2, max_steps=args.steps),
    }
    for name in args.learners:
        config = learners[name]
        t = time.perf_counter()
        learner = TDLearner(world, config, seed=0)
        setup = time.perf_counter() - t
        rss_setup = _peak_mb()
        per_step = []
        for _ in range(2):
            t = time.perf_counter()
            record, _ = learner.episode()
            per_step.append((time.perf_counter() - t) / record.steps * 1e6)
        print(
            f"{name}: set-up {setup:.1f} s; first episode {per_step[0]:.1f} us/step, "
            f"second {per_step[1]:.1f} us/step; peak RSS {rss_setup:.0f} MB after the set-up, "
            f"{_peak_mb():.0f} MB after the episodes"
        )
        if args.evaluate:
            _evaluate(world, learner, config, args.evaluate)


def _evaluate(world, learner, config, n: int) -> None:
    """A greedy evaluation from ``n`` starts: its seconds, the peak RSS and the geodesic's work."""
    t = time.perf_counter()
    ev = evaluate(world, learner.prbf, config, n, seed=0, keep_paths=False)
    geo = geodesic(world, 0.0)
    marches = f", {geo.marches} marches, {len(geo.bands)} boxes kept" if world.large else ""
    print(
        f"evaluation from {n} starts: {time.perf_counter() - t:.1f} s, peak RSS "
        f"{_peak_mb():.0f} MB, success {ev.success_rate:.2f} ({type(geo).__name__}{marches})"
    )


def _peak_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


if __name__ == "__main__":
    main()
