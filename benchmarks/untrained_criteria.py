"""The untrained policies against criteria v1 and v2, on every built-in map.

The question behind criterion v2: does a learner meet the criterion before it has learned?
For the paper's learner (``Config()``) and the fast preset, untrained (seed 0), this evaluates
the greedy policy on 100 uniform starts (v1) and on 100 blocked starts against the body's
geodesic (v2), and prints each criterion's verdict and figures.

    python benchmarks/untrained_criteria.py
    python benchmarks/untrained_criteria.py --write   # only v2 for Config(): the table `rbfnav maps` shows

``--write`` stores, for every built-in map, whether the untrained paper learner (``Config()``,
seed 0) meets criterion v2, with its figures, in ``src/rbfnav/maps/builtin/untrained.json``
(``tests/maps/test_builtin.py`` checks the stored verdicts against a fresh evaluation).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import rbfnav
from rbfnav.config import load_preset
from rbfnav.experiments.protocol import CRITERIA
from rbfnav.policy.evaluation import eval_starts

UNTRAINED = Path(__file__).parents[1] / "src" / "rbfnav" / "maps" / "builtin" / "untrained.json"


def _fmt(v: float | None) -> str:
    return "inf" if v is None else f"{v:.2f}"


def untrained_v2(name: str) -> dict:
    """Whether the untrained paper learner meets criterion v2 on the built-in map ``name``, and
    its figures (success rate, median and 90th-percentile path ratio; None: infinite)."""
    world = rbfnav.load_map(name)
    config = rbfnav.Config()
    crit = CRITERIA["v2"]
    prbf = rbfnav.TDLearner(world, config, seed=0).prbf
    ev = rbfnav.evaluate(
        world, prbf, config, starts=eval_starts(world, config, 100, 0, crit.starts), seed=0,
        optimum=crit.optimum, keep_paths=False, clearance=False,
    )  # fmt: skip
    c = crit.judge(ev)

    def r(v: float | None) -> float | None:
        return None if v is None else round(v, 3)

    return {"met": bool(c.met), "success_rate": r(c.success_rate),
            "path_ratio_median": r(c.path_ratio_median), "path_ratio_p90": r(c.path_ratio_p90)}  # fmt: skip


def main() -> None:
    if sys.argv[1:] == ["--write"]:
        table = {name: untrained_v2(name) for name in rbfnav.builtin_names()}
        UNTRAINED.write_text(json.dumps(table, indent=1, sort_keys=True) + "\n")
        print(f"wrote {UNTRAINED}")
        return
    for name in rbfnav.builtin_names():
        world = rbfnav.load_map(name)
        for label, config in (("paper", rbfnav.Config()), ("fast", load_preset("fast"))):
            prbf = rbfnav.TDLearner(world, config, seed=0).prbf
            row = [f"{name:<11} {label:<6}"]
            for crit in (CRITERIA["v1"], CRITERIA["v2"]):
                starts = eval_starts(world, config, 100, 0, crit.starts)
                ev = rbfnav.evaluate(
                    world,
                    prbf,
                    config,
                    starts=starts,
                    seed=0,
                    optimum=crit.optimum,
                    keep_paths=False,
                    clearance=False,
                )
                c = crit.judge(ev)
                row.append(
                    f"{crit.name}: met {c.met!s:<5} success {c.success_rate:.2f} median "
                    f"{_fmt(c.path_ratio_median)} p90 {_fmt(c.path_ratio_p90)}"
                )
            print(" | ".join(row))


if __name__ == "__main__":
    main()
