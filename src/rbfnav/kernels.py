"""The compiled core's numeric helpers that the value function and the map need: V at many
points, the nearest neuron, distances to obstacles, and the lazy network's paged arrays.

These sit beside :mod:`rbfnav.sim` in the seam layer, the two modules that call the core, and
import neither the network nor the map, not even for types (they read a network through
:class:`Network`'s attributes): so :mod:`rbfnav.learning.prbf` and :mod:`rbfnav.maps.world`
use them without an import circle through the Simulation, which takes both.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np

from .core import sensors, value
from .core.structs import Net
from .core.structs import paged_zeros as paged_zeros  # the lazy network's arrays, for learning/


class Network(Protocol):
    """What the kernels read of a PRBF network (:class:`rbfnav.learning.prbf.PRBF`)."""

    weights: np.ndarray
    grid: tuple
    window: int
    target: tuple[float, float]
    target_ties: bool
    tile: int

    @property
    def rate(self) -> float: ...

    @property
    def axes(self) -> tuple[np.ndarray, np.ndarray]: ...

    @property
    def centers(self) -> np.ndarray: ...


def network(prbf: Network) -> Net:
    """The PRBF network's fixed part, as the kernels take it."""
    x0, y0, hx, hy, nx, ny = prbf.grid
    inv = prbf.rate
    j = np.arange(-prbf.window, prbf.window + 1, dtype=np.float64)
    xs, ys = prbf.axes
    tx, ty = prbf.target
    return Net(
        np.concatenate([xs, ys]),
        float(tx),
        float(ty),
        inv,
        float(x0),
        float(y0),
        float(hx),
        float(hy),
        int(nx),
        int(ny),
        int(prbf.window),
        np.exp(-((j * hx) ** 2) * inv),
        np.exp(-((j * hy) ** 2) * inv),
        int(prbf.target_ties),
        prbf.tile,
    )


def values(prbf: Network, xs: np.ndarray, ys: np.ndarray) -> np.ndarray:
    """V at the points (xs[i], ys[i]) (1-D float arrays), summed over the window around each."""
    return value.values(xs, ys, prbf.weights, network(prbf))


def value_full(prbf: Network, x: float, y: float) -> float:
    """V at (x, y) summed over every neuron: the O(P) formula the window approximates."""
    return float(value.value_full(x, y, prbf.weights, prbf.centers, prbf.rate))


def nearest_neuron(prbf: Network, x: float, y: float) -> int:
    """Index of the neuron closest to (x, y): the one equation (6) updates."""
    return int(value.nearest_neuron(x, y, network(prbf)))


def clearance(
    segments: np.ndarray, circles: np.ndarray, xs: np.ndarray, ys: np.ndarray
) -> np.ndarray:
    """Distance from each point to the nearest segment or circle surface."""
    return sensors.clearance_many(xs, ys, segments, circles)
