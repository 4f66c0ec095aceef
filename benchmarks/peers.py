"""The peers benchmark: the same as ``rbfnav peers`` (see ``rbfnav peers --help`` and docs/peers.md).

    python benchmarks/peers.py --maps paper-fig3 paper-fig5 [MAP.yaml ...] --seeds 3 --out DIR
                               [--only NAME ...] [--ours NAME=CONFIG.yaml ...] [--force]
                               [--report] [--no-progress]

Kept so that older commands still work; it forwards its arguments to ``rbfnav peers``.
"""

from __future__ import annotations

import sys

from rbfnav.cli import main as rbfnav


def main(argv: list[str] | None = None) -> int:
    """``rbfnav peers ARGV``: its exit status (2 for bad input, 130 on Ctrl-C)."""
    return rbfnav(["peers", *(sys.argv[1:] if argv is None else argv)])


if __name__ == "__main__":
    sys.exit(main())
