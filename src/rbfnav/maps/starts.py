"""Start points: uniform over the free space connected to the target, or gradual (section 4.3).

The free space is that of the robot's body: points whose clearance is at
least the robot's radius, in the connected component that touches the
target disc. Starts inside the target disc are never drawn.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from scipy import ndimage

from ..config import Config
from ..errors import ConfigError
from .world import Raster, World

#: Clearance (metres) demanded of a start beyond the robot's radius.
START_MARGIN = 1e-3
#: Metres around the target that a large world's free space is checked in when a learner is
#: made (:meth:`FreeSpace.check`).
LOCAL_CHECK = 5.0
#: Rows of a large world's window tested against the starts' radius at a time.
ROWS = 256


@dataclass(frozen=True)
class StartCells:
    """A large world's start cells near the target, as a window's mask of them: a draw finds the
    k-th cell in raster order from the cells each row holds, without listing them (on a 400 m
    map at 0.05 m, tens of millions)."""

    mask: np.ndarray
    """(rows, columns) bool: the window's start cells."""
    i0: int
    """The raster column of the window's first."""
    j0: int
    """The raster row of the window's first."""
    nx: int
    """The raster's columns."""

    @cached_property
    def _ends(self) -> np.ndarray:
        """The cells in the rows up to each row's end."""
        return np.cumsum(self.mask.sum(axis=1, dtype=np.int64))

    @property
    def size(self) -> int:
        """How many start cells there are."""
        return int(self._ends[-1]) if self._ends.size else 0

    def cell(self, k: int) -> int:
        """The k-th start cell in raster order, as a flat (row-major) index into the raster."""
        row = int(np.searchsorted(self._ends, k, side="right"))
        before = int(self._ends[row - 1]) if row else 0
        column = int(np.flatnonzero(self.mask[row])[k - before])
        return (row + self.j0) * self.nx + column + self.i0

    def cells(self) -> np.ndarray:
        """Every start cell, as flat raster indices in raster order."""
        jj, ii = np.nonzero(self.mask)
        return (jj + self.j0) * self.nx + (ii + self.i0)


class FreeSpace:
    """Cells of the world's fine raster where the robot's body fits and from which the target is reachable."""

    def __init__(self, world: World, robot_radius: float):
        self.world = world
        self.robot_radius = float(robot_radius)
        self._windows: dict[float, StartCells] = {}
        self._farthest: dict[str, float] = {}

    @cached_property
    def mask(self) -> np.ndarray:
        """Boolean raster: True where a start may be drawn."""
        r = self.world.raster
        return self._allowed(r, self.world.raster_clearance >= self._needed(r))

    def _needed(self, r: Raster) -> float:
        """The clearance a start's cell on the raster ``r`` needs: the body's and a cell's."""
        return self.robot_radius + max(r.hx, r.hy)

    def _allowed(self, r: Raster, fits: np.ndarray) -> np.ndarray:
        """Where a start may be drawn on the raster ``r`` (the world's, or a window of it) whose
        cells ``fits`` have the clearance needed: the body fits, connected to the target disc,
        outside it."""
        labels, _ = ndimage.label(fits)
        xs, ys = r.centres()
        tx, ty = self.world.target
        rt = self.world.target_radius
        # the disc's cells, tested in the block around it (outside it none can be)
        i0, i1, j0, j1 = r.block((tx - rt - r.hx, ty - rt - r.hy, tx + rt + r.hx, ty + rt + r.hy))
        near = np.zeros(r.shape, dtype=bool)
        near[j0:j1, i0:i1] = (xs[None, i0:i1] - tx) ** 2 + (ys[j0:j1, None] - ty) ** 2 <= rt**2
        touching = np.unique(labels[near & fits])
        touching = touching[touching > 0]
        if touching.size == 0:
            raise ConfigError(
                f"the target disc of {self.world.name or 'this map'} cannot be reached by a robot "
                f"of radius {self.robot_radius}: no free space for it within target_radius",
                field="robot_radius",
            )
        # one component (as a rule) is a comparison, not a set lookup on every cell
        ok = (labels == touching[0] if touching.size == 1 else np.isin(labels, touching)) & ~near
        if not ok.any():
            raise ConfigError(
                "no free space outside the target disc to start from", field="robot_radius"
            )
        return ok

    @cached_property
    def _flat(self) -> np.ndarray:
        """The allowed cells, as flat (row-major) indices into the raster: 8 bytes a cell, where
        their centres and distances would take 24 (a large map has tens of millions)."""
        return np.flatnonzero(self.mask)

    @cached_property
    def _axes(self) -> tuple[np.ndarray, np.ndarray]:
        """The raster's cell centres along x and along y."""
        return self.world.raster.centres()

    def _centres(self, cells: np.ndarray | int) -> tuple[np.ndarray, np.ndarray]:
        """The centres of raster cells given by flat index."""
        xs, ys = self._axes
        return xs[cells % xs.size], ys[cells // xs.size]

    @cached_property
    def _distances(self) -> np.ndarray:
        """Each allowed cell's distance to the target, made when a disc of starts asks for it."""
        cx, cy = self._centres(self._flat)
        return np.hypot(cx - self.world.target[0], cy - self.world.target[1])

    @cached_property
    def _path_distances(self) -> np.ndarray:
        """Each allowed cell's shortest-path distance to the target disc for the robot's body
        (obstacles grown by its radius; :meth:`World.geodesic_field`), for a start disc measured
        by path (``gradual_metric: path``)."""
        if self.world.large:
            raise ConfigError(
                "a start disc measured by path needs the whole map's geodesic: not on a large map",
                field="gradual_metric",
            )
        field, _ = self.world.geodesic_field(self.robot_radius)
        d = field.reshape(-1)[self._flat]
        # a cell the march leaves unreached (a sliver the raster's rounding cuts off) sorts last
        return np.where(np.isfinite(d), d, np.inf)

    def distances(self, metric: str = "euclid") -> np.ndarray:
        """Each allowed cell's distance to the target: straight ('euclid') or by path ('path')."""
        return self._path_distances if metric == "path" else self._distances

    @property
    def max_distance(self) -> float:
        """Straight distance from the target to the farthest allowed cell (``farthest()``)."""
        return self.farthest()

    def farthest(self, metric: str = "euclid") -> float:
        """Distance from the target to the farthest allowed cell, by ``metric`` (a cell the
        path's march does not reach left out). Found once per metric: a gradual start asks for it
        every episode."""
        known = self._farthest.get(metric)
        if known is None:
            d = self.distances(metric)
            known = self._farthest[metric] = float(d[np.isfinite(d)].max())
        return known

    def check(self) -> None:
        """Raise :class:`ConfigError` now if no start can be drawn (the target unreachable): the
        whole free space of a world, or on a large world the part near the target."""
        if self.world.large:
            self._local(LOCAL_CHECK)
        else:
            self.mask  # noqa: B018 - made now, so that it fails now

    def _local(self, radius: float) -> StartCells:
        """A large world's start cells within ``radius`` of the target.

        They are made on the raster's window around the disc, grown by the body and two cells:
        a cell of the disc fits (its clearance on the window is its clearance on the whole
        raster, as nothing nearer than that margin lies outside), and it must be connected to
        the target within the window, a subset of the cells connected to it at all.
        """
        cached = self._windows.get(radius)
        if cached is not None:
            return cached
        r = self.world.raster
        tx, ty = self.world.target
        reach = radius + self.robot_radius + 2.0 * max(r.hx, r.hy)
        nx = r.shape[1]
        # a cell more beyond the box: the margin's last cell
        i0, i1, j0, j1 = r.block((tx - reach, ty - reach, tx + reach + r.hx, ty + reach + r.hy))
        window = r.window(i0, i1, j0, j1)
        ok = self._allowed(window, window.clear_of(self._needed(window)))
        xs, ys = self._axes
        for a in range(0, ok.shape[0], ROWS):  # within radius, a block of rows at a time
            b = min(a + ROWS, ok.shape[0])
            d = np.hypot(xs[None, i0:i1] - tx, ys[j0 + a : j0 + b, None] - ty)
            ok[a:b] &= d <= radius
        self._windows[radius] = out = StartCells(ok, i0, j0, nx)
        return out

    def sample(
        self, rng: np.random.Generator, radius: float = math.inf, metric: str = "euclid"
    ) -> tuple[float, float]:
        """A uniform random start in the free space, within ``radius`` of the target by
        ``metric`` (on a large world, from the cells :meth:`_local` finds; straight distances)."""
        idx = None
        near: StartCells | None = None
        if math.isfinite(radius) and self.world.large:  # never the whole raster's free space
            near = self._local(radius)
            if near.size == 0:
                raise ConfigError(f"no free space within {radius} m of the target to start from")
        else:
            flat = self._flat
        if math.isfinite(radius) and not self.world.large:
            d = self.distances(metric)
            idx = np.flatnonzero(d <= radius)
            if idx.size == 0:  # the disc is still inside the target: the nearest ring
                idx = np.flatnonzero(d <= d.min() + 2 * self.world.raster_resolution())
        r = self.world.raster
        tx, ty = self.world.target
        for _ in range(10_000):
            if near is not None:
                cell = near.cell(int(rng.integers(near.size)))
            elif idx is None:
                cell = flat[int(rng.integers(flat.size))]
            else:
                cell = flat[int(idx[rng.integers(idx.size)])]
            cx, cy = self._centres(cell)
            x = cx + (rng.random() - 0.5) * r.hx
            y = cy + (rng.random() - 0.5) * r.hy
            if (x - tx) ** 2 + (y - ty) ** 2 <= self.world.target_radius**2:
                continue
            if self.world.clearance(x, y)[0] >= self.robot_radius + START_MARGIN:
                return float(x), float(y)
        raise ConfigError("could not draw a start point in the free space")  # pragma: no cover


@dataclass
class UniformStarts:
    """Starts drawn uniformly from the whole free space (section 3)."""

    free: FreeSpace

    def __call__(self, episode: int, rng: np.random.Generator) -> tuple[float, float]:
        return self.free.sample(rng)

    def radius(self, episode: int) -> float:
        return math.inf


@dataclass
class GradualStarts:
    """Gradual learning (section 4.3): starts in a disc around the target growing by ``dr`` per
    episode, its radius bounding the straight distance from the target or, with ``metric``
    'path', the body's shortest way to it."""

    free: FreeSpace
    r0: float
    dr: float
    metric: str = "euclid"

    def radius(self, episode: int) -> float:
        """Start-disc radius in ``episode`` (0-based); infinite once the disc covers the free space."""
        r = self.r0 + self.dr * episode
        return math.inf if r >= self.free.farthest(self.metric) else r

    def __call__(self, episode: int, rng: np.random.Generator) -> tuple[float, float]:
        return self.free.sample(rng, self.radius(episode), self.metric)


def gradual_growth(free: FreeSpace, config: Config) -> float:
    """The start disc's growth per episode: ``gradual_dr``, or with ``gradual_episodes`` the
    growth that takes the disc from ``gradual_r0`` to the map's farthest start point (by
    ``gradual_metric``) in that many episodes, measured on the map before training."""
    if config.gradual_episodes is None or config.gradual_r0 is None:
        return config.gradual_dr
    far = free.farthest(config.gradual_metric)
    return max(far - config.gradual_r0, 0.0) / config.gradual_episodes


def sampler(world: World, config: Config, free: FreeSpace | None = None):
    """The start sampler ``config`` asks for."""
    free = free or FreeSpace(world, config.robot_radius)
    if config.gradual_r0 is not None:
        dr = gradual_growth(free, config)
        return GradualStarts(free, config.gradual_r0, dr, config.gradual_metric)
    return UniformStarts(free)


class Novelty:
    """Where the robot has been, for choosing novel training starts (an exploring-starts curriculum).

    The world's rectangle is cut into ``cell``-metre cells; :meth:`visit`
    marks the cells a path went through (the robot knows its own position),
    and :meth:`pick` takes, of several offered starts, the one farthest from
    every visited cell. Nothing here reads the obstacles.
    """

    def __init__(self, world: World, cell: float = 0.25):
        xmin, ymin, xmax, ymax = world.bounds
        self.origin = (xmin, ymin)
        self.cell = cell
        self.visited = np.zeros(
            (max(1, math.ceil((ymax - ymin) / cell)), max(1, math.ceil((xmax - xmin) / cell))),
            dtype=bool,
        )

    def _index(self, x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        ny, nx = self.visited.shape
        i = np.clip(((np.asarray(x) - self.origin[0]) / self.cell).astype(np.int64), 0, nx - 1)
        j = np.clip(((np.asarray(y) - self.origin[1]) / self.cell).astype(np.int64), 0, ny - 1)
        return j, i

    def visit(self, path: np.ndarray) -> None:
        """Mark the cells of a path (rows of x, y)."""
        self.visited[self._index(path[:, 0], path[:, 1])] = True

    def pick(self, offers: list[tuple[float, float]]) -> int:
        """Index of the offered start farthest from every visited cell (the first if none is visited)."""
        if not self.visited.any():
            return 0
        far = ndimage.distance_transform_edt(~self.visited)
        j, i = self._index(np.array([p[0] for p in offers]), np.array([p[1] for p in offers]))
        return int(np.argmax(far[j, i]))
