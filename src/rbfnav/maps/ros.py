"""ROS map_server / Nav2 occupancy maps: a YAML header and a PGM or PNG image.

    image: office.pgm          # relative to the YAML file
    resolution: 0.05           # metres per pixel
    origin: [-1.0, -2.0, 0.0]  # the lower-left pixel's corner, and a yaw (must be 0)
    negate: 0
    occupied_thresh: 0.65
    free_thresh: 0.196
    mode: trinary              # optional; only trinary is supported
    target: [3.0, 1.5]         # rbfnav's extra keys (or --target X,Y)
    target_radius: 0.3

Trinary interpretation: with p = (255 - value) / 255 (or value / 255 when
``negate``), a pixel is occupied when p > occupied_thresh, free when
p < free_thresh, and unknown otherwise; unknown pixels count as obstacles.
Row 0 of the image is the top of the map.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from PIL import Image, UnidentifiedImageError

from ..errors import MapError
from .world import OccupancyGrid, World
from .yaml_format import number, parse_yaml_text, point

_KEYS = {
    "image",
    "resolution",
    "origin",
    "negate",
    "occupied_thresh",
    "free_thresh",
    "mode",
    "target",
    "target_radius",
    "name",
}
_REQUIRED = ("image", "resolution", "origin", "occupied_thresh", "free_thresh")
#: Largest image accepted (pixels); bigger ones are refused before decoding. 8000 x 8000, a
#: 400 m square at 0.05 m: as many cells as the largest raster (``world.MAX_RASTER_CELLS``), which
#: such a map's raster is (at its own resolution).
MAX_PIXELS = 64_000_000


def _read_image(path: Path, source: str) -> np.ndarray:
    """Pixel values in [0, 1] (colour channels averaged, as map_server does)."""
    if not path.is_file():
        raise MapError(f"image file not found: {path.name}", source=source, field="image")
    try:
        with Image.open(path) as img:
            if img.width * img.height > MAX_PIXELS:
                raise MapError(
                    f"image of {img.width} x {img.height} pixels is too large (limit {MAX_PIXELS})",
                    source=source,
                    field="image",
                )
            img.load()
            # in place: an image of 64 M pixels is 512 MB as floats, and each copy as much again
            if img.mode in ("I;16", "I;16B", "I;16L", "I"):
                a = np.array(img, dtype=np.float64)
                a /= 65535.0 if a.max() > 255 else 255.0
                return a
            if img.mode == "L":
                a = np.array(img, dtype=np.float64)
                a /= 255.0
                return a
            return np.asarray(img.convert("RGB"), dtype=np.float64).mean(axis=2) / 255.0
    except MapError:
        raise
    except Image.DecompressionBombError:  # Pillow's own guard, for images far over ours
        raise MapError(
            f"image {path.name} is too large (limit {MAX_PIXELS} pixels)",
            source=source,
            field="image",
        ) from None
    except (UnidentifiedImageError, OSError, ValueError, SyntaxError) as exc:
        raise MapError(
            f"corrupt or unreadable image {path.name}: {exc}", source=source, field="image"
        ) from None


def load_ros(
    path: str | Path, target: tuple[float, float] | None = None, data: Any = None
) -> World:
    """Load a ROS occupancy map; ``target`` overrides (or supplies) the target."""
    path = Path(path)
    src = str(path)
    if data is None:
        data = parse_yaml_text(path)
    if not isinstance(data, dict):
        raise MapError("expected a mapping", source=src)
    unknown = set(map(str, data)) - _KEYS
    if unknown:
        raise MapError(f"unknown key(s): {', '.join(sorted(unknown))}", source=src)
    for key in _REQUIRED:
        if key not in data:
            raise MapError("missing required key", source=src, field=key)
    if not isinstance(data["image"], str) or not data["image"]:
        raise MapError("expected an image file name", source=src, field="image")
    res = number(data["resolution"], src, "resolution", positive=True)
    origin = data["origin"]
    if not isinstance(origin, list | tuple) or len(origin) != 3:
        raise MapError(f"expected [x, y, yaw], got {origin!r}", source=src, field="origin")
    ox, oy = number(origin[0], src, "origin"), number(origin[1], src, "origin")
    if number(origin[2], src, "origin") != 0.0:
        raise MapError("a rotated map (yaw != 0) is not supported", source=src, field="origin")
    negate = data.get("negate", 0)
    if negate not in (0, 1, True, False):
        raise MapError(f"must be 0 or 1, got {negate!r}", source=src, field="negate")
    occ_t = number(data["occupied_thresh"], src, "occupied_thresh")
    free_t = number(data["free_thresh"], src, "free_thresh")
    if not 0.0 <= free_t < occ_t <= 1.0:
        raise MapError(
            f"thresholds must satisfy 0 <= free_thresh < occupied_thresh <= 1 (got {free_t:g}, {occ_t:g})",
            source=src,
            field="free_thresh",
        )
    mode = data.get("mode", "trinary")
    if mode != "trinary":
        raise MapError(f"only mode 'trinary' is supported, got {mode!r}", source=src, field="mode")
    if target is None:
        if "target" not in data:
            raise MapError(
                "no target: add 'target: [x, y]' to the map file, or give one (rbfnav's "
                "--target X,Y, load_map(..., target=(x, y)), gym.make(..., target=(x, y)))",
                source=src,
                field="target",
            )
        target = point(data["target"], src, "target")
    radius = number(data.get("target_radius", 0.3), src, "target_radius", positive=True)
    name = data.get("name", path.stem)
    if not isinstance(name, str):
        raise MapError(f"expected a string, got {name!r}", source=src, field="name")

    p = _read_image(path.parent / data["image"], src)
    if not negate:
        np.subtract(1.0, p, out=p)  # in place, as 1.0 - p would give it
    free = p < free_t
    occupied = ~free  # occupied (p > occupied_thresh) and unknown both block
    grid = OccupancyGrid(np.ascontiguousarray(occupied[::-1]), (ox, oy), res)
    ny, nx = occupied.shape
    bounds = (ox, oy, ox + nx * res, oy + ny * res)
    return World(bounds, target, radius, grid=grid, name=name, source=src)
