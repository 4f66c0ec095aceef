"""How far the geodesic optimum of a coarse raster is from the 2 cm one, on the built-in maps.

    python benchmarks/geodesic_error.py [--cells 0.05 0.1 0.2 0.3] [--maps NAME ...] [--margin M]

A large map's raster is coarser than 2 cm (``World.raster_resolution``), so the shortest way
that the path ratio divides by is measured on that coarser raster. This measures the cost on
the maps where both can be had: for the 100 blocked starts of criterion v2 (the body's optimum,
obstacles grown by the robot's radius), the geodesic on each coarser raster against the 2 cm
(or finer) one, and prints the median and largest relative error. The banded march of a large
map (``BandedGeodesic``, its first boxes ``--margin`` metres around the start and the target)
against the whole raster's, on the same raster, is printed as well.
"""

from __future__ import annotations

import argparse

import numpy as np

from rbfnav import Config, load_map
from rbfnav.maps import builtin_names
from rbfnav.policy.evaluation import BandedGeodesic, Geodesic, blocked_starts


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--cells", nargs="+", type=float, default=[0.05, 0.1, 0.2, 0.3])
    p.add_argument("--maps", nargs="+", default=builtin_names())
    p.add_argument("--margin", type=float, default=BandedGeodesic.MARGIN)
    args = p.parse_args()
    config = Config()
    print("| map | raster (m) | median relative error | largest | banded vs whole, largest |")
    print("|---|---|---|---|---|")
    for name in args.maps:
        world = load_map(name)
        starts = blocked_starts(world, config, 100, 0)
        fine = Geodesic(world, config.robot_radius)
        ref = np.array([fine(*s) for s in starts])
        band = BandedGeodesic(world, config.robot_radius)
        band.MARGIN = args.margin
        banded = np.array([band(*s) for s in starts])
        gap = np.nanmax(np.abs(banded - ref) / ref)
        print(f"| {name} | {world.raster_resolution():.3f} | 0 | 0 | {gap:.1e} |")
        for h in args.cells:
            coarse = Geodesic(world.with_raster_resolution(h), config.robot_radius)
            got = np.array([coarse(*s) for s in starts])
            rel = np.abs(got - ref) / ref
            print(f"| {name} | {h:g} | {np.nanmedian(rel):.2%} | {np.nanmax(rel):.2%} | |")


if __name__ == "__main__":
    main()
