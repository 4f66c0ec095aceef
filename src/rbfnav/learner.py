"""TD learning over episodes (section 3), with the paper's improvements (section 4) as options.

One learner owns one ``numpy.random.Generator``: it draws the initial
weights (for init='random'), every start point and initial heading, and every
random choice of the robot inside an episode. The same seed therefore gives
the same weights and records, bit for bit.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import asdict, dataclass

import numpy as np
from tqdm.auto import tqdm

from . import kernels, robot
from .config import Config, validate
from .prbf import PRBF
from .starts import FreeSpace, Novelty, sampler
from .world import World


@dataclass(frozen=True)
class Episode:
    """What one episode did."""

    episode: int
    """0-based index of the episode in training."""
    start_x: float
    start_y: float
    steps: int
    """Simulation steps t_s taken."""
    path_length: float
    """Metres travelled."""
    success: bool
    """True when the robot reached the target disc within the step cap."""
    learning_steps: int
    reflexes: int
    bypasses: int
    escapes: int
    """Stuck checks that fired (section 4.1)."""
    start_radius: float
    """Radius of the start disc (gradual learning), inf for uniform starts."""

    def as_row(self) -> dict:
        return asdict(self)


def simulate(
    world: World,
    prbf: PRBF,
    config: Config,
    start: tuple[float, float],
    heading: float,
    rng: np.random.Generator,
    *,
    learn: bool,
    path: np.ndarray | None = None,
    memory: kernels.Memory | None = None,
) -> tuple[int, float, bool, np.ndarray, np.ndarray]:
    """Run one episode in the compiled kernel; returns steps, length, success, counters and the path.

    ``memory`` receives the learning steps for replay (see :func:`rbfnav.kernels.new_memory`).
    """
    cap = robot.step_cap(world, config)
    if path is None or path.shape[0] < cap + 1:
        path = np.empty((cap + 1, 2))
    if memory is None:
        memory = kernels.new_memory(0, config.n_candidates)
    steps, length, success, counters = kernels.run_episode(
        float(start[0]), float(start[1]), float(heading), prbf.weights, prbf.net,
        robot.geometry(world, config), robot.params(world, config), learn, rng, path, memory,
    )  # fmt: skip
    return int(steps), float(length), bool(success), counters, path[: steps + 1]


class TDLearner:
    """The paper's learner: a PRBF value function trained by TD (eq. 6) while the robot steers greedily.

    ``TDLearner(world, config, seed).learn(200)`` runs 200 episodes; each
    starts at a random free point (or in the growing disc of gradual
    learning) and ends at the target or at the step cap.
    """

    def __init__(self, world: World, config: Config | None = None, seed: int | None = None):
        self.world = world
        self.config = validate(config or Config())
        self.seed = seed
        self.rng = np.random.default_rng(seed)
        self.prbf = PRBF.for_world(world, self.config, self.rng)
        self.free = FreeSpace(world, self.config.robot_radius)
        self.free.mask  # noqa: B018 - fail early if the target cannot be reached
        self.starts = sampler(world, self.config, self.free)
        self.episodes_done = 0
        self.history: list[Episode] = []
        self._path = np.empty((robot.step_cap(world, self.config) + 1, 2))
        c = self.config
        self._prm = robot.params(world, c)  # the kernel's parameters, for replay and planning
        #: Where training has been, when starts are chosen for novelty (exploring starts).
        self.novelty = Novelty(world) if c.start_offers > 1 else None
        evidence = None
        if c.dyna != "off":
            xmin, ymin, xmax, ymax = world.bounds
            nx = math.ceil((xmax - xmin) / c.memory_cell)
            ny = math.ceil((ymax - ymin) / c.memory_cell)
            evidence = (xmin, ymin, c.memory_cell, nx, ny)
        #: The learning steps remembered for replay and the obstacle memory of Dyna planning
        #: (both empty unless those options are on).
        self.memory = kernels.new_memory(
            c.replay_memory if c.replay_sweeps else 0, c.n_candidates, evidence
        )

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
        steps, length, success, c, path = simulate(
            self.world, self.prbf, self.config, start, heading, self.rng,
            learn=learn, path=self._path, memory=self.memory,
        )  # fmt: skip
        if learn and self.novelty is not None:
            self.novelty.visit(path)
        if learn and self.config.replay_sweeps:
            kernels.replay(
                self.prbf.weights, self.prbf.net, self._prm, self.memory, self.config.replay_sweeps,
            )  # fmt: skip
        if learn and self.config.dyna != "off":
            kernels.plan(self.prbf.weights, self.prbf.net, self._prm, self.memory)
        record = Episode(
            k, float(start[0]), float(start[1]), steps, length, success,
            int(c[0]), int(c[1]), int(c[2]), int(c[3]), radius,
        )  # fmt: skip
        if learn:
            self.episodes_done += 1
            self.history.append(record)
        return record, path.copy()

    def training_state(self) -> dict:
        """Everything beyond the weights that resuming needs: generator state, count, records, memory."""
        m = self.memory
        kept = min(int(m.count[0]), m.xy.shape[0])  # replayable steps held (a ring buffer)
        return {
            "seed": self.seed,
            "episodes_done": self.episodes_done,
            "rng_state": self.rng.bit_generator.state,
            "history": [r.as_row() for r in self.history],
            "memory": {
                "evidence": np.flatnonzero(m.evidence).tolist(),
                "count": int(m.count[0]),
                "xy": m.xy[:kept].tolist(),
                "free": m.free[:kept].tolist(),
                "visited": [] if self.novelty is None else np.flatnonzero(self.novelty.visited).tolist(),
            },
        }

    @classmethod
    def resume(cls, world: World, config: Config, prbf: PRBF, state: dict) -> TDLearner:
        """A learner that continues exactly where :meth:`training_state` was taken."""
        learner = cls(world, config, seed=state["seed"])
        if prbf.weights.shape != learner.prbf.weights.shape:
            raise ValueError("the weights do not fit this map and configuration")
        learner.prbf = prbf
        learner.rng.bit_generator.state = state["rng_state"]
        learner.episodes_done = int(state["episodes_done"])
        learner.history = [Episode(**row) for row in state["history"]]
        memory = state.get("memory")
        if memory is not None:
            m = learner.memory
            m.evidence.reshape(-1)[np.asarray(memory["evidence"], dtype=np.int64)] = 1
            n = len(memory["xy"])
            if n > m.xy.shape[0]:
                raise ValueError("the remembered steps do not fit this configuration")
            if n:
                m.xy[:n] = np.asarray(memory["xy"], dtype=np.float64)
                m.free[:n] = np.asarray(memory["free"], dtype=np.uint8)
            m.count[0] = int(memory["count"])
            if learner.novelty is not None:
                learner.novelty.visited.reshape(-1)[np.asarray(memory["visited"], dtype=np.int64)] = True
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
        bar = tqdm(range(episodes), desc="training", unit="ep", disable=not progress_bar)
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
