"""Does numba's on-disk cache survive a new process, for each way a seam could dispatch?

The core's seams could pick their part by passing compiled functions as
arguments (first-class functions) or by an integer code. This script builds a
tiny package of each kind in a temporary folder, runs it in two fresh
processes one after the other, and reports what numba's cache did in the
second: with functions as arguments every new process compiles again (the
cache key holds the function object's address), with integer codes it loads.

    python benchmarks/dispatch_cache.py
"""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile
import textwrap
from pathlib import Path

PARTS = """
from numba import njit
jit = njit(cache=True)

@jit
def add(x, k):
    return x + k

@jit
def mul(x, k):
    return x * k
"""

BY_FUNCTION = """
from numba import njit
from .parts import add, mul
jit = njit(cache=True)

@jit
def run(n, k, f):
    s = 1.0
    for _ in range(n):
        s = f(s, k) * 0.5
    return s

def both():
    return run(10, 2.0, add), run(10, 2.0, mul)
"""

BY_CODE = """
from numba import njit
from .parts import add, mul
jit = njit(cache=True)

@jit
def step(code, s, k):
    if code == 0:
        return add(s, k)
    return mul(s, k)

@jit
def run(n, k, code):
    s = 1.0
    for _ in range(n):
        s = step(code, s, k) * 0.5
    return s

def both():
    return run(10, 2.0, 0), run(10, 2.0, 1)
"""

PROBE = """
import json, time
t0 = time.perf_counter()
from pkg.loop import both, run
both()
print(json.dumps({"seconds": time.perf_counter() - t0,
                  "hits": sum(run.stats.cache_hits.values()),
                  "misses": sum(run.stats.cache_misses.values())}))
"""


def measure(loop: str) -> list[dict]:
    """Two fresh processes on one new cache; what each one's cache did."""
    with tempfile.TemporaryDirectory(prefix="rbfnav-dispatch-") as tmp:
        pkg = Path(tmp) / "pkg"
        pkg.mkdir()
        (pkg / "__init__.py").write_text("")
        (pkg / "parts.py").write_text(textwrap.dedent(PARTS))
        (pkg / "loop.py").write_text(textwrap.dedent(loop))
        runs = []
        for _ in range(2):
            out = subprocess.run(
                [sys.executable, "-c", PROBE], cwd=tmp, capture_output=True, text=True, check=True
            )
            runs.append(json.loads(out.stdout.strip().splitlines()[-1]))
        return runs


def main() -> None:
    for name, loop in (("functions as arguments", BY_FUNCTION), ("integer codes", BY_CODE)):
        first, second = measure(loop)
        print(
            f"{name:<24} first process: {first['misses']} compiled, {first['seconds']:.2f} s; "
            f"second process: {second['hits']} loaded from the cache, {second['misses']} "
            f"compiled, {second['seconds']:.2f} s"
        )


if __name__ == "__main__":
    main()
