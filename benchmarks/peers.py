"""The peers benchmark: SB3's PPO, SAC and DQN, the paper's learner and map-knowing planners, one criterion.

    python benchmarks/peers.py --maps paper-fig3 paper-fig5 [MAP.yaml ...] --seeds 3 --out DIR
                               [--only NAME ...] [--ours NAME=CONFIG.yaml ...] [--force]
                               [--report]

Writes DIR/runs/*.json (one per map, contender and seed; reused when their
settings match), DIR/summary.json, DIR/summary.md, DIR/success.png and DIR/checkpoints.png. See
docs/peers.md. Exit status 2 for bad input (one line on stderr), 130 on Ctrl-C.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from rbfnav.errors import RbfnavError
from rbfnav.experiments import peers


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument(
        "--maps",
        nargs="+",
        default=["paper-fig3", "paper-fig5"],
        help="built-in map names or map files (default: paper-fig3 paper-fig5)",
    )
    p.add_argument("--seeds", type=int, default=3, help="training seeds 0..N-1 (default 3)")
    p.add_argument("--out", required=True, help="output directory")
    p.add_argument(
        "--only",
        nargs="+",
        metavar="NAME",
        help="run only these contenders (the others are taken from DIR if there)",
    )
    p.add_argument(
        "--ours",
        nargs="+",
        action="extend",
        default=[],
        metavar="NAME=CONFIG.yaml",
        help="more contenders of our learner: a YAML file of rbfnav.Config fields",
    )
    p.add_argument(
        "--report",
        action="store_true",
        help="run nothing: rewrite the summary and pictures from the results in DIR",
    )
    p.add_argument(
        "--force",
        action="store_true",
        help="rerun the selected contenders even if DIR holds their results",
    )
    p.add_argument("--no-progress", action="store_true", help="no progress bars")
    return p


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    import matplotlib

    matplotlib.use("Agg")
    from rbfnav.viz.peers_plot import plot_checkpoints, plot_success

    def pictures(summary: dict, runs: list[dict]) -> None:
        plot_success(summary, runs, out / "success.png")
        plot_checkpoints(summary, out / "checkpoints.png")

    out = Path(args.out)
    t0 = time.perf_counter()
    try:
        contenders = peers.default_contenders() + [peers.parse_ours(s) for s in args.ours]
        settings = peers.PeerSettings(progress_bar=not args.no_progress)
        summary = peers.run_peers(
            args.maps,
            args.seeds,
            out,
            contenders,
            only=[] if args.report else args.only,
            settings=settings,
            force=args.force,
            on_update=pictures,
        )
    except RbfnavError as exc:
        print(f"peers: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("peers: interrupted", file=sys.stderr)
        return 130
    done = len(summary["runs"])
    print(
        f"{done} runs in {out}; this invocation took {time.perf_counter() - t0:.0f} s; "
        f"table in {out / 'summary.md'}"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
