"""Every matplotlib call of the project: maps, trajectories and the learned V(x).

Functions draw into given axes (``draw_*``) or build whole figures
(``*_figure``) and never compute anything the library does not already
provide. :func:`save_figure` writes a figure atomically.
"""

from __future__ import annotations

import io
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
from matplotlib import patches
from matplotlib.figure import Figure

from .model import Model, atomic_write
from .world import Circle, Polygon, Rectangle, World

OBSTACLE_COLOR = "0.35"


def draw_world(ax, world: World, *, target: bool = True) -> None:
    """Obstacles in grey, the border, and the target disc."""
    xmin, ymin, xmax, ymax = world.bounds
    if world.grid is not None:
        g = world.grid
        ny, nx = g.shape
        extent = (
            g.origin[0],
            g.origin[0] + nx * g.resolution,
            g.origin[1],
            g.origin[1] + ny * g.resolution,
        )
        rgba = np.zeros((ny, nx, 4))
        rgba[g.occupied] = (*matplotlib.colors.to_rgb(OBSTACLE_COLOR), 1.0)
        ax.imshow(rgba, origin="lower", extent=extent, interpolation="nearest", zorder=2)
    for ob in world.obstacles:
        if isinstance(ob, Rectangle):
            (x0, y0), (x1, y1) = ob.min, ob.max
            patch = patches.Rectangle((x0, y0), x1 - x0, y1 - y0)
        elif isinstance(ob, Circle):
            patch = patches.Circle(ob.center, ob.radius)
        elif isinstance(ob, Polygon):
            patch = patches.Polygon(ob.points, closed=True)
        patch.set(facecolor=OBSTACLE_COLOR, edgecolor="black", linewidth=0.6, zorder=2)
        ax.add_patch(patch)
    ax.add_patch(patches.Rectangle((xmin, ymin), xmax - xmin, ymax - ymin, fill=False,
                                   edgecolor="black", linewidth=1.5, zorder=3))  # fmt: skip
    if target:
        ax.add_patch(patches.Circle(world.target, world.target_radius, facecolor="tab:red",
                                    edgecolor="darkred", alpha=0.8, zorder=4))  # fmt: skip
        ax.plot(*world.target, marker="+", color="white", zorder=5)
    ax.set_xlim(xmin, xmax)
    ax.set_ylim(ymin, ymax)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")


def draw_paths(ax, paths, successes=None, *, color=None, linewidth: float = 0.9) -> None:
    """Trajectories: successful ones solid, failed ones dashed; a dot marks each start."""
    for k, path in enumerate(paths):
        path = np.asarray(path)
        ok = True if successes is None else bool(successes[k])
        c = color or ("tab:blue" if ok else "tab:orange")
        ax.plot(path[:, 0], path[:, 1], color=c, linewidth=linewidth, linestyle="-" if ok else "--",
                zorder=6)  # fmt: skip
        ax.plot(path[0, 0], path[0, 1], "o", color=c, markersize=3, zorder=7)


def _mesh(world: World, n: int) -> tuple[np.ndarray, np.ndarray]:
    xmin, ymin, xmax, ymax = world.bounds
    return np.meshgrid(np.linspace(xmin, xmax, n), np.linspace(ymin, ymax, n))


def value_grid(model: Model, n: int = 200) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """V(x) on an n x n grid over the world: X, Y and V (NaN inside obstacles)."""
    X, Y = _mesh(model.world, n)
    V = model.prbf(X, Y)
    V = np.where(model.world.occupied(X, Y) & _interior(X, Y, model.world), np.nan, V)
    return X, Y, V


def _interior(X, Y, world: World) -> np.ndarray:
    xmin, ymin, xmax, ymax = world.bounds
    return (X > xmin) & (X < xmax) & (Y > ymin) & (Y < ymax)


def draw_value(ax, model: Model, n: int = 200):
    """V(x) as a heat map under the obstacles; returns the image for a colour bar."""
    _, _, V = value_grid(model, n)
    xmin, ymin, xmax, ymax = model.world.bounds
    # V spans orders of magnitude (gamma per learning step): a log scale shows its shape
    low = np.nanmin(V)
    norm = matplotlib.colors.LogNorm(vmin=max(low, np.nanmax(V) * 1e-6)) if low > 0 else None
    im = ax.imshow(
        V, origin="lower", extent=(xmin, xmax, ymin, ymax), cmap="viridis", norm=norm, zorder=1
    )
    draw_world(ax, model.world)
    return im


def model_figure(model: Model, paths, successes, title: str = "") -> Figure:
    """The map with trajectories, V(x) as a heat map, and V(x) as a 3-D surface (the paper's Fig. 4b)."""
    fig = plt.figure(figsize=(16, 5.2))
    ax1 = fig.add_subplot(1, 3, 1)
    draw_world(ax1, model.world)
    draw_paths(ax1, paths, successes)
    ax1.set_title("greedy trajectories")
    ax2 = fig.add_subplot(1, 3, 2)
    im = draw_value(ax2, model)
    fig.colorbar(im, ax=ax2, shrink=0.8, label="V(x)")
    ax2.set_title("learned V(x)")
    ax3 = fig.add_subplot(1, 3, 3, projection="3d")
    X, Y = _mesh(model.world, 120)
    ax3.plot_surface(X, Y, model.prbf(X, Y), cmap="viridis", linewidth=0,
                     antialiased=True, rcount=120, ccount=120)  # fmt: skip
    ax3.set_xlabel("x [m]")
    ax3.set_ylabel("y [m]")
    ax3.set_zlabel("V(x)")
    ax3.view_init(elev=40, azim=-120)
    ax3.set_title("V(x) surface")
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return fig


def map_figure(world: World, title: str | None = None) -> Figure:
    """A picture of a map: obstacles, border and target."""
    xmin, ymin, xmax, ymax = world.bounds
    w, h = xmax - xmin, ymax - ymin
    fig, ax = plt.subplots(figsize=(6.0, max(2.5, 6.0 * h / w)))
    draw_world(ax, world)
    ax.set_title(title if title is not None else world.name)
    fig.tight_layout()
    return fig


def save_figure(fig: Figure, path: str | Path, dpi: int = 110) -> None:
    """Write ``fig`` as a PNG atomically, then close it."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi)
    plt.close(fig)
    atomic_write(path, lambda f: f.write(buf.getvalue()))
