"""Large maps: time and peak memory of one short run on generated worlds of growing size.

    python benchmarks/large_maps.py [--cases circles-50 circles-200 ...] [--out DIR]
                                    [--grid-spacing H]

Each case runs in a process of its own, so that its peak RSS is its own: the map is made
(`rbfnav.maps.generate`) and loaded, the learner is built (`--preset fast-online`), trained
3 episodes, and evaluated greedily from 20 starts. The cases:

- `circles-50`, `circles-200`, `circles-1000`: square worlds of 50 m, 200 m and 1 km with round
  obstacles at 1 per 100 m², the target in the middle;
- `ros-8000`: a ROS map of 8000 x 8000 pixels at 0.05 m (400 m square) of corridors and rooms.

Prints a table (seconds of each phase, peak RSS) with each case's ratios to the first case's;
a case the library refuses (a map too large for a limit) prints the refusal.
"""

from __future__ import annotations

import argparse
import json
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

CASES = {
    "circles-50": ("circles", 50.0),
    "circles-200": ("circles", 200.0),
    "circles-1000": ("circles", 1000.0),
    "ros-8000": ("ros", 8000),
}


def _one(case: str, folder: Path, grid_spacing: float | None = None) -> dict:
    """Run one case in this process; its phases' seconds and the peak RSS (MB)."""
    from rbfnav.config import load_preset
    from rbfnav.errors import RbfnavError
    from rbfnav.learning.learner import TDLearner
    from rbfnav.maps import generate, load_map
    from rbfnav.policy.evaluation import evaluate

    kind, size = CASES[case]
    out: dict = {"case": case}
    t0 = time.perf_counter()
    try:
        if kind == "circles":
            path = generate.circles_yaml(folder, size)
        else:
            path = generate.corridors_ros(folder, int(size))
        out["make_s"] = time.perf_counter() - t0
        t = time.perf_counter()
        world = load_map(path)
        config = load_preset("fast-online")
        if grid_spacing is not None:  # a coarser network, within its 2 M-neuron limit
            config = config.replace(grid_spacing=grid_spacing, sigma=grid_spacing / 2)
        learner = TDLearner(world, config, seed=0)
        out["setup_s"] = time.perf_counter() - t
        t = time.perf_counter()
        learner.learn(3)
        out["train_s"] = time.perf_counter() - t
        t = time.perf_counter()
        ev = evaluate(
            world,
            learner.prbf,
            config,
            20,
            seed=0,
            keep_paths=False,
            memory=learner.sim.memory.evidence,
        )
        out["evaluate_s"] = time.perf_counter() - t
        out["success"] = ev.success_rate
    except (RbfnavError, MemoryError) as exc:
        out["refused"] = f"{type(exc).__name__}: {exc}"
    out["total_s"] = time.perf_counter() - t0
    out["peak_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    return out


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--cases", nargs="+", default=list(CASES), choices=list(CASES))
    p.add_argument("--out", type=Path, default=None, help="folder for the maps (default: temp)")
    p.add_argument(
        "--grid-spacing",
        type=float,
        default=None,
        help="the network's spacing (sigma half of it; default: the preset's 0.1 m)",
    )
    p.add_argument("--one", help=argparse.SUPPRESS)
    args = p.parse_args()
    folder = args.out or Path(tempfile.mkdtemp(prefix="rbfnav-large-"))
    folder.mkdir(parents=True, exist_ok=True)
    if args.one:
        print(json.dumps(_one(args.one, folder, args.grid_spacing)))
        return
    rows = []
    for case in args.cases:
        run = subprocess.run(
            [sys.executable, __file__, "--one", case, "--out", str(folder)]
            + ([] if args.grid_spacing is None else ["--grid-spacing", str(args.grid_spacing)]),
            capture_output=True,
            text=True,
        )
        if run.returncode != 0:
            rows.append({"case": case, "refused": run.stderr.strip().splitlines()[-1]})
        else:
            rows.append(json.loads(run.stdout.strip().splitlines()[-1]))
        print(json.dumps(rows[-1]), file=sys.stderr)
    first = next((r for r in rows if "refused" not in r), None)
    keys = ("setup_s", "train_s", "evaluate_s", "total_s", "peak_mb")
    print("| case | set-up s | train s | evaluate s | total s | peak RSS MB | x time | x RSS |")
    print("|---|---|---|---|---|---|---|---|")
    for r in rows:
        if "refused" in r:
            print(f"| {r['case']} | refused: {r['refused']} | | | | | | |")
            continue
        cells = " | ".join(f"{r[k]:.1f}" for k in keys)
        ratio = (
            f"{r['total_s'] / first['total_s']:.1f} | {r['peak_mb'] / first['peak_mb']:.1f}"
            if first
            else " | "
        )
        print(f"| {r['case']} | {cells} | {ratio} |")


if __name__ == "__main__":
    main()
