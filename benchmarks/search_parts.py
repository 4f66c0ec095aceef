"""Where a learning step's batched greedy search spends its time, part by part.

    python benchmarks/search_parts.py [--steps 20000] [--repeats 7]

On paper-fig3's 21 x 21 grid (the defaults: sigma = spacing = 0.5 m, a 15 x 15 window and a
common block), along the walk ``rbfnav bench`` takes, copies of ``core.policy.ring_values`` run
up to each of its parts in turn: the candidates' points (a sine and a cosine each), then the
Gaussian factors (``_axis_block``), then the block's sums (``_block_sums``); then
``ring_values`` itself, alone (its last loops, the candidates' V, are what it adds to the
parts). Each row is the median time per learning step over ``--repeats`` repeats; a part's
cost is its row less the row before. Last, one 15 x 15 window sum
(``value.value_into``'s loop) read with a signed index computed per weight, as before December
2026, against the row slice it now reads (numba tests a signed index for a negative value at
every read), over the same windows.
"""

from __future__ import annotations

import argparse
import time

import numba
import numpy as np

from rbfnav import Config, load_map
from rbfnav.bench import walk
from rbfnav.core import policy as P
from rbfnav.learning.prbf import PRBF
from rbfnav.sim import Simulation


def _upto(part: int):
    """A loop over learning-step points running ring_values's parts up to ``part``."""

    @numba.njit
    def run(xs, ys, kit):
        s = 0.0
        net, prm, ring = kit.net, kit.prm, kit.ring
        radius = prm.speed * prm.learning_interval
        m = net.window
        a = net.inv_two_sigma2
        for t in range(xs.shape[0]):
            x, y = xs[t], ys[t]
            if part == 3:  # the whole search, as the learning step calls it
                P.ring_values(x, y, 0.3, kit.weights, net, prm, kit.open_ring, kit.scratch, ring)
                s += ring.v[0]
                continue
            i_lo, i_hi = P._lines(x - radius, x + radius, net.gx0, net.ghx, net.gnx, m)
            j_lo, j_hi = P._lines(y - radius, y + radius, net.gy0, net.ghy, net.gny, m)
            bw, bh = i_hi - i_lo + 1, j_hi - j_lo + 1
            nv = P._gather_candidates(x, y, 0.3, prm, kit.open_ring, radius, ring)
            if part >= 1:
                ax, ay = np.int64(0), np.int64(1)
                P._axis_block(ring, ax, nv, bw, net.gx0, net.ghx, net.gnx, m, a, net.qx, i_lo,
                              ring.ex, False)  # fmt: skip
                P._axis_block(ring, ay, nv, bh, net.gy0, net.ghy, net.gny, m, a, net.qy, j_lo,
                              ring.ey, False)  # fmt: skip
            if part >= 2:
                P._block_sums(kit.weights, net.gnx, ring, nv, bw, bh, i_lo, j_lo)
            s += ring.pos[0, 0] + ring.ex[0, 0] + ring.col[0, 0]
        return s

    return run


def _window_sums(sliced: bool):
    """15 x 15 window sums at the given corners: rows folded into columns, as value_into."""

    @numba.njit
    def run(weights, gnx, corners, ey, col):
        s = 0.0
        n = ey.shape[0]
        for t in range(corners.shape[0]):
            i0, j0 = corners[t, 0], corners[t, 1]
            for i in range(n):
                col[i] = 0.0
            for jj in range(n):
                row = (j0 + jj) * gnx + i0
                e = ey[jj]
                if sliced:
                    wr = weights[row : row + n]
                    for i in range(n):
                        col[i] += e * wr[i]
                else:
                    for i in range(n):
                        col[i] += e * weights[row + i]
            s += col[t % n]
        return s

    return run


def _median_seconds(fn, args, count: int, repeats: int) -> float:
    fn(*args)  # compile
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn(*args)
        times.append((time.perf_counter() - t0) / count)
    return float(np.median(times))


def main() -> None:
    """Print the parts' cumulative times and the two window sums'."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=20_000)
    ap.add_argument("--repeats", type=int, default=7)
    a = ap.parse_args()
    world = load_map("paper-fig3")
    config = Config()
    kit = Simulation(world, config, PRBF.for_world(world, config, np.random.default_rng(0))).kit
    assert kit.ring.own[0] == 0 and kit.ring.ex.shape[0] > 0  # the common block's path
    xs, ys = walk(world, a.steps, config.step_length, np.random.default_rng(1))
    names = ("the candidates' points", "+ the factors", "+ the block's sums", "ring_values alone")
    print("| up to | µs per learning step |\n|---|---|")
    for part, name in enumerate(names):
        sec = _median_seconds(_upto(part), (xs, ys, kit), a.steps, a.repeats)
        print(f"| {name} | {sec * 1e6:.2f} |")
    n = 2 * kit.net.window + 1
    rng = np.random.default_rng(2)
    gnx = kit.net.gnx
    corners = rng.integers(0, gnx - n + 1, size=(a.steps * 10, 2))
    ey = rng.uniform(0.0, 1.0, n)
    col = np.zeros(n)
    print(f"\n| {n} x {n} window sum | ns |\n|---|---|")
    for sliced in (False, True):
        fn = _window_sums(sliced)
        sec = _median_seconds(fn, (kit.weights, gnx, corners, ey, col), len(corners), a.repeats)
        print(f"| {'a row slice' if sliced else 'a signed index per read'} | {sec * 1e9:.1f} |")


if __name__ == "__main__":
    main()
