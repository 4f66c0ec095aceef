"""TD learning over episodes (section 3), with the paper's improvements (section 4) as options.

One learner owns one ``numpy.random.Generator``: it draws the initial
weights (for init='random'), every start point and initial heading, and every
random choice of the robot inside an episode. The same seed therefore gives
the same weights and records, bit for bit.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import asdict, dataclass, fields

import numpy as np

from ..config import Config, load_preset, validate
from ..maps.starts import FreeSpace, Novelty, sampler
from ..maps.world import World
from ..progress import bar as progress
from ..sim import EpisodeCounts, Simulation
from .prbf import PRBF


def check_seed(seed: object) -> None:
    """Raise ValueError naming the seed unless it is None or an integer >= 0 (what numpy's
    generators take), so that a bad seed fails where it is given, in one line."""
    if seed is None:
        return
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer):
        raise ValueError(f"seed must be an integer >= 0 or None, got {seed!r}")
    if seed < 0:
        raise ValueError(f"seed must be >= 0, got {seed}")


@dataclass(frozen=True)
class _Start:
    """Which training episode, and where it started."""

    episode: int
    """0-based index of the episode in training."""
    start_x: float
    start_y: float


@dataclass(frozen=True)
class Episode(EpisodeCounts, _Start):
    """What one episode did: its index and start, the simulation's figures
    (:class:`rbfnav.sim.EpisodeCounts`), then the start disc; the columns of ``episodes.csv``,
    in this order (a dataclass puts its last base's fields first)."""

    start_radius: float
    """Radius of the start disc (gradual learning), inf for uniform starts."""

    def as_row(self) -> dict:
        return asdict(self)


class TDLearner:
    """The paper's learner: a PRBF value function trained by TD (eq. 6) while the robot steers greedily.

    ``TDLearner(world, config, seed).learn(200)`` runs 200 episodes; each
    starts at a random free point (or in the growing disc of gradual
    learning) and ends at the target or at the step cap.
    """

    def __init__(
        self,
        world: World,
        config: Config | None = None,
        seed: int | None = None,
        prbf: PRBF | None = None,
        *,
        preset: str | None = None,
    ):
        if preset is not None:
            if config is not None:
                raise ValueError("give a config or a preset, not both (config.replace after)")
            config = load_preset(preset)
        self.world = world
        self.config = validate(config or Config())
        check_seed(seed)
        self.seed = seed
        self.rng = np.random.default_rng(seed)
        fresh = PRBF.for_world(world, self.config, self.rng)
        if prbf is not None and prbf.weights.shape != fresh.weights.shape:
            raise ValueError("the weights do not fit this map and configuration")
        #: The value function: a fresh one, or ``prbf`` (whose weights then go on learning).
        self.prbf = fresh if prbf is None else prbf
        self.free = FreeSpace(world, self.config.robot_radius)
        self.free.check()  # fail early if the target cannot be reached
        self.starts = sampler(world, self.config, self.free)
        self.episodes_done = 0
        self.history: list[Episode] = []
        #: Where training has been, when starts are chosen for novelty (exploring starts).
        self.novelty = Novelty(world) if self.config.start_offers > 1 else None
        #: The robot, its value function and its memory in the compiled core.
        self.sim = Simulation(world, self.config, self.prbf, remember=True, validated=True)

    def episode(
        self, start: tuple[float, float] | None = None, *, learn: bool = True
    ) -> tuple[Episode, np.ndarray]:
        """Run the next episode (drawing its start unless given); returns its record and path."""
        k = self.episodes_done
        radius = self.starts.radius(k)
        if start is None:
            if learn and self.novelty is not None:
                offers = [self.starts(k, self.rng) for _ in range(self.config.start_offers)]
                start = offers[self.novelty.pick(offers)]
            else:
                start = self.starts(k, self.rng)
        heading = 2.0 * math.pi * self.rng.random()
        run = self.sim.episode(start, heading, self.rng, learn=learn)
        if learn:
            if self.novelty is not None:
                self.novelty.visit(run.path)
            self.sim.after_episode()
        counts = {f.name: getattr(run, f.name) for f in fields(EpisodeCounts)}
        record = Episode(
            episode=k,
            start_x=float(start[0]),
            start_y=float(start[1]),
            **counts,
            start_radius=radius,
        )
        if learn:
            self.episodes_done += 1
            self.history.append(record)
        return record, run.path.copy()

    def training_state(self) -> dict:
        """Everything beyond the weights that resuming needs: generator state, count, records, memory."""
        visited = [] if self.novelty is None else np.flatnonzero(self.novelty.visited).tolist()
        return {
            "seed": self.seed,
            "episodes_done": self.episodes_done,
            "rng_state": self.rng.bit_generator.state,
            "history": [r.as_row() for r in self.history],
            "memory": {**self.sim.memory_state(), "visited": visited},
        }

    @classmethod
    def resume(cls, world: World, config: Config, prbf: PRBF, state: dict) -> TDLearner:
        """A learner that continues exactly where :meth:`training_state` was taken."""
        learner = cls(world, config, seed=state["seed"], prbf=prbf)
        learner.rng.bit_generator.state = state["rng_state"]
        learner.episodes_done = int(state["episodes_done"])
        learner.history = [Episode(**row) for row in state["history"]]
        memory = state.get("memory")
        if memory is not None:
            learner.sim.load_memory_state(memory)
            if learner.novelty is not None:
                learner.novelty.visited.reshape(-1)[
                    np.asarray(memory["visited"], dtype=np.int64)
                ] = True
        if len(learner.history) != learner.episodes_done:
            raise ValueError("the episode records do not match the episode count")
        return learner

    def learn(
        self,
        episodes: int,
        *,
        progress_bar: bool = False,
        callback: Callable[[Episode, np.ndarray], bool | None] | None = None,
    ) -> list[Episode]:
        """Train for ``episodes`` more episodes; ``callback(record, path)`` returning False stops early."""
        records = []
        bar = progress(range(episodes), desc="training", unit="ep", disable=not progress_bar)
        wins = 0
        for _ in bar:
            record, path = self.episode()
            records.append(record)
            wins += record.success
            bar.set_postfix(success=f"{wins / len(records):.2f}", steps=record.steps, refresh=False)
            if callback is not None and callback(record, path) is False:
                break
        bar.close()
        return records
