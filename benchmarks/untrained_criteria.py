"""The untrained policies against criteria v1 and v2, on every built-in map.

The question behind criterion v2: does a learner meet the criterion before it has learned?
For the paper's learner (``Config()``) and the fast preset, untrained (seed 0), this evaluates
the greedy policy on 100 uniform starts (v1) and on 100 blocked starts against the body's
geodesic (v2), and prints each criterion's verdict and figures.

    python benchmarks/untrained_criteria.py
"""

from __future__ import annotations

import rbfnav
from rbfnav.config import load_preset
from rbfnav.experiments.protocol import CRITERIA
from rbfnav.policy.evaluation import eval_starts


def _fmt(v: float | None) -> str:
    return "inf" if v is None else f"{v:.2f}"


def main() -> None:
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
