"""Greedy evaluation: rollouts with learning off, and the metrics that judge a policy.

Per rollout: success, steps, path length, the path ratio (path length over
the geodesic shortest path from the start to the target disc), and the
minimum clearance (the body's: 0 is contact). The geodesic is computed by fast marching (scikit-fmm) on
the world's raster (2 cm or finer on every built-in map; a large map's is coarser, see
``World.raster_resolution``) of the *point* robot's free space, or of the body's with
``optimum='body'`` (obstacles grown by the robot's radius).
"""

from __future__ import annotations

import csv
import io
import math
import weakref
from collections.abc import Callable
from dataclasses import asdict, dataclass, field, replace
from typing import Any, NamedTuple, Protocol

import numpy as np

from ..config import Config
from ..errors import ConfigError
from ..learning.prbf import PRBF
from ..maps.starts import FreeSpace
from ..maps.world import World
from ..progress import bar
from ..sim import Simulation, cast


@dataclass(frozen=True)
class Rollout:
    """One greedy rollout."""

    start: tuple[float, float]
    success: bool
    steps: int
    path_length: float
    geodesic: float
    """Shortest collision-free path length from the start to the target disc (point robot)."""
    path_ratio: float
    """path_length / geodesic for a successful rollout; NaN for a failed one."""
    min_clearance: float
    """Clearance: the smallest distance from the robot's body (the disc of
    ``Config.robot_radius`` about its centre) to an obstacle surface along the path; 0 is
    contact. The one definition of clearance in every output (docs/algorithm.md)."""
    contacts: int = 0
    """Obstacles sensed on the way: reflexes plus bypasses started."""
    cut: bool = False
    """Stopped, unsuccessful, once its path passed ``cut_ratio`` times its geodesic (only in an
    evaluation that stopped early, see :func:`evaluate`)."""
    decisions: int = 0
    """Headings chosen on the way (the learner's learning steps, a planner's decisions, the
    environment's steps)."""
    collisions: int = 0
    """Times the true body came into contact with an obstacle (its clearance at or below
    ``CONTACT_DISTANCE``, counted once per contact however long it lasts)."""


#: Clearance (metres, body to obstacle) at or below which the true body is in contact: a
#: collision. The compiled core clips every move a billionth of a metre short of an obstacle.
CONTACT_DISTANCE = 1e-3
#: The sets of evaluation starts (see :func:`eval_starts`).
START_SETS = ("uniform", "blocked")
#: Where the geodesic optimum is measured: for a point, or for the robot's body (configuration space).
GEODESICS = ("point", "body")


@dataclass(frozen=True)
class Evaluation:
    """Rollouts from ``n_starts`` seeded starts and their summary."""

    rollouts: list[Rollout]
    paths: list[np.ndarray]
    """Each kept rollout's true path."""
    complete: bool = True
    """False when the evaluation stopped early (after ``max_failures`` failures)."""
    believed: list[np.ndarray] = field(default_factory=list)
    """A drive's believed path of each kept rollout, beside ``paths`` (empty for the point
    robot, whose belief is its true path)."""

    @property
    def n_starts(self) -> int:
        return len(self.rollouts)

    @property
    def success_rate(self) -> float:
        return float(np.mean([r.success for r in self.rollouts])) if self.rollouts else math.nan

    def _ratios(self) -> np.ndarray:
        return np.array([r.path_ratio for r in self.rollouts if r.success], dtype=np.float64)

    @property
    def path_ratio_median(self) -> float:
        """Median path ratio over successful rollouts (NaN if none succeeded)."""
        r = self._ratios()
        return float(np.median(r)) if r.size else math.nan

    @property
    def path_ratio_mean(self) -> float:
        r = self._ratios()
        return float(np.mean(r)) if r.size else math.nan

    def path_ratio_quantile(self, q: float) -> float:
        """The q-quantile of the path ratio over every rollout, a failure counting as +inf.

        The quantile is the inverted-CDF one (no interpolation, so an infinite
        value never mixes with a finite one): inf as soon as more than a
        fraction 1 - q of the rollouts failed.
        """
        if not self.rollouts:
            return math.nan
        r = np.array([x.path_ratio if x.success else math.inf for x in self.rollouts])
        return float(np.quantile(r, q, method="inverted_cdf"))

    @property
    def path_ratio_p90(self) -> float:
        """90th percentile of the path ratio, failures as +inf (:meth:`path_ratio_quantile`)."""
        return self.path_ratio_quantile(0.9)

    @property
    def contacts_per_rollout(self) -> float:
        """Mean number of obstacles sensed on the way (reflexes and bypasses) per rollout."""
        return float(np.mean([r.contacts for r in self.rollouts])) if self.rollouts else math.nan

    @property
    def collisions(self) -> int:
        """Contacts of the true body with an obstacle, over all rollouts."""
        return sum(r.collisions for r in self.rollouts)

    @property
    def min_clearance(self) -> float:
        """Smallest clearance over all rollouts."""
        return float(min(r.min_clearance for r in self.rollouts)) if self.rollouts else math.nan

    @property
    def clearance_median(self) -> float:
        """Median over the rollouts of each one's least clearance (metres, body to obstacle)."""
        return (
            float(np.median([r.min_clearance for r in self.rollouts]))
            if self.rollouts
            else math.nan
        )

    def summary(self) -> dict:
        """The headline figures as plain data (NaN as None, for JSON)."""

        def clean(v: float) -> float | None:
            return None if not math.isfinite(v) else float(v)

        return {
            "success_rate": clean(self.success_rate),
            "path_ratio_median": clean(self.path_ratio_median),
            "path_ratio_mean": clean(self.path_ratio_mean),
            "path_ratio_p90": clean(self.path_ratio_p90),
            "contacts_per_rollout": clean(self.contacts_per_rollout),
            "min_clearance": clean(self.min_clearance),
            "collisions": self.collisions,
            "n_starts": self.n_starts,
            "mean_steps": clean(float(np.mean([r.steps for r in self.rollouts]))),
        }

    def __str__(self) -> str:
        """The headline figures as a small table."""
        s = self.summary()

        def fmt(v: float | None, digits: int = 3) -> str:
            return "n/a" if v is None else f"{v:.{digits}f}"

        p90 = "inf" if s["path_ratio_p90"] is None and self.rollouts else fmt(s["path_ratio_p90"])
        rows = [
            ("rollouts", f"{self.n_starts}" + ("" if self.complete else " (stopped early)")),
            ("success rate", fmt(s["success_rate"])),
            ("path ratio median", fmt(s["path_ratio_median"]) + " (successful rollouts)"),
            ("path ratio p90", p90 + " (failures count as inf)"),
            ("contacts per rollout", fmt(s["contacts_per_rollout"], 2)),
            ("min clearance", fmt(s["min_clearance"]) + " m, body to obstacle"),
            ("collisions", str(s["collisions"])),
        ]
        return "\n".join(f"{name:<22}{value}" for name, value in rows)

    def trajectories(self) -> list[dict]:
        """Each rollout as ``{"start", "success", "contacts", "path"}`` (the path at every
        simulation step)."""
        return [
            {
                "start": list(r.start),
                "success": r.success,
                "contacts": r.contacts,
                "path": p.tolist(),
            }
            for r, p in zip(self.rollouts, self.paths, strict=True)
        ]

    def trajectories_csv(self) -> str:
        """Every rollout's path as CSV, one row per simulation step, in the columns
        ``rollout,step,x,y,success,contacts``: the rollout's index from 0, the step from 0 (the
        start), the position in map coordinates (metres), and the rollout's outcome (1 reached
        the target, 0 not) and contacts on each of its rows, for ROS tools and spreadsheets."""
        buf = io.StringIO()
        w = csv.writer(buf, lineterminator="\n")
        w.writerow(("rollout", "step", "x", "y", "success", "contacts"))
        for k, (r, p) in enumerate(zip(self.rollouts, self.paths, strict=True)):
            ok = int(r.success)
            w.writerows(
                (k, i, repr(float(x)), repr(float(y)), ok, r.contacts) for i, (x, y) in enumerate(p)
            )
        return buf.getvalue()

    def records(self) -> list[dict]:
        return [asdict(r) for r in self.rollouts]


class Geodesic:
    """Shortest-path distance to the target disc over the point robot's free space (fast marching).

    With ``inflate`` > 0 the obstacles are first grown by that many metres
    (outside the target disc): the shortest way for a body that keeps that
    clearance. ``cells`` = (i0, i1, j0, j1): only that block of the world's raster (columns
    i0..i1-1, rows j0..j1-1), whose edge then counts as a wall (:class:`BandedGeodesic`).
    """

    def __init__(
        self, world: World, inflate: float = 0.0, cells: tuple[int, int, int, int] | None = None
    ):
        self.distance, self.raster = world.geodesic_field(inflate, cells)
        self._known: dict[tuple[float, float], float] = {}

    #: Points whose distance a Geodesic keeps (a criterion's checks ask for the same starts every
    #: 10 episodes, twice a rollout; each interpolation costs about as much as a short rollout).
    KEPT = 100_000

    def __call__(self, x: float, y: float) -> float:
        """Geodesic distance from (x, y), bilinear between cell centres (NaN where unreachable)."""
        known = self._known.get((x, y))
        if known is not None:
            return known
        r = self.raster
        v = r.sample(self.distance, x, y)
        if not math.isfinite(v):  # a masked neighbour: take the nearest cell
            ny, nx = r.shape
            i = min(max(round((x - r.x0) / r.hx - 0.5), 0), nx - 1)
            j = min(max(round((y - r.y0) / r.hy - 0.5), 0), ny - 1)
            v = self.distance[j, i]
        v = float(v)
        if len(self._known) < self.KEPT:
            self._known[(x, y)] = v
        return v


class BandedGeodesic:
    """:class:`Geodesic`'s distance on a large map, by fast marching in a box around each start
    and the target, grown until it gives the whole map's answer.

    A path of length at most D from p to the target disc (centre t, radius r_t) stays inside
    the ellipse |q - p| + |q - t| <= D + r_t. So when the distance D found in a box is finite
    and the box holds that ellipse (as far as it lies in the world), the shortest path of the
    whole map lies in the box too, and D is the whole raster's distance but for fast marching's
    own stencil near the box's edge (on the built-in maps, with first boxes 1 m around the start
    and the target, within 2.2e-6 relative for v2's starts: ``benchmarks/geodesic_error.py``). Else the box grows to the ellipse's bounding box (or doubles, while p is
    unreachable in it) and the march runs again, up to the whole map, whose answer stands (NaN:
    unreachable). The boxes that answered are kept for the starts they hold; a box inside a
    newer one is dropped.
    """

    #: Metres around the start and the target of a first box.
    MARGIN = 5.0

    def __init__(self, world: World, inflate: float = 0.0):
        self.world = world
        self.inflate = inflate
        self.bands: list[tuple[tuple[float, float, float, float], Geodesic]] = []
        self.marches = 0

    def __call__(self, x: float, y: float) -> float:
        """Geodesic distance from (x, y) (NaN where unreachable), as :class:`Geodesic` gives it."""
        for box, band in self.bands:
            if _inside(box, x, y):
                v = band(x, y)
                if box == self.world.bounds or self._settled(box, x, y, v):
                    return v
        tx, ty = self.world.target
        m = self.MARGIN
        box = self._clip((min(x, tx) - m, min(y, ty) - m, max(x, tx) + m, max(y, ty) + m))
        while True:
            band = Geodesic(self.world, self.inflate, self.world.raster.block(box))
            self.marches += 1
            v = band(x, y)
            if self._settled(box, x, y, v) or box == self.world.bounds:
                self.bands = [(b, g) for b, g in self.bands if not _within(b, box)]
                self.bands.append((box, band))
                return v
            if math.isfinite(v):
                box = self._clip(_union(box, self._ellipse_box(x, y, v)))
            else:
                w, h = box[2] - box[0], box[3] - box[1]
                box = self._clip((box[0] - w / 2, box[1] - h / 2, box[2] + w / 2, box[3] + h / 2))

    def _ellipse_box(self, x: float, y: float, d: float) -> tuple[float, float, float, float]:
        """The bounding box of every point a path of length ``d`` from (x, y) to the target disc
        can pass through, with two raster cells to spare (fast marching's stencil)."""
        tx, ty = self.world.target
        a = (d + self.world.target_radius) / 2
        f = math.hypot(tx - x, ty - y) / 2
        b = math.sqrt(max(a * a - f * f, 0.0))
        theta = math.atan2(ty - y, tx - x)
        c, s = math.cos(theta), math.sin(theta)
        wx = math.sqrt((a * c) ** 2 + (b * s) ** 2)
        wy = math.sqrt((a * s) ** 2 + (b * c) ** 2)
        cx, cy = (x + tx) / 2, (y + ty) / 2
        e = 2 * max(self.world.raster.hx, self.world.raster.hy)
        return (cx - wx - e, cy - wy - e, cx + wx + e, cy + wy + e)

    def _settled(self, box, x: float, y: float, d: float) -> bool:
        """Whether ``d``, found in ``box``, is the whole map's distance from (x, y)."""
        if not math.isfinite(d):
            return False
        return _within(self._clip(self._ellipse_box(x, y, d)), box)

    def _clip(self, box):
        xmin, ymin, xmax, ymax = self.world.bounds
        return (max(box[0], xmin), max(box[1], ymin), min(box[2], xmax), min(box[3], ymax))


def _inside(box, x: float, y: float) -> bool:
    return box[0] <= x <= box[2] and box[1] <= y <= box[3]


def _within(inner, outer) -> bool:
    return (
        outer[0] <= inner[0]
        and outer[1] <= inner[1]
        and outer[2] >= inner[2]
        and outer[3] >= inner[3]
    )


def _union(a, b):
    return (min(a[0], b[0]), min(a[1], b[1]), max(a[2], b[2]), max(a[3], b[3]))


_GEODESICS: weakref.WeakKeyDictionary[World, dict[float, Geodesic | BandedGeodesic]] = (
    weakref.WeakKeyDictionary()
)


def geodesic(world: World, inflate: float = 0.0) -> Geodesic | BandedGeodesic:
    """The world's geodesic distance (obstacles grown by ``inflate``), made once per world: on
    the whole raster for a world whose raster is fine (every built-in map), in bands around the
    starts asked for (:class:`BandedGeodesic`) on a larger one."""
    cache = _GEODESICS.setdefault(world, {})
    if inflate not in cache:
        kind = BandedGeodesic if world.large else Geodesic
        cache[inflate] = kind(world, inflate)
    return cache[inflate]


def eval_starts(
    world: World, config: Config, n: int, seed: int, start_set: str = "uniform"
) -> list[tuple[float, float]]:
    """The ``n`` evaluation starts for ``seed``: the same starts for the same seed and map.

    ``start_set='uniform'``: uniform over the robot's free space.
    ``'blocked'``: only starts whose straight way to the target is blocked, see
    :func:`blocked_starts`.
    """
    if start_set == "blocked":
        return blocked_starts(world, config, n, seed)
    if start_set != "uniform":
        raise ConfigError(
            f"must be one of {', '.join(START_SETS)}, got {start_set!r}", field="start_set"
        )
    rng = np.random.default_rng([seed, 0x5EED])
    free = FreeSpace(world, config.robot_radius)
    return [free.sample(rng) for _ in range(n)]


#: Draws per wanted start before :func:`blocked_starts` gives up on a map.
BLOCKED_TRIES = 200


def blocked_starts(world: World, config: Config, n: int, seed: int) -> list[tuple[float, float]]:
    """``n`` seeded free starts whose straight segment to the target, widened by the robot's
    radius, meets an obstacle or a wall: the starts where the obstacles matter.

    Uniform free starts are drawn and kept when the robot's body, swept
    straight from the start to the target point, would touch an obstacle on
    the way (an exact swept-disc test). A map with too few such starts is a
    :class:`ConfigError`.
    """
    rng = np.random.default_rng([seed, 0xB10C])
    free = FreeSpace(world, config.robot_radius)
    tx, ty = world.target
    out: list[tuple[float, float]] = []
    for _ in range(BLOCKED_TRIES * n):
        x, y = free.sample(rng)
        d = math.hypot(tx - x, ty - y)
        if cast(world, x, y, (tx - x) / d, (ty - y) / d, config.robot_radius) < d:
            out.append((x, y))
            if len(out) == n:
                return out
    raise ConfigError(
        f"{world.name or 'this map'} has too few starts whose straight way to the target is "
        f"blocked ({len(out)} of {n} wanted in {BLOCKED_TRIES * n} draws)",
        field="start_set",
    )


def evaluate(
    world: World,
    prbf: PRBF,
    config: Config,
    n_starts: int = 100,
    seed: int = 0,
    *,
    starts: list[tuple[float, float]] | None = None,
    progress_bar: bool = False,
    max_failures: int | None = None,
    max_slow: tuple[float, int] | None = None,
    keep_paths: bool = True,
    clearance: bool = True,
    start_set: str = "uniform",
    optimum: str = "point",
    cut_ratio: float | None = None,
    memory: np.ndarray | None = None,
    learning: bool = False,
    headings: list[float] | None = None,
) -> Evaluation:
    """Greedy rollouts with learning off from ``n_starts`` seeded starts, with the same obstacle behaviour as training.

    ``headings``: each rollout's initial heading (radians; default: from its seeded generator).
    With ``learning`` the rollouts are the learning robot's instead: each is a training episode
    (equation 6 on, with every behaviour of the configuration) from the weights as given, on a
    copy of them that is set back before the next rollout, so that ``prbf`` is not changed and
    every rollout starts from the same value function.

    With ``max_failures`` the evaluation stops at the failure after that many,
    and with ``max_slow = (ratio, n)`` at the successful rollout after the
    n-th whose path ratio exceeds ``ratio`` (the result is then marked
    incomplete): a criterion on the success rate and the median path ratio
    can be decided without running every rollout. ``clearance=False`` skips
    the clearance computation (``min_clearance`` is then NaN). ``start_set``
    chooses the seeded starts (:func:`eval_starts`); ``optimum='body'``
    measures the path ratio against the geodesic of the robot's body
    (obstacles grown by its radius) instead of a point's.

    ``cut_ratio`` (with ``max_slow``, for a criterion whose quantiles count a
    failure as +inf) stops a rollout once its path is longer than ``cut_ratio``
    times its geodesic: it is then above ``max_slow``'s ratio whether it would
    succeed or fail, and failures count towards ``max_slow``'s n too. A cut
    rollout is run again in full only if the evaluation is still undecided
    when every start has run, so a complete evaluation is the same as without
    ``cut_ratio``, and an incomplete one lacks the cut rollouts.

    With ``config.greedy_planning == 'dyna'`` the rollouts sense and plan as in training, each
    from ``memory`` (the robot's obstacle memory, ``Simulation.memory.evidence``) and the
    weights as given; neither is changed.
    """
    _check_inputs(world, prbf, optimum)
    if starts is None:
        starts = eval_starts(world, config, n_starts, seed, start_set)
    geo = geodesic(world, config.robot_radius if optimum == "body" else 0.0)
    if learning:
        sim, reset = _learning_simulation(world, config, prbf)
    else:
        sim, reset = _greedy_simulation(world, config, prbf, memory)

    def run(k: int, max_length: float):
        reset()
        rng = rollout_rng(seed, k)
        heading = 2.0 * math.pi * rng.random()  # drawn in any case: the same rollout after it
        if headings is not None:
            heading = float(headings[k])
        return sim.episode(starts[k], heading, rng, learn=learning, max_length=max_length)

    return _judged(
        world,
        geo,
        starts,
        run,
        max_failures,
        max_slow,
        cut_ratio,
        keep_paths,
        config.robot_radius if clearance else None,
        progress_bar,
    )


#: The generators of evaluations' rollouts kept, with their first states (a criterion's checks
#: evaluate the same 100 starts with the same seeds every 10 episodes).
ROLLOUT_RNGS = 4096
_rollout_rngs: dict[tuple[int, int], tuple[np.random.Generator, dict]] = {}


def rollout_rng(seed: int, k: int) -> np.random.Generator:
    """``np.random.default_rng([seed, k])``, rollout k's generator under evaluation seed ``seed``:
    the same draws, bit for bit. A generator made before is set back to its first state (a few
    microseconds) instead of being made again from its seed sequence (about forty), so the
    generator returned is valid until the next call for the same (seed, k)."""
    kept = _rollout_rngs.get((seed, k))
    if kept is None:
        rng = np.random.default_rng([seed, k])
        if len(_rollout_rngs) < ROLLOUT_RNGS:
            _rollout_rngs[(seed, k)] = (rng, rng.bit_generator.state)
        return rng
    rng, first = kept
    rng.bit_generator.state = first
    return rng


def replay_rollout(
    world: World, prbf: PRBF, config: Config, start: tuple[float, float], seed: int, k: int,
    max_length: float,
):  # fmt: skip
    """Rollout ``k`` of :func:`evaluate` with ``seed`` from ``start`` again, greedy and frozen,
    stopped once its path is longer than ``max_length`` metres: the same rollout up to there
    (its counts then tell what happened in that first part)."""
    sim, reset = _greedy_simulation(world, config, prbf, None)
    reset()
    rng = rollout_rng(seed, k)
    heading = 2.0 * math.pi * rng.random()
    return sim.episode(start, heading, rng, learn=False, max_length=max_length)


def _check_inputs(world: World, prbf: PRBF, optimum: str) -> None:
    """Refuse an unknown optimum, and a value function of another map (its grid or target not
    the map's: the rollouts would read a V that means nothing there)."""
    if optimum not in GEODESICS:
        raise ConfigError(
            f"must be one of {', '.join(GEODESICS)}, got {optimum!r}", field="optimum"
        )
    misfit = prbf.misfit(world)
    if misfit is not None:
        raise ConfigError(
            f"the value function is not one of {world.name or 'this map'}: {misfit} (evaluate "
            "a network on the map it was trained on)",
            field="prbf",
        )


def _learning_simulation(
    world: World, config: Config, prbf: PRBF
) -> tuple[Simulation, Callable[[], None]]:
    """The :class:`Simulation` of the learning robot's rollouts (:func:`evaluate` with
    ``learning``): on a copy of ``prbf`` whose weights are set back to ``prbf``'s before each."""
    if config.greedy_planning != "off" or config.dyna != "off" or config.replay_sweeps > 0:
        raise ConfigError(
            "the learning robot's rollouts are the paper's learner's: they take no Dyna "
            "planning nor replay",
            field="learning",
        )
    sim = Simulation(world, config, prbf.copy(), remember=False)
    return sim, lambda: sim.prbf.set_weights(prbf)


def _greedy_simulation(
    world: World, config: Config, prbf: PRBF, memory: np.ndarray | None
) -> tuple[Simulation, Callable[[], None]]:
    """The :class:`Simulation` of :func:`evaluate`'s rollouts, and what to do before each.

    With greedy planning, the rollouts plan on a copy of ``prbf`` from ``memory``, and each starts
    again from what the robot knew when the evaluation began; without, there is nothing to reset.
    """
    if config.greedy_planning == "off":
        return Simulation(world, config, prbf, remember=False), lambda: None
    if memory is None:
        raise ConfigError(
            "greedy_planning='dyna' needs the robot's obstacle memory, and none came with "
            "this value function (pass a learner's sim.memory.evidence; model files that "
            "train writes keep it)",
            field="greedy_planning",
        )
    # prbf stays as it is: the rollouts plan on a copy
    sim = Simulation(world, config, prbf.copy(), remember=True)
    if memory.shape != sim.memory.evidence.shape:
        raise ConfigError(
            f"the obstacle memory has shape {memory.shape}, this map and configuration "
            f"need {sim.memory.evidence.shape}",
            field="greedy_planning",
        )
    known = sim.set_obstacle_memory(memory)

    def reset() -> None:
        sim.prbf.set_weights(prbf)
        sim.restore_obstacle_memory(known)

    return sim, reset


def _judged(
    world: World,
    geo: Geodesic | BandedGeodesic,
    starts: list[tuple[float, float]],
    run: Callable[[int, float], Any],
    max_failures: int | None,
    max_slow: tuple[float, int] | None,
    cut_ratio: float | None,
    keep_paths: bool,
    radius: float | None,
    progress_bar: bool = False,
) -> Evaluation:
    """The rollouts ``run(k, max_length)`` from ``starts``, in order, with :func:`evaluate`'s early
    stop and cut; ``run`` gives ``steps``, ``path_length``, ``success``, ``reflexes``,
    ``bypasses``, ``decisions`` and ``path``. ``radius``: the robot's, for the clearance (None:
    no clearance)."""
    n = len(starts)
    slots: list[tuple[Rollout, np.ndarray | None] | None] = [None] * n
    cut: list[int] = []  # rollouts stopped at cut_ratio x their geodesic, to resolve at the end
    cuts: dict[int, Rollout] = {}
    believed: dict[int, np.ndarray] = {}  # a drive's believed paths, of the kept rollouts
    geodesics: list[float] = [math.nan] * n  # each start's, once
    failures = slow = 0

    def beliefs() -> list[np.ndarray]:
        return [believed[k] for k in sorted(believed) if slots[k] is not None]

    def partial() -> Evaluation:
        """The rollouts that ran, in order, a cut one as unsuccessful (``cut``)."""
        done = [s if s is not None else (cuts.get(k), None) for k, s in enumerate(slots)]
        return Evaluation(
            [r for r, _ in done if r is not None],
            [p for _, p in done if p is not None],
            False,
            beliefs(),
        )

    def run_one(k: int, g: float, max_length: float) -> bool:
        """Rollout k, whose start's geodesic is ``g``; False when it was cut (its path passed
        ``max_length``)."""
        nonlocal failures, slow
        result = run(k, max_length)
        rollout = _rollout(world, g, starts[k], result, result.path, radius)
        if not result.success and result.path_length > max_length:
            cuts[k] = replace(rollout, cut=True)
            return False
        slots[k] = (rollout, result.path.copy() if keep_paths else None)
        if keep_paths and getattr(result, "believed", None) is not None:
            believed[k] = result.believed.copy()
        failures += not rollout.success
        slow += bool(max_slow is not None and rollout.success and rollout.path_ratio > max_slow[0])
        return True

    def hopeless() -> bool:
        over = slow + (failures + len(cut) if cut_ratio is not None else 0)
        return (max_failures is not None and failures > max_failures) or (
            max_slow is not None and over > max_slow[1]
        )

    for k in bar(range(n), desc="evaluating", unit="start", disable=not progress_bar):
        g = geodesics[k] = geo(*starts[k])
        cap = cut_ratio * g if cut_ratio is not None and g > 0 else math.inf
        if not run_one(k, g, cap):
            cut.append(k)
        if hopeless() and k + 1 < n:
            return partial()
    # the decision needs the cut rollouts' outcomes: run them again in full (the same seeds give
    # the same rollouts, whose first part was cut)
    while cut:
        k = cut.pop(0)
        run_one(k, geodesics[k], math.inf)
        if hopeless() and cut:
            return partial()
    rollouts = [s[0] for s in slots]  # type: ignore[index]
    paths = [s[1] for s in slots if s[1] is not None]  # type: ignore[index]
    return Evaluation(rollouts, paths, believed=beliefs())


def _rollout(
    world: World,
    g: float,
    start,
    run,
    path: np.ndarray,
    radius: float | None,
) -> Rollout:
    """A :class:`Rollout` of a run with ``steps``, ``path_length``, ``success``, ``reflexes``,
    ``bypasses`` and ``decisions`` from ``start``, whose geodesic is ``g``; its clearance is the
    body's, for a robot of ``radius`` (NaN when None)."""
    ratio = run.path_length / g if run.success and g > 0 else math.nan
    clear, hits = math.nan, 0
    if radius is not None:
        gap = world.clearance(path[:, 0], path[:, 1]) - radius
        clear = float(gap.min())
        touching = gap <= CONTACT_DISTANCE
        hits = int(touching[0]) + int(np.count_nonzero(touching[1:] & ~touching[:-1]))
    return Rollout(
        (float(start[0]), float(start[1])),
        bool(run.success),
        int(run.steps),
        float(run.path_length),
        g,
        ratio,
        clear,
        int(run.reflexes + run.bypasses),
        decisions=int(run.decisions),
        collisions=hits,
    )


class Driven(NamedTuple):
    """One rollout of a :class:`Planner`."""

    steps: int
    """Simulation steps."""
    path_length: float
    success: bool
    reflexes: int
    bypasses: int
    path: np.ndarray
    decisions: int
    """Headings the planner gave (the environment's steps)."""


class Planner(Protocol):
    """A policy that steers the learner's robot one decision at a time (a map planner, a bug
    algorithm, a replanner): ``begin`` at each rollout's start, then ``heading`` at every decision."""

    def begin(self, x: float, y: float) -> None: ...

    def heading(self, x: float, y: float) -> float: ...


def drive_planner(
    sim: Simulation,
    planner: Planner,
    start: tuple[float, float],
    rng: np.random.Generator,
    max_length: float = math.inf,
) -> Driven:
    """One rollout of ``planner`` on ``sim``'s robot from ``start`` (the initial heading drawn
    from ``rng`` as in :func:`evaluate`), until the target, the step cap or a path longer than
    ``max_length``."""
    sim.begin(start, 2.0 * math.pi * rng.random())
    planner.begin(*start)
    decisions = 0
    while True:
        drive = sim.drive(planner.heading(*sim.position), rng)
        decisions += 1
        if drive.reached or drive.capped or sim.path_length > max_length:
            break
    n = sim.counters
    path = sim.path[: sim.steps + 1]
    return Driven(sim.steps, sim.path_length, drive.reached, int(n[1]), int(n[2]), path, decisions)


class _Stateless:
    """A heading function as a :class:`Planner`."""

    def __init__(self, heading: Callable[[float, float], float]):
        self.heading = heading

    def begin(self, x: float, y: float) -> None:
        pass


def evaluate_planner(
    world: World,
    config: Config,
    planner: Planner | Callable[[float, float], float],
    starts: list[tuple[float, float]],
    seed: int = 0,
    *,
    optimum: str = "body",
    max_failures: int | None = None,
    max_slow: tuple[float, int] | None = None,
    cut_ratio: float | None = None,
    keep_paths: bool = True,
    clearance: bool = True,
) -> Evaluation:
    """Rollouts of a planner (or a heading function ``heading(x, y)``, e.g. of
    :mod:`rbfnav.planners.mapped`) from ``starts``, with the learner's robot, obstacle behaviour,
    decision interval, step cap and initial headings, judged as :func:`evaluate` judges (the same
    early stop and cut), so that its paths, clearances and contacts compare with the learner's."""
    geo = geodesic(world, config.robot_radius if optimum == "body" else 0.0)
    sim = Simulation(world, config)
    if not hasattr(planner, "begin"):
        planner = _Stateless(planner)  # type: ignore[arg-type]

    def run(k: int, max_length: float) -> Driven:
        return drive_planner(sim, planner, starts[k], rollout_rng(seed, k), max_length)

    radius = config.robot_radius if clearance else None
    return _judged(world, geo, starts, run, max_failures, max_slow, cut_ratio, keep_paths, radius)
