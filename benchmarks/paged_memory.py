"""What a lazy network's arrays cost: resident memory after scattered writes, and after a read.

    python benchmarks/paged_memory.py

Prints the growth of this process's resident set (MB, from /proc/self/statm) after 1,000 writes
scattered over an 800 MB array of zeros made by numpy and by ``rbfnav.sim.paged_zeros``, and
after reading the whole of a 400 MB ``paged_zeros`` array that nothing wrote. Linux only.
"""

from __future__ import annotations

import json

import numpy as np

from rbfnav.sim import paged_zeros

MB = 2**20


def resident_mb() -> float:
    """This process's resident set, MB."""
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * 4096 / MB


def grown(make, touch) -> float:
    """The resident growth (MB) of making an array and touching it."""
    before = resident_mb()
    a = make()
    touch(a)
    after = resident_mb()
    del a
    return after - before


def main() -> None:
    n = 100_000_000  # 800 MB of float64
    spots = np.linspace(0, n - 1, 1000).astype(np.int64)

    def write(a: np.ndarray) -> None:
        a[spots] = 1.0

    out = {
        "numpy zeros, 1000 writes over 800 MB": grown(lambda: np.zeros(n), write),
        "paged_zeros, 1000 writes over 800 MB": grown(lambda: paged_zeros(n), write),
        "paged_zeros, one read of 400 MB": grown(
            lambda: paged_zeros(400 * MB, np.uint8), lambda a: int(a.sum())
        ),
    }
    print(json.dumps({k: round(v, 1) for k, v in out.items()}, indent=1))


if __name__ == "__main__":
    main()
