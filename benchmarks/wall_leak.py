"""The leak of V through thin walls (docs/maps.md, paper-fig6-thick): V just under the top wall,
straight below the target, against the value of the way round, under the `paper` reading.

    python benchmarks/wall_leak.py [--episodes 200] [--seed 0]
"""

from __future__ import annotations

import argparse

import rbfnav
from rbfnav.experiments.readings import load_reading
from rbfnav.policy.evaluation import geodesic

#: (map, a point 0.1 m under the lower face of the wall below the target)
POINTS = (("paper-fig6", (1.5, 7.4)), ("paper-fig6-thick", (1.5, 7.25)))


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--episodes", type=int, default=200)
    p.add_argument("--seed", type=int, default=0)
    args = p.parse_args()
    cfg = load_reading("paper").config()
    print("| map | point | geodesic | r gamma^(d/0.2) | V untrained | V after training |")
    print("|---|---|---|---|---|---|")
    for name, (x, y) in POINTS:
        world = rbfnav.load_map(name)
        d = geodesic(world, cfg.robot_radius)(x, y)
        ideal = cfg.reward * cfg.gamma ** (d / cfg.step_length)
        learner = rbfnav.TDLearner(world, cfg, seed=args.seed)
        before = float(learner.prbf(x, y))
        learner.learn(args.episodes)
        after = float(learner.prbf(x, y))
        print(
            f"| {name} | ({x}, {y}) | {d:.1f} m | {ideal:.2g} | {before:.2g} | {after:.3g} "
            f"({after / ideal:.1f} times) |"
        )


if __name__ == "__main__":
    main()
