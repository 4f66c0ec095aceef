"""Facts about maps quoted in docs/maps.md: the narrowest gap between obstacles, and how far by
path free space is compared with the straight line.

    python benchmarks/map_facts.py [MAP ...]   (default: paper-fig6 paper-fig6-traps)

For each map: the least distance between two obstacles (shapely), and the median and 90th
percentile, over 300 seeded uniform free starts, of the body's geodesic to the target disc over
the straight distance to it.
"""

from __future__ import annotations

import itertools
import math
import sys

import numpy as np
import shapely

from rbfnav import Config, load_map
from rbfnav.policy.evaluation import eval_starts, geodesic


def main() -> None:
    names = sys.argv[1:] or ["paper-fig6", "paper-fig6-traps"]
    print("| map | narrowest gap between obstacles (m) | geodesic / straight, median | p90 |")
    print("|---|---|---|---|")
    for name in names:
        world = load_map(name)
        shapes = [o.geometry() for o in world.obstacles]
        # touching pieces (one cup's walls) form one obstacle
        merged = shapely.union_all(shapes)
        parts = list(getattr(merged, "geoms", [merged]))
        gap = min((a.distance(b) for a, b in itertools.combinations(parts, 2)), default=math.inf)
        geo = geodesic(world, Config().robot_radius)
        tx, ty = world.target
        ratios = [
            geo(x, y) / (math.hypot(x - tx, y - ty) - world.target_radius)
            for x, y in eval_starts(world, Config(), 300, 1)
        ]
        print(f"| {name} | {gap:.3f} | {np.median(ratios):.2f} | {np.percentile(ratios, 90):.2f} |")


if __name__ == "__main__":
    main()
