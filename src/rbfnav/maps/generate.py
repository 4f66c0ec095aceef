"""Generated maps, of both formats: the fresh maps of the fast preset's tests (docs/beyond.md).

Each function writes one map into a folder and returns its path; ``seed``
varies the layout. ``python -m rbfnav.maps.generate DIR [SEED]`` writes the
set the tests use (seed 0 by default), so that the measurements in
docs/beyond.md can be rerun.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import yaml
from PIL import Image


def _write(path: Path, data: dict) -> Path:
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def _r(v: float) -> float:
    """A plain float rounded to the millimetre (YAML-safe)."""
    return round(float(v), 3)


def _rect(x0: float, y0: float, x1: float, y1: float) -> dict:
    return {"type": "rectangle", "min": [_r(x0), _r(y0)], "max": [_r(x1), _r(y1)]}


def rooms_yaml(folder: Path, seed: int = 0) -> Path:
    """Three rooms along the top of a 12 x 9 m hall, each with a door at a random place in its
    bottom wall; the target is in the hall's bottom right."""
    rng = np.random.default_rng([seed, 1])
    t = 0.15
    out = []
    x = 0.0
    for lo in (0.0, 4.0 + t, 8.0 + t):  # the rooms' bottom wall, with one door per room
        width = rng.uniform(1.0, 1.4)
        door = lo + rng.uniform(0.4, 4.0 - t - width - 0.4)
        out.append(_rect(x, 5.0, door, 5.0 + t))
        x = door + width
    out.append(_rect(x, 5.0, 12.0, 5.0 + t))
    out += [_rect(xw, 5.0, xw + t, 9.0) for xw in (4.0, 8.0)]  # the walls between the rooms
    out.append(_rect(3.0, 1.5, 6.0, 2.5))  # a block in the hall
    data = {
        "name": f"rooms-{seed}",
        "size": [12.0, 9.0],
        "target": [10.5, 1.5],
        "target_radius": 0.3,
        "obstacles": out,
    }
    return _write(folder / f"rooms-{seed}.yaml", data)


def u_trap_yaml(folder: Path, seed: int = 0) -> Path:
    """A concave U whose opening faces the start side (left), between the starts and the target."""
    rng = np.random.default_rng([seed, 2])
    t = 0.2
    cy = 5.0 + rng.uniform(-0.5, 0.5)
    half = rng.uniform(1.8, 2.4)
    depth = rng.uniform(2.0, 3.0)
    x1 = 6.5
    obstacles = [
        _rect(x1 - t, cy - half, x1, cy + half),  # the U's bottom, facing the target
        _rect(x1 - depth, cy + half - t, x1, cy + half),  # upper arm, open to the left
        _rect(x1 - depth, cy - half, x1, cy - half + t),  # lower arm
    ]
    data = {
        "name": f"u-trap-{seed}",
        "size": [10.0, 10.0],
        "target": [8.8, _r(cy)],
        "target_radius": 0.3,
        "obstacles": obstacles,
    }
    return _write(folder / f"u-trap-{seed}.yaml", data)


def clutter_yaml(folder: Path, seed: int = 0) -> Path:
    """A 10 x 10 m field of 14 random circles and 6 random triangles and quadrilaterals."""
    rng = np.random.default_rng([seed, 3])
    target = (8.5, 8.5)
    obstacles: list[dict] = []
    placed: list[tuple[float, float, float]] = []

    def fits(x: float, y: float, r: float) -> bool:
        if np.hypot(x - target[0], y - target[1]) < r + 1.0:
            return False
        return all(np.hypot(x - a, y - b) > r + c + 0.7 for a, b, c in placed)

    while len(placed) < 14:
        x, y, r = rng.uniform(0.8, 9.2), rng.uniform(0.8, 9.2), rng.uniform(0.2, 0.5)
        if fits(x, y, r):
            placed.append((x, y, r))
            obstacles.append({"type": "circle", "center": [_r(x), _r(y)], "radius": _r(r)})
    polys = 0
    while polys < 6:
        x, y, r = rng.uniform(1.0, 9.0), rng.uniform(1.0, 9.0), rng.uniform(0.4, 0.7)
        if not fits(x, y, r):
            continue
        n = int(rng.integers(3, 5))
        angles = np.sort(rng.uniform(0, 2 * np.pi, n))
        if np.max(np.diff(np.r_[angles, angles[0] + 2 * np.pi])) > 0.8 * np.pi:
            continue  # too thin a sliver
        pts = [[_r(x + r * np.cos(a)), _r(y + r * np.sin(a))] for a in angles]
        placed.append((x, y, r))
        obstacles.append({"type": "polygon", "points": pts})
        polys += 1
    data = {
        "name": f"clutter-{seed}",
        "size": [10.0, 10.0],
        "target": list(target),
        "target_radius": 0.3,
        "obstacles": obstacles,
    }
    return _write(folder / f"clutter-{seed}.yaml", data)


def rooms_ros(folder: Path, seed: int = 0) -> Path:
    """A ROS map_server map (PGM, 5 cm cells) of four rooms with doors in the walls between them."""
    rng = np.random.default_rng([seed, 4])
    res = 0.05
    w, h = 200, 160  # 10 x 8 m
    px = np.full((h, w), 254, dtype=np.uint8)
    px[:, :2] = px[:, -2:] = 0
    px[:2, :] = px[-2:, :] = 0
    px[:, 98:102] = 0  # vertical wall at x = 4.9..5.1 m
    px[78:82, :] = 0  # horizontal wall at y = 3.9..4.1 m (image rows count from the top)
    for lo, hi, vertical in ((4, 76, True), (84, 156, True), (4, 96, False), (104, 196, False)):
        size = int(rng.integers(22, 29))  # 1.1 .. 1.4 m doors
        at = int(rng.integers(lo, hi - size))
        if vertical:
            px[at : at + size, 98:102] = 254
        else:
            px[78:82, at : at + size] = 254
    px[20:40, 120:140] = 205  # a patch of unknown cells (an obstacle), x 6-7 m, y 6-7 m
    Image.fromarray(px).save(folder / f"rooms-ros-{seed}.pgm")
    data = {
        "image": f"rooms-ros-{seed}.pgm",
        "resolution": res,
        "origin": [0.0, 0.0, 0.0],
        "negate": 0,
        "occupied_thresh": 0.65,
        "free_thresh": 0.196,
        "target": [8.5, 6.5],
    }
    return _write(folder / f"rooms-ros-{seed}.yaml", data)


#: The robot's diameter (Config's robot_radius 0.1 m), the unit of the passages below.
DIAMETER = 0.2


def narrow_passage_yaml(folder: Path, seed: int = 0) -> Path:
    """A wall across a 10 x 10 m world whose one way through is a passage 2 to 3 robot diameters
    wide and 1 m long (two walls' thickness), at a random place; the target behind it."""
    rng = np.random.default_rng([seed, 5])
    width = rng.uniform(2.0, 3.0) * DIAMETER
    at = rng.uniform(1.5, 8.5 - width)
    data = {
        "name": f"narrow-passage-{seed}",
        "size": [10.0, 10.0],
        "target": [_r(rng.uniform(2.0, 8.0)), 8.5],
        "target_radius": 0.3,
        "obstacles": [_rect(0.0, 4.5, at, 5.5), _rect(at + width, 4.5, 10.0, 5.5)],
    }
    return _write(folder / f"narrow-passage-{seed}.yaml", data)


def dead_end_yaml(folder: Path, seed: int = 0) -> Path:
    """A corridor 1 m wide that points at the target from the start side and ends in a wall just
    short of it, in front of a wall across the world open at one end (a dead end on the straight
    way; the way round is along the wall)."""
    rng = np.random.default_rng([seed, 6])
    t = 0.15
    cx = rng.uniform(3.5, 6.5)
    gap_left = bool(rng.integers(0, 2))
    wall = _rect(1.5, 6.0, 10.0, 6.0 + t) if gap_left else _rect(0.0, 6.0, 8.5, 6.0 + t)
    data = {
        "name": f"dead-end-{seed}",
        "size": [10.0, 10.0],
        "target": [_r(cx), 8.5],
        "target_radius": 0.3,
        "obstacles": [
            wall,  # the corridor's end is this wall
            _rect(cx - 0.5 - t, 2.5, cx - 0.5, 6.0),  # the corridor's sides, open at the bottom
            _rect(cx + 0.5, 2.5, cx + 0.5 + t, 6.0),
        ],
    }
    return _write(folder / f"dead-end-{seed}.yaml", data)


def door_trap_yaml(folder: Path, seed: int = 0) -> Path:
    """A wall across the world with a slit narrower than the body on the straight way to the
    target, and 2 to 3 m to one side a door 2 to 3 robot diameters wide: the trap of the issue on
    real maps (benchmarks/maps/narrow-door.yaml is one such map, drawn by hand)."""
    rng = np.random.default_rng([seed, 7])
    t = 0.2
    tx = rng.uniform(4.0, 6.0)
    slit = rng.uniform(0.5, 0.9) * DIAMETER
    door = rng.uniform(2.0, 3.0) * DIAMETER
    side = 1.0 if rng.integers(0, 2) else -1.0
    dx = tx + side * rng.uniform(2.0, 3.0)  # the door's centre
    cuts = sorted([(tx - slit / 2, tx + slit / 2), (dx - door / 2, dx + door / 2)])
    edges = [0.0, cuts[0][0], cuts[0][1], cuts[1][0], cuts[1][1], 10.0]
    data = {
        "name": f"door-trap-{seed}",
        "size": [10.0, 10.0],
        "target": [_r(tx), 8.5],
        "target_radius": 0.3,
        "obstacles": [_rect(edges[i], 4.9, edges[i + 1], 4.9 + t) for i in (0, 2, 4)],
    }
    return _write(folder / f"door-trap-{seed}.yaml", data)


def circles_yaml(
    folder: Path,
    size: float,
    seed: int = 0,
    *,
    density: float = 0.01,
    radius: tuple[float, float] = (0.3, 1.5),
    start: tuple[float, float] | None = None,
    target: tuple[float, float] | None = None,
    keep_clear: float = 2.0,
) -> Path:
    """A square world ``size`` metres on a side with round obstacles at ``density`` per m² (1 per
    100 m² by default), radii uniform in ``radius``, none within ``keep_clear`` of ``start`` or
    ``target`` (by default 10% of the side from the bottom-left corner, and the world's centre).
    The large worlds of ``benchmarks/large_maps.py``."""
    rng = np.random.default_rng([seed, 8])
    side = float(size)
    target = target if target is not None else (side / 2, side / 2)
    start = start if start is not None else (0.1 * side, 0.1 * side)
    n = round(density * side * side)
    lo, hi = radius
    xy = rng.uniform(0.0, side, (n, 2))
    r = rng.uniform(lo, hi, n)
    keep = np.ones(n, dtype=bool)
    for px, py in (start, target):
        keep &= np.hypot(xy[:, 0] - px, xy[:, 1] - py) > r + keep_clear
    inside = (xy - r[:, None] > 0).all(axis=1) & (xy + r[:, None] < side).all(axis=1)
    keep &= inside
    obstacles = [
        {"type": "circle", "center": [_r(x), _r(y)], "radius": _r(rr)}
        for (x, y), rr in zip(xy[keep], r[keep], strict=True)
    ]
    data = {
        "name": f"circles-{side:g}m-{seed}",
        "size": [side, side],
        "target": [_r(target[0]), _r(target[1])],
        "target_radius": 0.3,
        "obstacles": obstacles,
    }
    return _write(folder / f"circles-{side:g}m-{seed}.yaml", data)


def corridors_ros(
    folder: Path, pixels: int = 8000, seed: int = 0, *, resolution: float = 0.05
) -> Path:
    """A ROS map_server map (PGM) ``pixels`` square at ``resolution`` m per pixel: a grid of
    corridors 3 m wide every 20 m, the blocks between them divided into rooms by walls 0.2 m
    thick with a door 1.2 m wide into the corridor; the target in the middle of the map, at a
    corridor crossing. The ROS case of ``benchmarks/large_maps.py`` (8000 pixels: 400 m)."""
    rng = np.random.default_rng([seed, 9])
    res = float(resolution)
    n = int(pixels)
    cell = round(20.0 / res)  # corridors every 20 m
    corridor = round(3.0 / res)
    wall = max(1, round(0.2 / res))
    door = round(1.2 / res)
    px = np.full((n, n), 254, dtype=np.uint8)
    px[:, :wall] = px[:, -wall:] = 0
    px[:wall, :] = px[-wall:, :] = 0
    for b0 in range(0, n, cell):  # a block's walls, inside the corridors that frame it
        lo, hi = b0 + corridor, min(b0 + cell, n)
        if hi - lo <= 2 * wall + door:
            continue
        for c0 in range(0, n, cell):
            clo, chi = c0 + corridor, min(c0 + cell, n)
            if chi - clo <= 2 * wall + door:
                continue
            px[lo : lo + wall, clo:chi] = 0  # the block's four walls
            px[hi - wall : hi, clo:chi] = 0
            px[lo:hi, clo : clo + wall] = 0
            px[lo:hi, chi - wall : chi] = 0
            mid = (clo + chi) // 2  # a wall across the block: two rooms
            px[lo:hi, mid : mid + wall] = 0
            for a, b in ((clo + wall, mid), (mid + wall, chi - wall)):  # one door per room
                if b - a > door:
                    at = int(rng.integers(a, b - door))
                    px[lo : lo + wall, at : at + door] = 254
    centre = (n // cell // 2) * cell + corridor // 2  # a corridor crossing near the middle
    name = f"corridors-{n}px-{seed}"
    Image.fromarray(px).save(folder / f"{name}.pgm")
    data = {
        "image": f"{name}.pgm",
        "resolution": res,
        "origin": [0.0, 0.0, 0.0],
        "negate": 0,
        "occupied_thresh": 0.65,
        "free_thresh": 0.196,
        "target": [_r(centre * res), _r((n - centre) * res)],
    }
    return _write(folder / f"{name}.yaml", data)


MAKERS = (
    rooms_yaml,
    u_trap_yaml,
    clutter_yaml,
    rooms_ros,
    narrow_passage_yaml,
    dead_end_yaml,
    door_trap_yaml,
)


def write_all(folder: Path, seed: int = 0) -> list[Path]:
    """Every fresh map for ``seed`` into ``folder``."""
    folder.mkdir(parents=True, exist_ok=True)
    return [make(folder, seed) for make in MAKERS]


if __name__ == "__main__":
    for p in write_all(Path(sys.argv[1]), int(sys.argv[2]) if len(sys.argv) > 2 else 0):
        print(p)
