"""When has the robot "learned"? One exact criterion, and a run that measures when it is met.

Criterion v2, the project's criterion (the defaults of :class:`Criterion`): every
``eval_every`` episodes, and once before training, a greedy evaluation with
learning off runs from 100 seeded *blocked* starts, whose straight way to the
target meets an obstacle (the same starts every time, for every variant and
seed). A policy has learned when its success rate is at least 0.95, and its
median path ratio at most 1.2 and its 90th percentile at most 1.5, a failed
rollout counting as +inf, the path ratio measured against the geodesic of the
robot's body. The episodes to criterion are the first count at which it is met;
a run that meets it before training has "met before learning"; a run that
never meets it within ``max_episodes`` counts as not reached. Criterion v1
(uniform starts, the median over successful rollouts at most 1.25) stays in
:data:`CRITERIA`, to make its tables again.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field, replace
from typing import NamedTuple

import numpy as np

from ..config import Config
from ..learning.learner import TDLearner
from ..learning.prbf import PRBF
from ..maps.world import World
from ..policy.evaluation import Evaluation, eval_starts, evaluate, replay_rollout
from ..sim import cast


@dataclass(frozen=True)
class Criterion:
    """The definition of "learned"."""

    success_rate: float = 0.95
    """Least success rate of the greedy evaluation."""
    path_ratio_median: float = 1.2
    """Largest median path ratio (path length / geodesic optimum)."""
    eval_every: int = 10
    """Episodes between evaluations."""
    eval_starts: int = 100
    """Seeded starts of each evaluation."""
    max_episodes: int = 1000
    """Episodes after which a run that has not met the criterion counts as not reached."""
    eval_seed: int = 0
    """Seed of the evaluation starts (the same for every variant and training seed)."""
    name: str = "v2"
    """Which criterion this is: 'v2' (the project's) or 'v1' (uniform starts, median over successes)."""
    starts: str = "blocked"
    """The evaluation starts: only 'blocked' ones (whose straight way to the target meets an
    obstacle), or 'uniform' free starts."""
    optimum: str = "body"
    """The path ratio's geodesic: the robot's 'body' (obstacles grown by its radius), or a 'point''s."""
    path_ratio_p90: float | None = 1.5
    """Largest 90th-percentile path ratio (failures count as +inf); None: not judged."""
    failures_in_quantiles: bool = True
    """True: the median is over every rollout, a failure counting as +inf; False: over successes."""
    untrained: bool = True
    """Evaluate every run before training too; a run that meets the criterion then has "met
    before learning" (episodes to criterion 0), never "learned in N episodes"."""

    def to_dict(self) -> dict:
        return asdict(self)

    def judge(self, ev: Evaluation) -> Check:
        """An evaluation against this criterion."""
        if self.failures_in_quantiles:
            median = ev.path_ratio_quantile(0.5) if ev.rollouts else math.nan
        else:
            median = ev.path_ratio_median
        p90 = ev.path_ratio_p90
        met = self.met(ev.success_rate, median, ev.complete) and (
            self.path_ratio_p90 is None or p90 <= self.path_ratio_p90
        )
        return Check(met, ev.success_rate, finite_or_none(median), ev.complete, finite_or_none(p90))

    def met(
        self, success_rate: float, path_ratio_median: float | None, complete: bool = True
    ) -> bool:
        """Whether an evaluation with these figures meets the criterion (None or NaN: no success)."""
        ratio = path_ratio_median
        return (
            complete
            and success_rate >= self.success_rate
            and ratio is not None
            and math.isfinite(ratio)
            and ratio <= self.path_ratio_median
        )

    @property
    def max_failures(self) -> int:
        """Failures after which the success rate can no longer reach the threshold."""
        return math.floor(self.eval_starts * (1.0 - self.success_rate) + 1e-9)

    @property
    def max_slow(self) -> int:
        """Successful rollouts above the path-ratio threshold after which the median must exceed it.

        More than half of all the starts above the threshold puts more than
        half of the successful rollouts above it, whatever the rest do.
        """
        return self.eval_starts // 2

    @property
    def cut_ratio(self) -> float | None:
        """A rollout longer than this times its geodesic cannot count towards the 90th
        percentile, whether it would succeed or fail (failures count as +inf): the evaluation may
        stop it there (:func:`rbfnav.policy.evaluation.evaluate`). None without such a percentile."""
        if self.path_ratio_p90 is not None and self.failures_in_quantiles:
            return self.path_ratio_p90
        return None

    @property
    def early_stop(self) -> tuple[float, int]:
        """(ratio, n): an evaluation may stop at the n+1-th successful rollout above ratio.

        With a 90th-percentile threshold, more than a tenth of the starts above it fails the
        criterion whatever the rest do; otherwise more than half above the median's threshold.
        """
        if self.path_ratio_p90 is not None:
            return self.path_ratio_p90, math.floor(0.1 * self.eval_starts + 1e-9)
        return self.path_ratio_median, self.max_slow


def finite_or_none(v: float) -> float | None:
    """``v`` as a float, or None when it is infinite or NaN (JSON has no inf)."""
    return float(v) if math.isfinite(v) else None


def median_none_as_inf(values: Sequence[float | None]) -> float | None:
    """Median of values where None stands for +inf (a failure's path ratio, or a figure stored as
    None because it was infinite); None when the median itself is infinite or there are none."""
    vals = [math.inf if v is None else float(v) for v in values]
    return finite_or_none(float(np.median(vals))) if vals else None


#: The lenient criterion every claim is also judged by (reported beside v2, not counted): v2's
#: starts and optimum with success >= 0.9, median <= 1.5 and 90th percentile <= 3.0, so that a
#: reader sees which verdicts the strictness of v2 decides.
LENIENT = Criterion(name="lenient", success_rate=0.9, path_ratio_median=1.5, path_ratio_p90=3.0)


def lenient_of(criterion: Criterion) -> Criterion | None:
    """:data:`LENIENT`'s thresholds on ``criterion``'s evaluations (its starts, schedule and
    budget), or None when ``criterion`` is not of v2's kind (blocked starts, failures in the
    quantiles) or is no stricter."""
    if criterion.starts != "blocked" or not criterion.failures_in_quantiles:
        return None
    out = replace(
        criterion,
        name="lenient",
        success_rate=LENIENT.success_rate,
        path_ratio_median=LENIENT.path_ratio_median,
        path_ratio_p90=LENIENT.path_ratio_p90,
    )
    return out if weaker(out, criterion) and out != criterion else None


#: The project's criteria by name: 'v2' (the defaults: blocked starts, the body's optimum,
#: failures as +inf in the quantiles, median <= 1.2 and 90th percentile <= 1.5, an evaluation
#: before training) and 'v1' (the criterion until v2 landed, kept so that its tables can be
#: made again).
CRITERIA = {
    "v2": Criterion(),
    "v1": Criterion(
        name="v1", path_ratio_median=1.25, starts="uniform", optimum="point",
        path_ratio_p90=None, failures_in_quantiles=False, untrained=False,
    ),
}  # fmt: skip


@dataclass
class CurvePoint:
    """One evaluation during a run."""

    episodes: int
    """Training episodes done when the evaluation ran."""
    steps: int
    """Training simulation steps done by then."""
    success_rate: float
    """Success rate of the rollouts that ran (all of them unless ``complete`` is False)."""
    path_ratio_median: float | None
    complete: bool
    """False when the evaluation stopped at the rollout that made the criterion unreachable."""
    met: bool


@dataclass
class RunResult:
    """A training run measured against the criterion."""

    episodes_to_criterion: int | None
    steps_to_criterion: int | None
    """Training simulation steps spent until the criterion was met (evaluation steps not counted)."""
    episodes: int
    steps: int
    curve: list[CurvePoint] = field(default_factory=list)
    train_success: list[bool] = field(default_factory=list)
    seconds: float = 0.0
    learning_steps: int = 0
    """Training learning steps (environment steps of the Gymnasium task) done in all."""
    learning_steps_to_criterion: int | None = None
    learner: TDLearner | None = field(default=None, repr=False)
    """The learner as the run left it (at the criterion, or after ``max_episodes``)."""
    untrained: Check | None = None
    """The evaluation before training (criteria with ``untrained``)."""
    met_before_learning: bool = False
    """The untrained policy met the criterion already: nothing was learned to meet it."""
    episodes_to_lenient: int | None = None
    """Episodes until the ``lenient`` criterion of :func:`run_to_criterion` was met (0: before
    learning; None: not met, or no lenient criterion)."""

    @property
    def reached(self) -> bool:
        return self.episodes_to_criterion is not None


def criterion_from(data: dict | None) -> Criterion:
    """A criterion from plain data: ``name`` ('v2' by default) picks one of :data:`CRITERIA`, the
    other keys override its fields. Unknown keys raise TypeError, as the dataclass does."""
    data = dict(data or {})
    name = data.pop("name", "v2")
    if name not in CRITERIA:
        raise ValueError(f"unknown criterion {name!r} (criteria: {', '.join(CRITERIA)})")
    return replace(CRITERIA[name], **data)


class Check(NamedTuple):
    """One evaluation of a learner's greedy policy against the criterion."""

    met: bool
    success_rate: float
    path_ratio_median: float | None
    """None when it is infinite or undefined (no rollout succeeded)."""
    complete: bool
    """False when the evaluation stopped early, once the criterion could no longer be met."""
    path_ratio_p90: float | None = None
    """The 90th percentile, failures as +inf; None when infinite."""


def criterion_starts(world: World, config: Config, criterion: Criterion) -> list:
    """The criterion's evaluation starts on ``world`` (the same for every variant and seed)."""
    return eval_starts(world, config, criterion.eval_starts, criterion.eval_seed, criterion.starts)


def full_evaluation(
    world: World,
    prbf: PRBF,
    config: Config,
    criterion: Criterion,
    starts: list | None = None,
    *,
    keep_paths: bool = False,
    clearance: bool = True,
    memory: np.ndarray | None = None,
) -> Evaluation:
    """A greedy evaluation from every one of the criterion's starts, with no early stop
    (``memory``: the robot's obstacle memory, which ``greedy_planning`` needs)."""
    return evaluate(
        world,
        prbf,
        config,
        starts=criterion_starts(world, config, criterion) if starts is None else starts,
        seed=criterion.eval_seed,
        keep_paths=keep_paths,
        clearance=clearance,
        optimum=criterion.optimum,
        memory=memory,
    )


def learner_evaluation(
    learner: TDLearner,
    criterion: Criterion,
    starts: list | None = None,
    *,
    keep_paths: bool = False,
    clearance: bool = True,
) -> Evaluation:
    """:func:`full_evaluation` of a learner as it stands: its map, value function,
    configuration and obstacle memory (which ``greedy_planning`` plans on)."""
    return full_evaluation(
        learner.world,
        learner.prbf,
        learner.config,
        criterion,
        starts,
        keep_paths=keep_paths,
        clearance=clearance,
        memory=learner.sim.memory.evidence,
    )


def check_evaluation(
    learner: TDLearner, criterion: Criterion, starts, *, cut: bool = True
) -> Evaluation:
    """The evaluation :func:`check` judges: greedy rollouts from ``starts`` that stop once the
    criterion is out of reach (and, with ``cut``, cut past the 90th percentile's threshold)."""
    return evaluate(
        learner.world,
        learner.prbf,
        learner.config,
        starts=starts,
        seed=criterion.eval_seed,
        max_failures=criterion.max_failures,
        max_slow=criterion.early_stop,
        keep_paths=False,
        clearance=False,
        optimum=criterion.optimum,
        cut_ratio=criterion.cut_ratio if cut else None,
        memory=learner.sim.memory.evidence,
    )


def check(learner: TDLearner, criterion: Criterion, starts) -> Check:
    """Evaluate the learner's greedy policy from ``starts`` against ``criterion``."""
    return criterion.judge(check_evaluation(learner, criterion, starts))


def weaker(lenient: Criterion, strict: Criterion) -> bool:
    """True when every evaluation that meets ``strict`` meets ``lenient`` too: the same starts,
    optimum and quantiles, and no threshold of ``lenient`` stricter."""
    same = ("eval_starts", "eval_seed", "starts", "optimum", "failures_in_quantiles")
    if any(getattr(lenient, k) != getattr(strict, k) for k in same):
        return False
    if lenient.success_rate > strict.success_rate:
        return False
    if lenient.path_ratio_median < strict.path_ratio_median:
        return False
    if lenient.path_ratio_p90 is None:
        return True
    return strict.path_ratio_p90 is not None and lenient.path_ratio_p90 >= strict.path_ratio_p90


def run_to_criterion(
    world: World,
    config: Config,
    seed: int,
    criterion: Criterion | None = None,
    *,
    stop_at_criterion: bool = True,
    lenient: Criterion | None = None,
) -> RunResult:
    """Train until the criterion is met (or ``max_episodes``), evaluating every ``eval_every`` episodes.

    With ``lenient``, a second criterion is checked at the same points until it is met
    (``RunResult.episodes_to_lenient``). A :func:`weaker` ``lenient`` is met wherever
    ``criterion`` is, and shares its evaluation until it is met: that evaluation stops only once
    ``lenient`` is out of reach, which puts ``criterion`` out of reach too, and when it runs every
    rollout it is the full evaluation that judges both (:func:`judge_both`). The verdicts, and so
    the episodes to each criterion, are those of two evaluations of their own; only the figures
    of a check that stopped early (the curve's success rate and median) come from the rollouts
    the shared evaluation ran. Any other ``lenient`` has an evaluation of its own.
    """
    criterion = criterion or Criterion()
    t0 = time.perf_counter()
    learner = TDLearner(world, config, seed=seed)
    starts = criterion_starts(world, config, criterion)
    shared = lenient is not None and weaker(lenient, criterion)  # met wherever criterion is
    lenient_starts = None
    if lenient is not None:
        lenient_starts = starts if shared else criterion_starts(world, config, lenient)
    result = RunResult(None, None, 0, 0)

    def check_both() -> Check:
        """The check of ``criterion``, and of ``lenient`` while it is not met."""
        if lenient is None or result.episodes_to_lenient is not None:
            return check(learner, criterion, starts)
        if shared:
            c, met_lenient = judge_both(learner, criterion, lenient, starts)
        else:
            c = check(learner, criterion, starts)
            met_lenient = check(learner, lenient, lenient_starts).met
        if met_lenient:
            result.episodes_to_lenient = learner.episodes_done
        return c

    steps = 0
    if criterion.untrained:
        result.untrained = check_both()
        if result.untrained.met:
            result.met_before_learning = True
            result.episodes_to_criterion = result.steps_to_criterion = 0
            result.learning_steps_to_criterion = 0
            if stop_at_criterion:
                result.seconds = time.perf_counter() - t0
                result.learner = learner
                return result
    while result.episodes < criterion.max_episodes:
        for record in learner.learn(
            min(criterion.eval_every, criterion.max_episodes - result.episodes)
        ):
            steps += record.steps
            result.learning_steps += record.learning_steps
            result.train_success.append(record.success)
        result.episodes = learner.episodes_done
        result.steps = steps
        c = check_both()
        met = c.met
        result.curve.append(
            CurvePoint(result.episodes, steps, c.success_rate, c.path_ratio_median, c.complete, met)
        )
        if met and result.episodes_to_criterion is None:
            result.episodes_to_criterion = result.episodes
            result.steps_to_criterion = steps
            result.learning_steps_to_criterion = result.learning_steps
            if stop_at_criterion:
                break
    result.seconds = time.perf_counter() - t0
    result.learner = learner
    return result


def judge_both(
    learner: TDLearner, criterion: Criterion, lenient: Criterion, starts
) -> tuple[Check, bool]:
    """``criterion``'s check and whether ``lenient`` (:func:`weaker`) is met, from one evaluation
    that stops as ``lenient``'s check does.

    Stopped early, it has put ``lenient`` out of reach, and so ``criterion``, which is met only
    where ``lenient`` is; complete, it is the full evaluation, rollout for rollout, which is what
    either check judges when it runs to the end, and either check that stops early would have
    judged it unmet too. So both verdicts are those of the two checks of their own.
    """
    ev = check_evaluation(learner, lenient, starts)
    return criterion.judge(ev), lenient.judge(ev).met


def finite_median(values: Sequence[float | None]) -> float | None:
    """Median of the values that are given and finite; None when there are none."""
    vals = [v for v in values if v is not None and math.isfinite(v)]
    return float(np.median(vals)) if vals else None


def summarise(values: list[int | None]) -> dict:
    """Median, interquartile range and reached fraction of episodes-to-criterion (None = not reached).

    Unreached runs count as larger than any reached one, so the median and
    quartiles are None when they fall among the unreached runs.
    """
    n = len(values)
    reached = sorted(v for v in values if v is not None)
    out = {"reached_fraction": len(reached) / n if n else 0.0}
    for name, q in (("q1", 0.25), ("median", 0.5), ("q3", 0.75)):
        # the order statistic, with unreached runs sorted last (as +infinity)
        pos = q * (n - 1)
        lo, hi = math.floor(pos), math.ceil(pos)
        if hi >= len(reached):
            out[name] = None
        else:
            out[name] = float(reached[lo] + (reached[hi] - reached[lo]) * (pos - lo))
    return out


# --- the paper's own quantities ---------------------------------------------------------------
#
# Criterion v2 judges a frozen policy. The paper's figures show other things: Fig. 3 the
# learning robot that stops trying to go through the obstacle, Fig. 4 the robot that circles a
# local maximum of V in a room, Fig. 5 the learning robot's trajectory after 40 episodes, Fig. 6
# which starts training reaches from. Each is measured here, as defined before the runs that
# report it (docs/reproduction.md, "The paper's quantities").

#: Fig. 3: training episodes averaged in one window of the "knows the obstacle" test.
KNOWS_WINDOW = 10
#: Fig. 3: the most reflexes per training episode, averaged over a window, of a robot that
#: "knows the obstacle position and doesn't try to move close to it".
KNOWS_REFLEXES = 1.0


def knows_obstacle(
    reflexes: Sequence[int], window: int = KNOWS_WINDOW, most: float = KNOWS_REFLEXES
) -> int | None:
    """Fig. 3's quantity: the first episode count e after which the learning robot's mean
    reflexes over every ``window`` consecutive training episodes stay at most ``most`` (the
    windows starting at episode e, e + 1, ... up to the last full window of the run); None when
    the run's last window is above it (or the run has fewer than ``window`` episodes)."""
    r = np.asarray(reflexes, dtype=float)
    if r.size < window:
        return None
    sums = np.convolve(r, np.ones(window), mode="valid")  # sums[j] = r[j:j + window].sum()
    above = np.flatnonzero(sums > most * window + 1e-9)
    if above.size == 0:
        return 0
    e = int(above[-1]) + 1
    return e if e < sums.size else None


@dataclass(frozen=True)
class TrapTest:
    """When a failed rollout is a *trap* (Figs. 4 and 5): it ends circling a local maximum of V,
    meeting at most ``contacts`` obstacles while it circles, instead of pressing on against one."""

    tail_steps: int = 2000
    """Simulation steps at the end of the rollout (200 learning steps) that must circle."""
    radius: float = 0.5
    """Metres from the tail's median point within which the circling points stay (2.5 step
    lengths: circling, not travelling)."""
    share: float = 0.85
    """Least share of the tail's points within ``radius``: a stuck check's escape (250 steps,
    one at most in a tail) takes the robot away for a moment without ending the trap."""
    contacts: int = 1
    """Most contacts (reflexes and bypasses) in the tail."""
    ring: float = 1.0
    """Metres around the circling points' highest V at which V must be lower (at every point of
    a ring of ``ring_points`` that the body can reach straight from there): a local maximum.
    A point beyond a wall does not count: V there, however high, does not draw the robot."""
    ring_points: int = 16


TRAP = TrapTest()


def _circled(path: np.ndarray, test: TrapTest) -> np.ndarray | None:
    """The tail's points within ``radius`` of its median point when they are at least ``share``
    of the tail (the path circles one point), else None."""
    if path.shape[0] <= test.tail_steps:
        return None
    tail = path[-test.tail_steps :]
    m = np.median(tail, axis=0)
    near = np.hypot(tail[:, 0] - m[0], tail[:, 1] - m[1]) <= test.radius
    return tail[near] if near.mean() >= test.share else None


def circling(path: np.ndarray, test: TrapTest = TRAP) -> bool:
    """True when the path's last ``tail_steps`` circle one point (see :class:`TrapTest`)."""
    return _circled(path, test) is not None


def local_maximum(
    prbf: PRBF, world: World, robot_radius: float, points: np.ndarray, test: TrapTest = TRAP
) -> bool:
    """True when the highest V at ``points`` is higher than V at every point of the ring around
    it that the robot's body can reach straight from there (a point beyond a wall is left out:
    it does not draw the robot, however high V is there)."""
    v = prbf(points[:, 0], points[:, 1])
    px, py = (float(c) for c in points[int(np.argmax(v))])
    a = 2.0 * np.pi * np.arange(test.ring_points) / test.ring_points
    seen = [
        (px + test.ring * math.cos(t), py + test.ring * math.sin(t))
        for t in a
        if cast(world, px, py, math.cos(t), math.sin(t), robot_radius) >= test.ring
    ]
    if not seen:
        return True
    rx, ry = np.array(seen).T
    return bool(float(v.max()) > float(prbf(rx, ry).max()))


def tail_contacts(
    world: World, prbf: PRBF, config: Config, start, seed: int, k: int, path: np.ndarray,
    contacts: int, test: TrapTest = TRAP,
) -> int:  # fmt: skip
    """Contacts of rollout ``k`` (``seed``, as :func:`evaluate` ran it) in its last
    ``tail_steps``: its ``contacts`` less those of the same rollout run again up to the tail.

    The replay stops once its path is longer than the path before the tail (the rollout's own
    length there, summed again from its positions): a contact at the very step of the cut, where
    the robot stops without moving, may fall on either side of it."""
    head = path[: path.shape[0] - test.tail_steps]
    before = float(np.hypot(*np.diff(head, axis=0).T).sum()) if head.shape[0] > 1 else 0.0
    run = replay_rollout(world, prbf, config, start, seed, k, before)
    return contacts - int(run.reflexes + run.bypasses)


def traps(
    ev: Evaluation, prbf: PRBF, world: World, config: Config, seed: int, test: TrapTest = TRAP
) -> dict:
    """Figs. 4 and 5: the failed rollouts of a complete frozen evaluation with paths (run with
    ``seed``), counted as ``failures``, ``circling`` (their tail circles one point, whatever
    their contacts) and ``traps`` (circling a local maximum of V with at most ``test.contacts``
    contacts in the tail)."""
    if len(ev.paths) != len(ev.rollouts):
        raise ValueError("traps need the evaluation's paths (keep_paths=True)")
    out = {"rollouts": len(ev.rollouts), "failures": 0, "circling": 0, "traps": 0}
    for k, (rollout, path) in enumerate(zip(ev.rollouts, ev.paths, strict=True)):
        if rollout.success:
            continue
        out["failures"] += 1
        points = _circled(path, test)
        if points is None:
            continue
        out["circling"] += 1
        if not local_maximum(prbf, world, config.robot_radius, points, test):
            continue
        if rollout.contacts <= test.contacts or (
            tail_contacts(world, prbf, config, rollout.start, seed, k, path, rollout.contacts, test)
            <= test.contacts
        ):
            out["traps"] += 1
    return out


def door_values(prbf: PRBF, rooms: dict[str, tuple[tuple[float, float], tuple[float, float]]]):
    """Fig. 4b: V at each room's door and at its centre, ``{room: [V(door), V(centre)]}``; the
    paper's "local minima in the entrance" are doors below their room's centre."""
    return {
        name: [float(prbf(*door)), float(prbf(*centre))] for name, (door, centre) in rooms.items()
    }


#: Fig. 6: the training episodes whose success by start band is reported (the paper: "after
#: finishing the learning process (about 500 episodes)").
BAND_EPISODES = (450, 550)
#: Fig. 6: the bands of the starts' path distance from the target, as fractions of the map's
#: farthest start point by path: near, middle and far thirds.
BANDS = (("near", 0.0, 1 / 3), ("middle", 1 / 3, 2 / 3), ("far", 2 / 3, math.inf))


def band_success(
    starts: Sequence[tuple[float, float]],
    successes: Sequence[bool],
    distance,
    farthest: float,
    episodes: tuple[int, int] = BAND_EPISODES,
) -> dict[str, list[int]]:
    """Fig. 6's quantity: training episodes ``episodes[0]`` to ``episodes[1] - 1`` (or the
    run's last ``episodes[1] - episodes[0]`` when it stopped earlier, at the criterion) by the
    band of their start's path distance ``distance(x, y)`` from the target, as
    ``{band: [successes, episodes]}``. A start that the body's fast march leaves unreached (NaN
    or inf: a sliver the raster's rounding cuts off) counts in no band."""
    n = len(successes)
    width = episodes[1] - episodes[0]
    hi = min(episodes[1], n)
    lo = max(0, min(episodes[0], hi - width))
    out = {name: [0, 0] for name, _, _ in BANDS}
    for k in range(lo, hi):
        d = distance(*starts[k]) / farthest
        for name, a, b in BANDS:
            if a <= d < b:
                out[name][0] += int(bool(successes[k]))
                out[name][1] += 1
                break
    return out
