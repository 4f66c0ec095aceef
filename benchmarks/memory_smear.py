"""What a noisy robot remembers, and where it then drives: its obstacle memory and its longest detours.

    python benchmarks/memory_smear.py --out FILE.png [--map paper-fig6-thick] [--seed 0]
        [--robot turtlebot3-burger] [--noise 0 1] [--episodes 3] [--starts 100] [--worst 3]
        [--view X0 Y0 X1 Y1]

For each noise scale, the ``fast-online`` preset is trained ``--episodes`` episodes on the robot
at that scale; the top row draws its obstacle memory after training (each remembered cell, its
shade its evidence), the bottom row the true paths of the rollouts, from ``--starts`` uniform
starts of evaluation seed 0, whose path ratio grew most from the first scale to the last (the
first scale blue, the last red). Prints each scale's success and median path ratio, and those
rollouts' ratios. ``--view`` crops the memory panels to a region of the map.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from rbfnav import TDLearner, load_map
from rbfnav.config import load_preset
from rbfnav.learning.model import planning_memory
from rbfnav.policy.evaluation import eval_starts, evaluate
from rbfnav.viz.plotting import draw_world, save_figure


def main() -> None:
    """Train, evaluate and draw each noise scale; print the figures."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--map", default="paper-fig6-thick")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--robot", default="turtlebot3-burger")
    ap.add_argument("--noise", type=float, nargs="+", default=[0.0, 1.0])
    ap.add_argument("--episodes", type=int, default=3)
    ap.add_argument("--starts", type=int, default=100)
    ap.add_argument("--worst", type=int, default=3)
    ap.add_argument("--view", type=float, nargs=4, default=None, metavar=("X0", "Y0", "X1", "Y1"))
    a = ap.parse_args()
    world = load_map(a.map)
    runs = []
    for noise in a.noise:
        config = load_preset("fast-online").replace(robot=a.robot, robot_noise=noise)
        learner = TDLearner(world, config, seed=a.seed)
        learner.learn(a.episodes)
        memory = planning_memory(learner)
        starts = eval_starts(world, learner.config, a.starts, 0)
        ev = evaluate(
            world, learner.prbf, learner.config, starts=starts, memory=memory, keep_paths=True
        )
        runs.append((noise, learner.sim.memory.ev_geom.copy(), memory, ev))
        print(
            f"noise {noise:g}: success {ev.success_rate:.2f}, "
            f"median path ratio {ev.path_ratio_median:.3f}"
        )
    first = np.array([r.path_ratio for r in runs[0][3].rollouts])
    last = np.array([r.path_ratio for r in runs[-1][3].rollouts])
    worst = np.argsort(-np.nan_to_num(last - first, nan=np.inf))[: a.worst]
    fig, axes = plt.subplots(2, max(len(runs), a.worst), figsize=(5 * max(len(runs), a.worst), 9))
    for ax, (noise, g, memory, _) in zip(axes[0], runs, strict=False):
        draw_world(ax, world)
        j, i = np.nonzero(memory)
        ax.scatter(
            g[0] + (i + 0.5) * g[2],
            g[1] + (j + 0.5) * g[2],
            s=4,
            c=memory[j, i],
            cmap="autumn_r",
            vmin=0,
            vmax=3,
        )
        if a.view:
            ax.set_xlim(a.view[0], a.view[2])
            ax.set_ylim(a.view[1], a.view[3])
        ax.set_title(f"obstacle memory at {noise:g}x ({len(i)} cells)")
    for ax in axes[0][len(runs) :]:
        ax.axis("off")
    for ax, k in zip(axes[1], worst, strict=False):
        draw_world(ax, world)
        for (noise, _, _, ev), colour in ((runs[0], "tab:blue"), (runs[-1], "tab:red")):
            p = ev.paths[k]
            ax.plot(p[:, 0], p[:, 1], color=colour, lw=1.0, label=f"{noise:g}x")
        ax.set_title(f"start {k}: path ratio {first[k]:.3f} -> {last[k]:.3f}")
        ax.legend(loc="lower right")
        print(f"start {k}: {first[k]:.3f} at {runs[0][0]:g}x, {last[k]:.3f} at {runs[-1][0]:g}x")
    for ax in axes[1][len(worst) :]:
        ax.axis("off")
    fig.tight_layout()
    save_figure(fig, a.out)


if __name__ == "__main__":
    main()
