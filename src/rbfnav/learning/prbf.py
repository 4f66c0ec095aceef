"""The value function V(x): a normalised ("probabilistic") RBF network.

    V(x) = sum_p y_p phi_p(x) / sum_p phi_p(x),   phi_p(x) = exp(-|x - c_p|^2 / (2 sigma^2))

The centres c_p are fixed: a uniform grid over the whole world plus one
neuron at the target (section 3, Fig. 1). Only the output weights y_p are
learned, by equation (6) in :mod:`rbfnav.core.value`.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from ..config import Config
from ..errors import ConfigError
from ..maps.world import World

#: Largest dense network the project will build (neurons); a larger grid is lazy.
MAX_NEURONS = 2_000_000
#: Grids beyond this many neurons are lazy: their weights are set in tiles when first touched.
LAZY_NEURONS = MAX_NEURONS
#: Largest lazy network (neurons): 10^8 is a 1 km square at 0.1 m.
MAX_LAZY_NEURONS = 250_000_000
#: Side (neurons) of a lazy network's tiles.
TILE = 32
#: V is summed over the window of neurons around x that keeps the truncation error
#: below this fraction of the weights' range (see :func:`truncation_bound`).
TRUNCATION_TOLERANCE = 1e-10


def truncation_bound(h: float, sigma: float, m: int) -> float:
    """Bound B on the error of summing only the (2m+1)^2 grid neurons around x.

    With a = 1 / (2 sigma^2) and the Gaussian factors of each axis scaled so
    that the nearest grid line's is 1, the column k cells from the nearest is
    at least (k - 1/2) h away, so its factor is at most exp(-k (k-1) h^2 a).
    Per axis the neglected factors sum to at most T = 2 sum_{k>m} exp(-k (k-1)
    h^2 a) and all of them to at most A = 1 + 2 sum_{k>=1} exp(-k (k-1) h^2 a).
    The neglected neurons' share of the normaliser is then at most 2 T A (the
    window's own sum is at least 1), and

        |V_full(x) - V_window(x)| <= 2 T A (max_p y_p - min_p y_p) = B (max y - min y)

    for x inside the grid, with h the smaller grid spacing.
    """
    a = gaussian_rate(sigma)
    k = np.arange(1, m + 400)
    terms = np.exp(-k * (k - 1) * h * h * a)
    tail = 2.0 * terms[k > m].sum()
    total = 1.0 + 2.0 * terms.sum()
    return float(2.0 * tail * total)


def gaussian_rate(sigma: float) -> float:
    """a = 1 / (2 sigma^2), the rate of every neuron's Gaussian: phi(x) = exp(-a |x - c|^2)."""
    return 1.0 / (2.0 * sigma**2)


def window_for(h: float, sigma: float, tolerance: float = TRUNCATION_TOLERANCE) -> int:
    """The smallest window half-width m (cells) whose :func:`truncation_bound` is below ``tolerance``."""
    m = 1
    while truncation_bound(h, sigma, m) > tolerance:
        m += 1
    return m


def grid_centres(xs: np.ndarray, ys: np.ndarray, target: tuple[float, float]) -> np.ndarray:
    """``(len(xs) * len(ys) + 1, 2)``: the grid's centres, row-major (x fastest), then the
    target neuron's."""
    X, Y = np.meshgrid(xs, ys)
    return np.vstack([np.column_stack([X.ravel(), Y.ravel()]), [target]])


class PRBF:
    """A PRBF network: ``centers (P, 2)`` and ``weights (P,)``; the last neuron sits at the target.

    The grid neurons are ``j * nx + i`` at ``(axes[0][i], axes[1][j])``. A *lazy* network
    (``tiles`` not empty, :meth:`for_world` on a grid beyond ``LAZY_NEURONS``) sets its weights
    in tiles of ``tile`` x ``tile`` neurons when first touched (:meth:`materialise`), so that
    its memory grows with the part of the world the robot has been in; an untouched tile holds
    the initial weights of ``config.init``, the same bits a dense network starts from.
    """

    def __init__(
        self,
        centers: np.ndarray | None,
        weights: np.ndarray,
        sigma: float,
        grid: tuple,
        window: int | None = None,
        target_ties: bool = False,
        *,
        axes: tuple[np.ndarray, np.ndarray, tuple[float, float]] | None = None,
        tiles: np.ndarray | None = None,
        tile: int = TILE,
        fill: Callable[[np.ndarray, np.ndarray], np.ndarray] | None = None,
    ):
        self.weights = np.ascontiguousarray(weights, dtype=np.float64)
        self.sigma = float(sigma)
        #: ``(x0, y0, hx, hy, nx, ny)`` of the grid part, for O(1) nearest-neuron look-ups.
        self.grid = tuple(grid)
        _, _, hx, hy, nx, ny = self.grid
        self._centers = None
        if axes is None:
            self._centers = np.ascontiguousarray(centers, dtype=np.float64)
            c = self._centers
            axes = (c[: int(nx), 0], c[: int(nx) * int(ny) : int(nx), 1], tuple(c[-1]))
        xs, ys, target = axes
        #: The grid's columns' x and rows' y.
        self.axes = (
            np.ascontiguousarray(xs, dtype=np.float64),
            np.ascontiguousarray(ys, dtype=np.float64),
        )
        #: The target neuron's centre.
        self.target = (float(target[0]), float(target[1]))
        #: Half-width (cells) of the window V is summed over; by default the
        #: smallest that keeps the truncation below TRUNCATION_TOLERANCE.
        self.window = window_for(min(hx, hy), self.sigma) if window is None else int(window)
        #: Whether the target neuron is the nearest when as near as a grid neuron (``nearest_tie``).
        self.target_ties = bool(target_ties)
        #: Side (neurons) of a lazy network's tiles.
        self.tile = int(tile)
        #: (tiles down, tiles across) uint8, 1 where a lazy network's weights are set; (0, 0)
        #: for a dense network (every weight set).
        self.tiles = np.zeros((0, 0), dtype=np.uint8) if tiles is None else tiles
        self._fill = fill

    @property
    def lazy(self) -> bool:
        """Whether the weights are set in tiles when first touched (see :meth:`materialise`)."""
        return self.tiles.shape[0] > 0

    @property
    def centers(self) -> np.ndarray:
        """``(P, 2)``: the grid's centres, row-major, then the target neuron's (made on first use)."""
        if self._centers is None:
            self._centers = grid_centres(*self.axes, self.target)
        return self._centers

    @property
    def rate(self) -> float:
        """:func:`gaussian_rate` of the network's sigma."""
        return gaussian_rate(self.sigma)

    def copy(self) -> PRBF:
        """The same network with its own copy of the weights (the centres are shared: fixed)."""
        if not self.lazy:
            return PRBF(
                self.centers,
                self.weights.copy(),
                self.sigma,
                self.grid,
                self.window,
                self.target_ties,
            )
        from ..kernels import paged_zeros

        other = PRBF(
            None,
            paged_zeros(self.weights.shape[0]),
            self.sigma,
            self.grid,
            self.window,
            self.target_ties,
            axes=(*self.axes, self.target),
            tiles=np.zeros_like(self.tiles),
            tile=self.tile,
            fill=self._fill,
        )
        other.set_weights(self)
        return other

    def set_weights(self, other: PRBF) -> None:
        """Make this network's weights those of ``other``, a network of the same grid, in place
        (the arrays stay: the kernels hold them); a lazy network copies only the set tiles."""
        if not self.lazy:
            self.weights[:] = other.weights
            return
        _, _, _, _, nx, ny = self.grid
        mine = self.weights[:-1].reshape(int(ny), int(nx))
        theirs = other.weights[:-1].reshape(int(ny), int(nx))
        for rows, cols in other.set_tiles():
            mine[rows, cols] = theirs[rows, cols]
        self.weights[-1] = other.weights[-1]
        self.tiles[:] = other.tiles

    def misfit(self, world: World) -> str | None:
        """Why this network is not a value function of ``world`` (None when it is): its grid
        must span the world's bounds and its extra neuron sit at the world's target."""
        x0, y0, hx, hy, nx, ny = self.grid
        xmin, ymin, xmax, ymax = world.bounds
        span = (x0, y0, x0 + hx * (nx - 1), y0 + hy * (ny - 1))
        tol = 1e-9 * max(1.0, xmax - xmin, ymax - ymin)
        if any(abs(a - b) > tol for a, b in zip(span, world.bounds, strict=True)):
            box = ", ".join(f"{v:g}" for v in span)
            return f"its grid spans ({box}), the map's bounds are {tuple(world.bounds)}"
        target = tuple(float(v) for v in self.target)
        if any(abs(a - b) > tol for a, b in zip(target, world.target, strict=True)):
            return f"its target is {target}, the map's is {tuple(world.target)}"
        return None

    @classmethod
    def for_world(
        cls,
        world: World,
        config: Config,
        rng: np.random.Generator,
        lazy: bool | None = None,
        tile: int = TILE,
    ) -> PRBF:
        """Centres on a grid of ``config.grid_spacing`` over ``world``, weights initialised per
        ``config.init``; a grid beyond ``LAZY_NEURONS`` neurons (or any with ``lazy=True``) is
        lazy, in tiles of ``tile`` neurons a side."""
        xmin, ymin, xmax, ymax = world.bounds
        nx = max(2, math.floor((xmax - xmin) / config.grid_spacing + 1e-9) + 1)
        ny = max(2, math.floor((ymax - ymin) / config.grid_spacing + 1e-9) + 1)
        if lazy is None:
            lazy = nx * ny > LAZY_NEURONS
        limit = MAX_LAZY_NEURONS if lazy else MAX_NEURONS
        if nx * ny + 1 > limit:
            raise ConfigError(
                f"grid_spacing {config.grid_spacing} gives {nx} x {ny} neurons "
                f"(limit {limit}); choose a coarser grid",
                field="grid_spacing",
            )
        if lazy and config.init == "random":
            raise ConfigError(
                f"init 'random' needs every weight drawn at once, and this grid of {nx} x {ny} "
                "neurons is set in tiles; choose init 'target' or 'constant'",
                field="init",
            )
        xs = np.linspace(xmin, xmax, nx)
        ys = np.linspace(ymin, ymax, ny)
        grid = (xmin, ymin, xs[1] - xs[0], ys[1] - ys[0], nx, ny)
        ties = config.nearest_tie == "target"
        if not lazy:
            centers = grid_centres(xs, ys, world.target)
            weights = initial_weights(centers, world, config, rng)
            return cls(centers, weights, config.sigma, grid, target_ties=ties)
        from ..kernels import paged_zeros

        weights = paged_zeros(nx * ny + 1)  # pages the OS commits when a tile is first set
        weights[-1] = initial_weights(np.array([world.target]), world, config, rng)[-1]
        tiles = np.zeros((-(-ny // tile), -(-nx // tile)), dtype=np.uint8)

        def fill(cx: np.ndarray, cy: np.ndarray) -> np.ndarray:
            c = grid_centres(cx, cy, world.target)
            return initial_weights(c, world, config, rng)[:-1].reshape(len(cy), len(cx))

        return cls(
            None,
            weights,
            config.sigma,
            grid,
            target_ties=ties,
            axes=(xs, ys, world.target),
            tiles=tiles,
            tile=tile,
            fill=fill,
        )

    def materialise(self, x: float, y: float, radius: float) -> np.ndarray:
        """Set the weights of the tiles within ``radius`` of (x, y) that are not set yet (a
        lazy network); returns them, (k, 2) rows of (tile row, tile column)."""
        none = np.zeros((0, 2), dtype=np.int64)
        if not self.lazy:
            return none
        x0, y0, hx, hy, nx, ny = self.grid
        t = self.tile
        ti0 = max(math.floor((x - radius - x0) / hx), 0) // t
        ti1 = min(math.ceil((x + radius - x0) / hx), int(nx) - 1) // t
        tj0 = max(math.floor((y - radius - y0) / hy), 0) // t
        tj1 = min(math.ceil((y + radius - y0) / hy), int(ny) - 1) // t
        if ti1 < ti0 or tj1 < tj0:
            return none
        block = self.tiles[tj0 : tj1 + 1, ti0 : ti1 + 1]
        todo = np.argwhere(block == 0)
        grid = self.weights[:-1].reshape(int(ny), int(nx))
        xs, ys = self.axes
        for dj, di in todo:
            rows, cols = self._tile_slices(tj0 + dj, ti0 + di)
            grid[rows, cols] = self._fill(xs[cols], ys[rows])
        block[todo[:, 0], todo[:, 1]] = 1
        return (todo + np.array([tj0, ti0])).astype(np.int64)

    def set_tiles(self) -> list[tuple[slice, slice]]:
        """The (rows, columns) of the grid of each tile whose weights are set (a lazy network)."""
        return [self._tile_slices(tj, ti) for tj, ti in np.argwhere(self.tiles != 0)]

    def _tile_slices(self, tj: int, ti: int) -> tuple[slice, slice]:
        """The grid's rows and columns of tile (tj, ti)."""
        _, _, _, _, nx, ny = self.grid
        t = self.tile
        return slice(tj * t, min(tj * t + t, int(ny))), slice(ti * t, min(ti * t + t, int(nx)))

    def __call__(self, x: np.ndarray | float, y: np.ndarray | float) -> np.ndarray:
        """V at points (x, y), any matching shapes (summed over the window around each point)."""
        x = np.asarray(x, dtype=np.float64)
        y = np.asarray(y, dtype=np.float64)
        shape = np.broadcast(x, y).shape
        xs = np.ascontiguousarray(np.broadcast_to(x, shape).ravel())
        ys = np.ascontiguousarray(np.broadcast_to(y, shape).ravel())
        from .. import kernels

        net = self
        if (
            self.lazy
        ):  # tiles not set hold their initial weights: read them from a copy that sets them
            net = self.copy()
            reach = (self.window + 2) * max(self.grid[2], self.grid[3])
            for px, py in zip(xs.tolist(), ys.tolist(), strict=True):
                net.materialise(px, py, reach)
        return kernels.values(net, xs, ys).reshape(shape)

    def nearest(self, x: float, y: float) -> int:
        """Index of the neuron closest to (x, y): the one equation (6) updates."""
        from .. import kernels

        return kernels.nearest_neuron(self, x, y)

    def value_full(self, x: float, y: float) -> float:
        """V at (x, y) summed over every neuron: the O(P) formula the window approximates."""
        from .. import kernels

        return kernels.value_full(self, x, y)

    @property
    def shape(self) -> tuple[int, int]:
        """(ny, nx) of the grid part."""
        return int(self.grid[5]), int(self.grid[4])


def initial_weights(
    centers: np.ndarray, world: World, config: Config, rng: np.random.Generator
) -> np.ndarray:
    """Initial y_p (section 3): 'target' puts V's maximum at the target, so greedy moves head for it.

    'target' sets y_p = r * gamma ** (n_p), with n_p the learning steps a
    straight, unobstructed run from c_p to the target disc would take: the
    value the robot would have if no obstacle were in the way. It is an
    optimistic estimate, so that obstacles can only lower it. ``init_scale``
    scales the grid neurons' weights (the shape stays, the target neuron, the
    last, stays at r): with a small scale, V is pessimistic everywhere but at
    the target, and learning raises it along the ways that reach it. With
    ``disc_init='reward'`` the grid neurons inside the target disc stay at r
    too (docs/algorithm.md, "V's maximum at the target").
    """
    if config.init == "target":
        d = np.hypot(centers[:, 0] - world.target[0], centers[:, 1] - world.target[1])
        n = np.maximum(0.0, d - world.target_radius) / config.step_length
        weights = config.reward * config.gamma**n
        if config.init_scale != 1.0:
            weights = weights * config.init_scale
            weights[-1] = config.reward
            if config.disc_init == "reward":
                # the neurons in the target disc are never updated (an episode ends there): at
                # init_scale * r they would hold V at the target below its surroundings for good
                weights[d <= world.target_radius] = config.reward
        return weights
    if config.init == "constant":
        return np.full(len(centers), config.init_scale)
    return rng.uniform(0.0, config.init_scale, size=len(centers))
