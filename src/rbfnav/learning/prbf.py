"""The value function V(x): a normalised ("probabilistic") RBF network.

    V(x) = sum_p y_p phi_p(x) / sum_p phi_p(x),   phi_p(x) = exp(-|x - c_p|^2 / (2 sigma^2))

The centres c_p are fixed: a uniform grid over the whole world plus one
neuron at the target (section 3, Fig. 1). Only the output weights y_p are
learned, by equation (6) in :mod:`rbfnav.core.value`.
"""

from __future__ import annotations

import math

import numpy as np

from ..config import Config
from ..errors import ConfigError
from ..maps.world import World

#: Largest network the project will build (neurons); a finer grid is refused.
MAX_NEURONS = 2_000_000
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


class PRBF:
    """A PRBF network: ``centers (P, 2)`` and ``weights (P,)``; the last neuron sits at the target."""

    def __init__(
        self,
        centers: np.ndarray,
        weights: np.ndarray,
        sigma: float,
        grid: tuple,
        window: int | None = None,
        target_ties: bool = False,
    ):
        self.centers = np.ascontiguousarray(centers, dtype=np.float64)
        self.weights = np.ascontiguousarray(weights, dtype=np.float64)
        self.sigma = float(sigma)
        #: ``(x0, y0, hx, hy, nx, ny)`` of the grid part, for O(1) nearest-neuron look-ups.
        self.grid = tuple(grid)
        hx, hy = self.grid[2], self.grid[3]
        #: Half-width (cells) of the window V is summed over; by default the
        #: smallest that keeps the truncation below TRUNCATION_TOLERANCE.
        self.window = window_for(min(hx, hy), self.sigma) if window is None else int(window)
        #: Whether the target neuron is the nearest when as near as a grid neuron (``nearest_tie``).
        self.target_ties = bool(target_ties)

    @property
    def rate(self) -> float:
        """:func:`gaussian_rate` of the network's sigma."""
        return gaussian_rate(self.sigma)

    def copy(self) -> PRBF:
        """The same network with its own copy of the weights (the centres are shared: fixed)."""
        return PRBF(
            self.centers, self.weights.copy(), self.sigma, self.grid, self.window, self.target_ties
        )

    @classmethod
    def for_world(cls, world: World, config: Config, rng: np.random.Generator) -> PRBF:
        """Centres on a grid of ``config.grid_spacing`` over ``world``, weights initialised per ``config.init``."""
        xmin, ymin, xmax, ymax = world.bounds
        nx = max(2, math.floor((xmax - xmin) / config.grid_spacing + 1e-9) + 1)
        ny = max(2, math.floor((ymax - ymin) / config.grid_spacing + 1e-9) + 1)
        if nx * ny + 1 > MAX_NEURONS:
            raise ConfigError(
                f"grid_spacing {config.grid_spacing} gives {nx} x {ny} neurons "
                f"(limit {MAX_NEURONS}); choose a coarser grid",
                field="grid_spacing",
            )
        xs = np.linspace(xmin, xmax, nx)
        ys = np.linspace(ymin, ymax, ny)
        X, Y = np.meshgrid(xs, ys)
        centers = np.vstack([np.column_stack([X.ravel(), Y.ravel()]), [world.target]])
        weights = initial_weights(centers, world, config, rng)
        grid = (xmin, ymin, xs[1] - xs[0], ys[1] - ys[0], nx, ny)
        return cls(centers, weights, config.sigma, grid, target_ties=config.nearest_tie == "target")

    def __call__(self, x: np.ndarray | float, y: np.ndarray | float) -> np.ndarray:
        """V at points (x, y), any matching shapes (summed over the window around each point)."""
        x = np.asarray(x, dtype=np.float64)
        y = np.asarray(y, dtype=np.float64)
        shape = np.broadcast(x, y).shape
        xs = np.ascontiguousarray(np.broadcast_to(x, shape).ravel())
        ys = np.ascontiguousarray(np.broadcast_to(y, shape).ravel())
        from .. import sim

        return sim.values(self, xs, ys).reshape(shape)

    def nearest(self, x: float, y: float) -> int:
        """Index of the neuron closest to (x, y): the one equation (6) updates."""
        from .. import sim

        return sim.nearest_neuron(self, x, y)

    def value_full(self, x: float, y: float) -> float:
        """V at (x, y) summed over every neuron: the O(P) formula the window approximates."""
        from .. import sim

        return sim.value_full(self, x, y)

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
