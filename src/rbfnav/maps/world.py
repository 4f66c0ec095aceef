"""The world: a walled rectangle with obstacles, a target point and a target radius.

Obstacles are rectangles, circles and simple polygons (the YAML format) or an
occupancy grid (ROS maps). For the simulation every obstacle becomes exact
primitives: line segments (polygon and rectangle edges, grid-cell boundaries,
the border wall) and circles. For start sampling and fast marching the world
is rasterised on a fine grid.
"""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

import numpy as np
import shapely
import skfmm
from scipy import ndimage

from ..errors import MapError
from ..progress import bar

#: Fine raster cell size (metres) used for start sampling and fast marching.
FINE_RESOLUTION = 0.02
#: Most cells of a fine raster: a world whose fine raster would be larger (one of more than
#: 40 x 40 m at 2 cm) gets a coarser one (:meth:`World.raster_resolution`); every built-in map
#: keeps its fine raster (depot's has 1.7 M cells).
FINE_CELLS = 4_000_000
#: Coarsest raster cell (metres) of a world of shapes: five default robot radii, so that a
#: start, which needs the robot's radius plus a cell of clearance, is never far from a wall
#: that the robot could reach; with :data:`MAX_RASTER_CELLS` it bounds a world at 4 x 4 km.
COARSEST = 0.5
#: Largest raster the project will allocate (cells); a bigger world is refused.
MAX_RASTER_CELLS = 64_000_000


@dataclass(frozen=True)
class Rectangle:
    """Axis-aligned rectangle obstacle ``[min, max]``."""

    min: tuple[float, float]
    max: tuple[float, float]

    def segments(self) -> np.ndarray:
        (x0, y0), (x1, y1) = self.min, self.max
        return _ring_segments([(x0, y0), (x1, y0), (x1, y1), (x0, y1)])

    def geometry(self) -> shapely.Geometry:
        return shapely.box(*self.min, *self.max)

    def thickness(self) -> float:
        """Its smaller side."""
        return min(self.max[0] - self.min[0], self.max[1] - self.min[1])

    def to_dict(self) -> dict[str, Any]:
        return {"type": "rectangle", "min": list(self.min), "max": list(self.max)}


@dataclass(frozen=True)
class Circle:
    """Circular obstacle."""

    center: tuple[float, float]
    radius: float

    def segments(self) -> np.ndarray:
        return np.zeros((0, 4))

    def geometry(self) -> shapely.Geometry:
        return shapely.Point(self.center).buffer(self.radius, quad_segs=64)

    def thickness(self) -> float:
        """Its diameter."""
        return 2 * self.radius

    def to_dict(self) -> dict[str, Any]:
        return {"type": "circle", "center": list(self.center), "radius": self.radius}


@dataclass(frozen=True)
class Polygon:
    """Simple (non-self-intersecting) polygon obstacle."""

    points: tuple[tuple[float, float], ...]

    def segments(self) -> np.ndarray:
        return _ring_segments(list(self.points))

    def geometry(self) -> shapely.Geometry:
        return shapely.Polygon(self.points)

    def thickness(self) -> float:
        """Twice its area over its perimeter: a thin bar's width, at most its smallest extent."""
        g = self.geometry()
        return 2 * g.area / g.length if g.length > 0 else 0.0

    def to_dict(self) -> dict[str, Any]:
        return {"type": "polygon", "points": [list(p) for p in self.points]}


Obstacle = Rectangle | Circle | Polygon


@dataclass(frozen=True)
class OccupancyGrid:
    """Occupied cells of a ROS-style map; row 0 is the *bottom* row here (already flipped)."""

    occupied: np.ndarray = field(repr=False)
    origin: tuple[float, float]
    resolution: float

    @property
    def shape(self) -> tuple[int, int]:
        return self.occupied.shape  # type: ignore[return-value]

    def lookup(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """Occupied flag of the cells holding points (x, y); points off the grid count as occupied."""
        i = np.floor((np.asarray(x) - self.origin[0]) / self.resolution).astype(np.int64)
        j = np.floor((np.asarray(y) - self.origin[1]) / self.resolution).astype(np.int64)
        ny, nx = self.shape
        inside = (i >= 0) & (i < nx) & (j >= 0) & (j < ny)
        out = np.ones(np.broadcast(i, j).shape, dtype=bool)
        out[inside] = self.occupied[j[inside], i[inside]]
        return out

    def segments(self) -> np.ndarray:
        """Boundaries between occupied and free cells, merged into maximal straight runs."""
        occ = np.pad(self.occupied, 1, constant_values=False)
        ox, oy, h = self.origin[0], self.origin[1], self.resolution
        out = []
        # horizontal edges: between padded rows j-1 and j, i.e. at y = oy + (j-1) h
        diff = occ[1:, :] != occ[:-1, :]
        for j, run_start, run_end in _runs(diff):
            y = oy + j * h
            out.append((ox + (run_start - 1) * h, y, ox + (run_end - 1) * h, y))
        diff = (occ[:, 1:] != occ[:, :-1]).T
        for i, run_start, run_end in _runs(diff):
            x = ox + i * h
            out.append((x, oy + (run_start - 1) * h, x, oy + (run_end - 1) * h))
        return np.array(out, dtype=np.float64).reshape(-1, 4)


def _runs(mask: np.ndarray):
    """Yield (row, start, end) for each maximal run of True in each row of ``mask``."""
    padded = np.zeros((mask.shape[0], mask.shape[1] + 2), dtype=np.int8)
    padded[:, 1:-1] = mask
    d = np.diff(padded, axis=1)
    rows_s, starts = np.nonzero(d == 1)
    _, ends = np.nonzero(d == -1)
    yield from zip(rows_s.tolist(), starts.tolist(), ends.tolist(), strict=True)


def _ring_segments(points: list[tuple[float, float]]) -> np.ndarray:
    p = np.asarray(points, dtype=np.float64)
    q = np.roll(p, -1, axis=0)
    return np.hstack([p, q])


#: Beyond this many obstacles, :meth:`World.occupied` and :meth:`World.clearance` test each
#: chunk of points against the obstacles near it only (the same results).
NEAR_FILTER = 64
#: Points in such a chunk (a path's consecutive points lie close together).
CHUNK = 1024
#: Slack (metres) of the boxes that decide which obstacles are near: floating-point rounding
#: cannot put a point that an obstacle's test would count beyond its box.
BOX_SLACK = 1e-6


def _near(
    xlo: np.ndarray,
    ylo: np.ndarray,
    xhi: np.ndarray,
    yhi: np.ndarray,
    grow: np.ndarray | float,
    px: np.ndarray,
    py: np.ndarray,
) -> np.ndarray:
    """Which boxes [xlo, xhi] x [ylo, yhi], grown by ``grow`` (and BOX_SLACK), meet the box of
    the points (px, py)."""
    g = grow + BOX_SLACK
    return (
        (xhi + g >= px.min())
        & (xlo - g <= px.max())
        & (yhi + g >= py.min())
        & (ylo - g <= py.max())
    )


@dataclass(frozen=True)
class Raster:
    """A fine raster of the world: cell centres and the point-occupancy of each cell."""

    occupied: np.ndarray = field(repr=False)
    x0: float
    y0: float
    hx: float
    hy: float

    @property
    def shape(self) -> tuple[int, int]:
        return self.occupied.shape  # type: ignore[return-value]

    def centres(self) -> tuple[np.ndarray, np.ndarray]:
        ny, nx = self.shape
        xs = self.x0 + (np.arange(nx) + 0.5) * self.hx
        ys = self.y0 + (np.arange(ny) + 0.5) * self.hy
        return xs, ys

    def block(self, box: tuple[float, float, float, float]) -> tuple[int, int, int, int]:
        """(i0, i1, j0, j1): the columns i0..i1-1 and rows j0..j1-1 whose cells cover ``box``
        (xmin, ymin, xmax, ymax), clipped to the raster."""
        ny, nx = self.shape
        i0 = max(0, math.floor((box[0] - self.x0) / self.hx))
        j0 = max(0, math.floor((box[1] - self.y0) / self.hy))
        i1 = min(nx, math.ceil((box[2] - self.x0) / self.hx))
        j1 = min(ny, math.ceil((box[3] - self.y0) / self.hy))
        return i0, i1, j0, j1

    def window(self, i0: int, i1: int, j0: int, j1: int) -> Raster:
        """The block of columns i0..i1-1 and rows j0..j1-1, as a raster of its own."""
        return Raster(
            self.occupied[j0:j1, i0:i1],
            self.x0 + i0 * self.hx,
            self.y0 + j0 * self.hy,
            self.hx,
            self.hy,
        )

    def clearance(self) -> np.ndarray:
        """Distance from each cell centre to the nearest occupied cell or the raster's border
        (a wall)."""
        free = np.pad(~self.occupied, 1, constant_values=False)
        return ndimage.distance_transform_edt(free, sampling=(self.hy, self.hx))[1:-1, 1:-1]

    def clear_of(self, distance: float) -> np.ndarray:
        """Where no occupied cell nor the raster's border lies nearer than ``distance`` to the
        cell's centre: ``clearance() >= distance``, the same cells, by a dilation of the occupied
        cells with a disc of that radius, far cheaper than the distance transform on a large
        raster (no float field, no feature indices)."""
        reach = math.ceil(distance / min(self.hx, self.hy))
        dj, di = np.mgrid[-reach : reach + 1, -reach : reach + 1]
        offsets = np.stack([dj * self.hy, di * self.hx]).astype(np.float64)
        # the distance of each offset as the distance transform computes it, to the bit
        near = np.sqrt(np.add.reduce(offsets * offsets, axis=0)) < distance
        walled = np.pad(self.occupied, 1, constant_values=True)
        return ~ndimage.binary_dilation(walled, structure=near)[1:-1, 1:-1]

    def sample(self, field: np.ndarray, x: float, y: float) -> float:
        """A field on this raster at (x, y), bilinear between cell centres (clamped at the edge)."""
        fi = (x - self.x0) / self.hx - 0.5
        fj = (y - self.y0) / self.hy - 0.5
        return float(ndimage.map_coordinates(field, [[fj], [fi]], order=1, mode="nearest")[0])


class World:
    """A walled rectangle ``bounds = (xmin, ymin, xmax, ymax)`` with obstacles and a target disc.

    Construction validates the world and raises :class:`MapError` when it is
    impossible (target outside the world or inside an obstacle, and so on).
    """

    def __init__(
        self,
        bounds: tuple[float, float, float, float],
        target: tuple[float, float],
        target_radius: float = 0.3,
        obstacles: list[Obstacle] | tuple[Obstacle, ...] = (),
        grid: OccupancyGrid | None = None,
        name: str = "",
        source: str | None = None,
    ):
        self.bounds = tuple(float(b) for b in bounds)
        self.target = (float(target[0]), float(target[1]))
        self.target_radius = float(target_radius)
        self.obstacles = tuple(obstacles)
        self.grid = grid
        self.name = name
        self.source = source
        self._raster_h: float | None = None
        self._validate()

    # --- validation ------------------------------------------------------
    def _fail(self, message: str, fieldname: str | None = None) -> None:
        raise MapError(message, source=self.source, field=fieldname)

    def _validate(self) -> None:
        xmin, ymin, xmax, ymax = self.bounds
        if not all(math.isfinite(b) for b in self.bounds):
            self._fail("world bounds must be finite", "size")
        if not (xmax > xmin and ymax > ymin):
            self._fail("world width and height must be > 0", "size")
        if (cells := float(self.raster_cells())) > MAX_RASTER_CELLS:
            self._fail(
                f"world of {xmax - xmin:g} x {ymax - ymin:g} m is too large: its "
                f"{self.raster_resolution():g} m raster would need {cells:.3g} cells (limit "
                f"{MAX_RASTER_CELLS})",
                "size",
            )
        if not all(math.isfinite(t) for t in self.target):
            self._fail("target must be finite", "target")
        if not (math.isfinite(self.target_radius) and self.target_radius > 0):
            self._fail(f"must be a finite number > 0, got {self.target_radius}", "target_radius")
        tx, ty = self.target
        if not (xmin < tx < xmax and ymin < ty < ymax):
            self._fail(f"target {self.target} lies outside the world {self.bounds}", "target")
        box = shapely.box(*self.bounds)
        for k, ob in enumerate(self.obstacles):
            if not ob.geometry().intersects(box):
                self._fail(f"obstacle {k} lies entirely outside the world", "obstacles")
        if self.occupied(np.array([tx]), np.array([ty]))[0]:
            self._fail(f"target {self.target} lies inside an obstacle", "target")

    # --- geometry for the simulation --------------------------------------
    @cached_property
    def segments(self) -> np.ndarray:
        """All wall segments ``(S, 4)`` as rows ``x1, y1, x2, y2``, the border included."""
        xmin, ymin, xmax, ymax = self.bounds
        parts = [_ring_segments([(xmin, ymin), (xmax, ymin), (xmax, ymax), (xmin, ymax)])]
        parts += [ob.segments() for ob in self.obstacles if not isinstance(ob, Circle)]
        if self.grid is not None:
            parts.append(self.grid.segments())
        return np.ascontiguousarray(np.vstack(parts), dtype=np.float64)

    @cached_property
    def circles(self) -> np.ndarray:
        """All circular obstacles ``(C, 3)`` as rows ``cx, cy, radius``."""
        rows = [(*ob.center, ob.radius) for ob in self.obstacles if isinstance(ob, Circle)]
        return np.array(rows, dtype=np.float64).reshape(-1, 3)

    @cached_property
    def _shapes(self) -> shapely.Geometry | None:
        polys = [ob.geometry() for ob in self.obstacles if not isinstance(ob, Circle)]
        return shapely.union_all(polys) if polys else None

    def occupied(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """True where a point lies outside the world or inside (or on) an obstacle."""
        x = np.asarray(x, dtype=np.float64)
        y = np.asarray(y, dtype=np.float64)
        occ = self._occupied_but_circles(x, y)
        c = self.circles
        if len(c) <= NEAR_FILTER or x.size == 0:
            for cx, cy, r in c:
                occ |= (x - cx) ** 2 + (y - cy) ** 2 <= r * r
            return occ
        # many circles: each chunk of points tests those whose box (and a micrometre) meets it
        px, py, out = x.ravel(), y.ravel(), occ.reshape(-1)
        for s in range(0, px.size, CHUNK):
            cx, cy, o = px[s : s + CHUNK], py[s : s + CHUNK], out[s : s + CHUNK]
            for qx, qy, r in c[_near(c[:, 0], c[:, 1], c[:, 0], c[:, 1], c[:, 2], cx, cy)]:
                o |= (cx - qx) ** 2 + (cy - qy) ** 2 <= r * r
        return out.reshape(occ.shape)

    def _occupied_but_circles(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """:meth:`occupied` by the walls, the other shapes and the grid (not the circles)."""
        xmin, ymin, xmax, ymax = self.bounds
        occ = (x <= xmin) | (x >= xmax) | (y <= ymin) | (y >= ymax)
        if self._shapes is not None:
            occ |= shapely.intersects_xy(self._shapes, x, y)
        if self.grid is not None:
            occ |= self.grid.lookup(x, y)
        return occ

    def clearance(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """Distance from each point to the nearest obstacle surface or wall (0 inside obstacles)."""
        x = np.atleast_1d(np.asarray(x, dtype=np.float64))
        y = np.atleast_1d(np.asarray(y, dtype=np.float64))
        from .. import kernels

        segs, circles = self.segments, self.circles
        if len(segs) + len(circles) <= NEAR_FILTER:
            d = kernels.clearance(segs, circles, x, y)
        else:
            d = np.concatenate(
                [
                    self._clearance_near(x[s : s + CHUNK], y[s : s + CHUNK])
                    for s in range(0, x.size, CHUNK)
                ]
            )
        d[self.occupied(x, y)] = 0.0
        return d

    def _clearance_near(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """:meth:`clearance` of a few points (before the 0 inside obstacles) from the obstacles
        within g of their box, g growing 4-fold for the points that found none that near: an
        obstacle beyond g of the box is beyond g of every point, so a distance found within g
        is the least over all obstacles, the same bits."""
        from .. import kernels

        segs, circles = self.segments, self.circles
        s_lo = np.minimum(segs[:, :2], segs[:, 2:])
        s_hi = np.maximum(segs[:, :2], segs[:, 2:])
        d = np.full(x.shape, np.inf)
        todo = np.ones(x.shape, dtype=bool)
        g = 2.0
        span = max(self.bounds[2] - self.bounds[0], self.bounds[3] - self.bounds[1])
        while todo.any():
            px, py = x[todo], y[todo]
            if g >= 2.0 * span:  # the whole world: every obstacle
                d[todo] = kernels.clearance(segs, circles, px, py)
                break
            near_s = _near(s_lo[:, 0], s_lo[:, 1], s_hi[:, 0], s_hi[:, 1], g, px, py)
            near_c = _near(circles[:, 0], circles[:, 1], circles[:, 0], circles[:, 1],
                           circles[:, 2] + g, px, py)  # fmt: skip
            found = kernels.clearance(
                np.ascontiguousarray(segs[near_s]), np.ascontiguousarray(circles[near_c]), px, py
            )
            ok = found <= g
            idx = np.flatnonzero(todo)
            d[idx[ok]] = found[ok]
            todo[idx[ok]] = False
            g *= 4.0
        return d

    def view_bounds(self, margin: float = 0.5) -> tuple[float, float, float, float]:
        """The part of the world worth drawing: for a map with an occupancy grid, the box of its
        free cells grown by ``margin`` metres (a ROS map's image is often mostly unknown space
        around the building); otherwise the whole world."""
        box = self._free_box
        if box is None:
            return self.bounds
        xmin, ymin, xmax, ymax = self.bounds
        return (
            max(xmin, box[0] - margin),
            max(ymin, box[1] - margin),
            min(xmax, box[2] + margin),
            min(ymax, box[3] + margin),
        )

    @cached_property
    def _free_box(self) -> tuple[float, float, float, float] | None:
        """The box of the occupancy grid's free cells (None without a grid or free cell), found
        once: every panel and every frame of a picture asks for it."""
        if self.grid is None:
            return None
        g = self.grid
        rows = np.flatnonzero((~g.occupied).any(axis=1))
        cols = np.flatnonzero((~g.occupied).any(axis=0))
        if rows.size == 0:
            return None
        h, (ox, oy) = g.resolution, g.origin
        return (
            ox + cols[0] * h,
            oy + rows[0] * h,
            ox + (cols[-1] + 1) * h,
            oy + (rows[-1] + 1) * h,
        )

    # --- rasters --------------------------------------------------------------
    def raster_resolution(self) -> float:
        """The raster's cell size.

        2 cm (for a ROS map, the largest divisor of its cell of at most 2 cm) while that raster
        has at most :data:`FINE_CELLS` cells, as on every built-in map. A larger world's raster
        is coarser: a ROS map's own cells; for a world of shapes, cells as fine as
        :data:`FINE_CELLS` allows, but never coarser than half its thinnest obstacle, so that
        every obstacle covers cell centres across its whole width, nor than :data:`COARSEST`.
        Collisions never use the raster (they are exact), only start sampling, fast marching
        and the map planners. Worked out once per world.
        """
        if self._raster_h is None:
            self._raster_h = self._choose_resolution()
        return self._raster_h

    def _choose_resolution(self) -> float:
        if self.grid is None:
            fine = FINE_RESOLUTION
        else:
            h = self.grid.resolution
            fine = h / math.ceil(h / FINE_RESOLUTION - 1e-9)
        if self.raster_cells(fine) <= FINE_CELLS:
            return fine
        if self.grid is not None:
            return self.grid.resolution
        xmin, ymin, xmax, ymax = self.bounds
        coarse = math.sqrt((xmax - xmin) * (ymax - ymin) / FINE_CELLS)
        thinnest = min((ob.thickness() for ob in self.obstacles), default=math.inf)
        return max(fine, min(coarse, thinnest / 2, COARSEST))

    @property
    def large(self) -> bool:
        """Whether the world's raster has more than :data:`FINE_CELLS` cells: then it is coarser
        than 2 cm (unless its obstacles forbid) and its geodesics are marched in bands."""
        return self.raster_cells() > FINE_CELLS

    def raster_cells(self, h: float | None = None) -> int:
        """The cells of the raster of ``h`` metres (default: the world's own) over the bounds."""
        nx, ny = self._raster_shape(self.raster_resolution() if h is None else h)
        return nx * ny

    def _raster_shape(self, h: float) -> tuple[int, int]:
        """(columns, rows) of the raster of ``h`` metres over the bounds."""
        xmin, ymin, xmax, ymax = self.bounds
        return max(1, math.ceil((xmax - xmin) / h - 1e-9)), max(
            1, math.ceil((ymax - ymin) / h - 1e-9)
        )

    def with_raster_resolution(self, h: float) -> World:
        """The same world with a raster of ``h`` metres (the one of a larger map, say): to
        measure what a coarser raster changes, e.g. in the geodesic optimum."""
        if not (math.isfinite(h) and h > 0):
            raise MapError(f"a raster's cell must be a finite number > 0, got {h}")
        twin = World.from_dict(self.to_dict(), self.grid_array())
        twin._raster_h = float(h)
        twin._validate()
        return twin

    @cached_property
    def raster(self) -> Raster:
        """The world on a grid of :meth:`raster_resolution`: True where a cell centre is occupied."""
        xmin, ymin, xmax, ymax = self.bounds
        nx, ny = self._raster_shape(self.raster_resolution())
        hx, hy = (xmax - xmin) / nx, (ymax - ymin) / ny
        xs = xmin + (np.arange(nx) + 0.5) * hx
        ys = ymin + (np.arange(ny) + 0.5) * hy
        occ = np.empty((ny, nx), dtype=bool)
        rows = bar(
            range(0, ny, 256), desc="rastering the map", unit="band", delay=1.0, leave=False
        )  # shown only when it takes more than a second: a map of tens of millions of cells
        for j0 in rows:  # in bands, to bound memory
            occ[j0 : j0 + 256] = self._occupied_cells(xs, ys[j0 : j0 + 256], hx, hy)
        rows.close()
        return Raster(occ, xmin, ymin, hx, hy)

    def _occupied_cells(self, xs: np.ndarray, ys: np.ndarray, hx: float, hy: float) -> np.ndarray:
        """:meth:`occupied` at every (xs[i], ys[j]), each circle tested only on the cells of its
        bounding box and a cell more (beyond them no point can be inside it): the same result,
        at a cost that grows with the cells the circles cover, not with cells times circles."""
        X, Y = np.meshgrid(xs, ys)
        occ = self._occupied_but_circles(X, Y)
        c = self.circles
        near = (c[:, 1] + c[:, 2] + hy >= ys[0]) & (c[:, 1] - c[:, 2] - hy <= ys[-1])
        for cx, cy, r in c[near]:
            i0, i1 = np.searchsorted(xs, (cx - r - hx, cx + r + hx))
            j0, j1 = np.searchsorted(ys, (cy - r - hy, cy + r + hy))
            if i0 < i1 and j0 < j1:
                sx, sy = X[j0:j1, i0:i1], Y[j0:j1, i0:i1]
                occ[j0:j1, i0:i1] |= (sx - cx) ** 2 + (sy - cy) ** 2 <= r * r
        return occ

    @cached_property
    def raster_clearance(self) -> np.ndarray:
        """Distance from each raster cell centre to the nearest occupied cell or the border wall."""
        return self.raster.clearance()

    def geodesic_field(
        self, inflate: float = 0.0, cells: tuple[int, int, int, int] | None = None
    ) -> tuple[np.ndarray, Raster]:
        """Shortest-path distance from each raster cell centre to the target disc, by fast
        marching (scikit-fmm), and the raster it is on; NaN where unreachable.

        With ``inflate`` > 0 the obstacles are first grown by that many metres (outside the
        target disc): the shortest way of a body that keeps that clearance. ``cells`` =
        (i0, i1, j0, j1): only that block of the raster, whose edge then counts as a wall.
        """
        full = self.raster
        i0, i1, j0, j1 = cells or (0, full.shape[1], 0, full.shape[0])
        r = full.window(i0, i1, j0, j1)
        xs, ys = r.centres()
        tx, ty = self.target
        phi = np.hypot(xs[None, :] - tx, ys[:, None] - ty) - self.target_radius
        blocked = r.occupied
        if inflate > 0:
            near = self.raster_clearance[j0:j1, i0:i1] < inflate
            blocked = blocked | (near & (phi > 0))
        d = skfmm.distance(np.ma.MaskedArray(phi, blocked), dx=[r.hy, r.hx])
        dist = np.ma.filled(d.astype(np.float64), np.nan)
        return np.maximum(dist, 0.0), r

    # --- serialisation ------------------------------------------------------
    def to_dict(self) -> dict[str, Any]:
        """Plain data describing the world; an occupancy grid's cells go in :meth:`grid_array`."""
        d: dict[str, Any] = {
            "name": self.name,
            "bounds": list(self.bounds),
            "target": list(self.target),
            "target_radius": self.target_radius,
            "obstacles": [ob.to_dict() for ob in self.obstacles],
        }
        if self.grid is not None:
            d["grid"] = {"origin": list(self.grid.origin), "resolution": self.grid.resolution}
        return d

    def digest(self) -> str:
        """SHA-256 of what the world is (its geometry, target and grid cells, not its name):
        equal worlds, equal digests, whichever file they came from."""
        data = {k: v for k, v in self.to_dict().items() if k != "name"}
        h = hashlib.sha256(json.dumps(data, sort_keys=True).encode())
        if self.grid is not None:
            occ = np.ascontiguousarray(self.grid.occupied, dtype=np.uint8)
            h.update(repr(occ.shape).encode())
            h.update(occ.tobytes())
        return h.hexdigest()

    def grid_array(self) -> np.ndarray | None:
        """The occupancy grid's cells (bottom row first) as uint8, or None."""
        return None if self.grid is None else self.grid.occupied.astype(np.uint8)

    @classmethod
    def from_dict(cls, d: dict[str, Any], grid: np.ndarray | None = None) -> World:
        """Rebuild a world written by :meth:`to_dict` (and :meth:`grid_array`)."""
        obstacles: list[Obstacle] = []
        for ob in d.get("obstacles", []):
            if ob["type"] == "rectangle":
                obstacles.append(Rectangle(tuple(ob["min"]), tuple(ob["max"])))
            elif ob["type"] == "circle":
                obstacles.append(Circle(tuple(ob["center"]), float(ob["radius"])))
            else:
                obstacles.append(Polygon(tuple(tuple(p) for p in ob["points"])))
        occ = None
        if "grid" in d:
            if grid is None:
                raise MapError("the world has an occupancy grid but its cells are missing")
            g = d["grid"]
            occ = OccupancyGrid(np.asarray(grid, dtype=bool), tuple(g["origin"]), g["resolution"])
        return cls(
            tuple(d["bounds"]),
            tuple(d["target"]),
            d["target_radius"],
            obstacles,
            occ,
            d.get("name", ""),
        )

    def __repr__(self) -> str:
        return (
            f"World(name={self.name!r}, bounds={self.bounds}, target={self.target}, "
            f"obstacles={len(self.obstacles)}, grid={self.grid is not None})"
        )
