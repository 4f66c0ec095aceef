"""Large maps: time and peak memory of one short run on generated worlds of growing size.

    python benchmarks/large_maps.py [--cases circles-50 circles-200 ...] [--out DIR]
                                    [--grid-spacing H]

Each case runs in a process of its own, so that its peak RSS is its own: the map is made
(`rbfnav.maps.generate`) and loaded, the learner is built (`--preset fast-online`: a network of
0.1 m, lazy beyond 2 M neurons), trained 3 episodes from one start, and evaluated greedily from
20 starts with its obstacle memory. The start is the farthest from the target of 64 free points
drawn within R of it, and the evaluation's starts are drawn within R too. The cases:

- `circles-50`, `circles-200`, `circles-1000`: square worlds of 50 m, 200 m and 1 km with round
  obstacles at 1 per 100 m², the target in the middle; R is half the side (500 m in the 1 km);
- `ros-8000`: a ROS map of 8000 x 8000 pixels at 0.05 m (400 m square) of corridors and rooms,
  the target in the middle; R 200 m;
- `confined-50`: the 1 km world with R 25 m, a run confined to a 50 m region, to set beside
  `circles-50` (the same R).

Prints a table (seconds of each phase, peak RSS) with each case's ratios to the first case's;
a case the library refuses (a map too large for a limit) prints the refusal. Each case's row
also goes to standard error as a JSON line, from which ``--table FILE`` prints the table again;
the row has more: each training episode's seconds and metres, the seconds of drawing the starts
(``starts_s``, part of the set-up) and the peak RSS at the end of the set-up (``setup_peak_mb``).
"""

from __future__ import annotations

import argparse
import json
import math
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
    "confined-50": ("circles", 1000.0),
}
#: Metres within which a case's starts lie from the target (default: half the map's side).
REACH = {"ros-8000": 200.0, "confined-50": 25.0}
#: The cases' tiny versions (``tiny=True``: a test runs each): sides (metres; pixels of the ROS
#: map) and reaches.
TINY = {
    "circles-50": (20.0, 10.0),
    "circles-200": (40.0, 20.0),
    "circles-1000": (60.0, 30.0),
    "ros-8000": (600, 15.0),
    "confined-50": (60.0, 8.0),
}
#: Free points drawn for the training start, the farthest of which is taken.
START_DRAWS = 64


def _starts(learner, reach: float, n: int) -> tuple[tuple[float, float], list]:
    """The training start (the farthest of ``START_DRAWS`` free draws within ``reach`` of the
    target) and ``n`` evaluation starts drawn within ``reach``."""
    import numpy as np

    rng = np.random.default_rng(8)
    tx, ty = learner.world.target
    draws = [learner.free.sample(rng, reach) for _ in range(START_DRAWS)]
    start = max(draws, key=lambda p: (p[0] - tx) ** 2 + (p[1] - ty) ** 2)
    return start, [learner.free.sample(rng, reach) for _ in range(n)]


def _one(case: str, folder: Path, grid_spacing: float | None = None, tiny: bool = False) -> dict:
    """Run one case in this process (its tiny version with ``tiny``); its phases' seconds, the
    peak RSS (MB), and how training and the evaluation went."""
    import numpy as np

    from rbfnav.config import load_preset
    from rbfnav.errors import RbfnavError
    from rbfnav.learning.learner import TDLearner
    from rbfnav.learning.model import planning_memory
    from rbfnav.maps import generate, load_map
    from rbfnav.policy.evaluation import evaluate

    kind, size = CASES[case]
    reach = REACH.get(case, size / 2 if kind == "circles" else 0.0)
    if tiny:
        size, reach = TINY[case]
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
        ts = time.perf_counter()
        start, starts = _starts(learner, reach, 20)
        out["starts_s"] = time.perf_counter() - ts  # drawing the starts, part of the set-up
        out["setup_s"] = time.perf_counter() - t
        out["setup_peak_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
        out["start_m"] = math.dist(start, world.target)
        t = time.perf_counter()
        out["episodes"] = []  # each training episode's seconds and metres driven
        for _ in range(3):
            te = time.perf_counter()
            record, _ = learner.episode(start)
            out["episodes"].append([time.perf_counter() - te, record.path_length])
        out["train_s"] = time.perf_counter() - t
        out["train_success"] = sum(e.success for e in learner.history)
        t = time.perf_counter()
        ev = evaluate(
            world,
            learner.prbf,
            config,
            starts=starts,
            seed=0,
            keep_paths=False,
            memory=planning_memory(learner),
        )
        out["evaluate_s"] = time.perf_counter() - t
        out["success"] = ev.success_rate
        out["path_ratio"] = float(np.median([r.path_ratio for r in ev.rollouts if r.success]))
        out["tiles"] = int(learner.prbf.tiles.sum()) if learner.prbf.lazy else None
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
    p.add_argument(
        "--table",
        type=Path,
        default=None,
        help="print the table of the rows (JSON lines) a run wrote to its standard error, and stop",
    )
    p.add_argument("--one", help=argparse.SUPPRESS)
    args = p.parse_args()
    if args.table is not None:
        _table([json.loads(line) for line in args.table.read_text().splitlines() if line.strip()])
        return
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
    _table(rows)


def _table(rows: list[dict]) -> None:
    """Print the cases' table; the run is the set-up (loading included), training and the
    evaluation, not the making of the map. Ratios are to the first case's, and confined-50's
    also to circles-50's."""
    first = next((r for r in rows if "refused" not in r), None)
    for r in rows:
        if "refused" not in r:
            r["run_s"] = r["setup_s"] + r["train_s"] + r["evaluate_s"]
    keys = ("start_m", "setup_s", "train_s", "evaluate_s", "run_s", "peak_mb")
    print(
        "| case | start m | set-up s | train s | evaluate s | run s | peak RSS MB "
        "| x run | x RSS | trained | evaluated | path ratio |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        if "refused" in r:
            print(f"| {r['case']} | refused: {r['refused']} |" + " |" * 11)
            continue
        cells = " | ".join(f"{r[k]:.1f}" for k in keys)
        ratio = f"{r['run_s'] / first['run_s']:.2f} | {r['peak_mb'] / first['peak_mb']:.2f}"
        judged = f"{r['train_success']}/3 | {r['success']:.0%} | {r['path_ratio']:.3f}"
        print(f"| {r['case']} | {cells} | {ratio} | {judged} |")
    done = {r["case"]: r for r in rows if "refused" not in r}
    if "confined-50" in done and "circles-50" in done:
        c, w = done["confined-50"], done["circles-50"]
        print(
            f"\nconfined-50 against circles-50: run x{c['run_s'] / w['run_s']:.2f}, "
            f"peak RSS x{c['peak_mb'] / w['peak_mb']:.2f}"
        )


if __name__ == "__main__":
    main()
