"""Helpers the tests share: direct formulas, one-line runs and the sensor at a point."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from rbfnav import Config, TDLearner, World
from rbfnav.core import sensors
from rbfnav.learning.prbf import PRBF
from rbfnav.sim import EpisodeResult, Simulation


def benchmark_script(name: str):
    """The script ``benchmarks/<name>.py`` as a module (the benchmarks are not a package)."""
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "benchmarks" / f"{name}.py"
    spec = importlib.util.spec_from_file_location(f"{name}_script", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def direct_value(x, y, w, c, sigma):
    """V(x) summed over every neuron, straight from the formula."""
    phi = np.exp(-((x - c[:, 0]) ** 2 + (y - c[:, 1]) ** 2) / (2 * sigma**2))
    return (w * phi).sum() / phi.sum()


#: The header of ``episodes.csv`` as every release so far has written it (written out here, not
#: read from the code, so that a test sees a change of the columns or their order).
EPISODES_CSV_HEADER = (
    "episode,start_x,start_y,steps,path_length,success,learning_steps,reflexes,bypasses,escapes,"
    "start_radius"
)


def run(
    world: World,
    prbf: PRBF,
    config: Config,
    start: tuple[float, float],
    heading: float,
    rng: np.random.Generator,
    *,
    learn: bool,
) -> EpisodeResult:
    """One episode in a fresh simulation (the path copied out of its buffer)."""
    r = Simulation(world, config, prbf).episode(start, heading, rng, learn=learn)
    return replace(r, path=r.path.copy())


def sense(world: World, config: Config, x: float, y: float, psi: float) -> float:
    """The forward sensor: how far the body at (x, y) can move along heading psi (metres)."""
    ux, uy = math.cos(psi), math.sin(psi)
    return float(
        sensors.cast_disc(x, y, ux, uy, config.robot_radius, world.segments, world.circles)
    )


def blocked(world: World, config: Config, x: float, y: float, psi: float) -> bool:
    """True when the sensor sees an obstacle on the way within ``sensor_range``: the reflex fires."""
    return sense(world, config, x, y, psi) <= config.sensor_range


def beyond(world: World, **changes) -> tuple[Config, Simulation]:
    """A learner's simulation with the ring, lookahead and Dyna planning (an obstacle memory)."""
    base = {"candidate_filter": "ring", "update": "lookahead", "eta": 1.0, "dyna": "sweep"}
    c = Config(**{**base, **changes})
    return c, TDLearner(world, c, seed=0).sim


def cut_journal(out, keep: int) -> None:
    """What a kill after ``keep`` finished jobs leaves of a study in ``out``: its journal's
    header and first ``keep`` lines, and none of the tables written at the end."""
    from rbfnav.experiments.journal import NAME

    lines = (out / NAME).read_text().splitlines()
    (out / NAME).write_text("\n".join(lines[: 1 + keep]) + "\n")
    for name in ("results.csv", "summary.md", "summary.json"):
        (out / name).unlink(missing_ok=True)


def results_table(out) -> list[dict]:
    """A study's results.csv without the seconds each job took (the one thing two runs of the
    same jobs differ in)."""
    import csv
    import io

    rows = list(csv.DictReader(io.StringIO((out / "results.csv").read_text())))
    return [{k: v for k, v in r.items() if not k.endswith("_seconds")} for r in rows]
