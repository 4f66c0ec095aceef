"""The Simulation: the one seam between Python and the compiled core (:mod:`rbfnav.core`).

A :class:`Simulation` is built once from a world, a configuration and
(optionally) a value function. It owns every argument of the kernels: the
parameters, the indexed obstacle geometry, the network, the robot's memory,
the work buffers and the state of the episode in progress, and it resolves
the options once into a variant (:mod:`rbfnav.config.variants`): which part runs at
each seam of the core, and which hooks run between episodes. The learner,
evaluation, the Gymnasium environment and the agent call it; none of them
imports the compiled core.

It also offers the few numeric helpers other modules need from the core:
V at many points (:func:`values`), distances to obstacles
(:func:`clearance`) and the obstacle index (:func:`obstacle_index`).
"""

from __future__ import annotations

import math
import weakref
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np

from .config import Config, robot_profile, validate, variants
from .core import behaviours, drive, learning, planning, sensors, value
from .core.drive import S_ETH, S_EX, S_EY
from .core.loop import (
    CAPPED,
    REACHED,
    S_LENGTH,
    S_PENALISED,
    S_PSI,
    S_SINCE,
    S_STEPS,
    S_X,
    S_Y,
    STATE_SIZE,
    UNSEEN,
    advance,
    new_state,
    run_episode,
)
from .core.policy import SCORE_REWARD, SCORE_VALUE, ring_block
from .core.structs import (
    DriveBody,
    FullLoop,
    Geometry,
    Kit,
    Memory,
    Net,
    PaperLoop,
    Params,
    PointBody,
    Variant,
    new_memory,
    new_ring,
)
from .errors import ConfigError, MapError
from .kernels import clearance as clearance
from .kernels import nearest_neuron as nearest_neuron
from .kernels import network
from .kernels import paged_zeros as paged_zeros
from .kernels import value_full as value_full
from .kernels import values as values
from .robot import step_cap

if TYPE_CHECKING:
    from .config.profiles import RobotProfile
    from .learning.prbf import PRBF
    from .maps.world import World

#: The core's code of each part, seam by seam (the names of :data:`rbfnav.config.variants.PARTS`).
PART_CODES: dict[str, dict[str, int]] = {
    "step": learning.PARTS,
    "sense": sensors.PARTS,
    "spread": value.PARTS,
    "contact": behaviours.PARTS,
    "within": planning.PARTS,
    "discount": learning.DISCOUNTS,
}
#: Largest obstacle index the project will allocate (cells).
MAX_INDEX_CELLS = 64_000_000


@dataclass(frozen=True)
class EpisodeCounts:
    """What one episode did, in figures: all of an :class:`EpisodeResult` but its path, and the
    middle of a training record (:class:`rbfnav.Episode`, the columns of ``episodes.csv``)."""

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


@dataclass(frozen=True)
class EpisodeResult(EpisodeCounts):
    """What one episode did, and its path."""

    path: np.ndarray
    """Position after every simulation step, the start first (a view of the simulation's buffer):
    the true one."""
    believed: np.ndarray | None = None
    """A drive's believed position after every simulation step (where V was read and learned;
    None for the point robot, whose belief is its true position)."""

    @property
    def decisions(self) -> int:
        """Headings chosen (the learning steps), as :class:`rbfnav.policy.evaluation.Driven` counts them."""
        return self.learning_steps


class Drive(NamedTuple):
    """What one decision interval of :meth:`Simulation.drive` did."""

    reached: bool
    """The robot reached the target disc."""
    capped: bool
    """The episode hit its step cap."""
    sensed_obstacle: bool
    """An obstacle was sensed on the way during the interval (the paper's negative reinforcement)."""
    sim_steps: int
    """Simulation steps of this interval."""


class Simulation:
    """The robot in ``world`` under ``config``, with ``prbf`` as its value function.

    ``remember`` gives the robot the memory its learning variant needs (the
    replay buffer, the obstacle memory of Dyna planning); greedy evaluation
    and the environment need none. Without ``prbf`` (an agent of the
    Gymnasium environment chooses every heading) the simulation stops
    whenever a decision is due and never reads a value function.
    ``validated=True`` says that the caller has validated ``config`` already (the learner, and
    :func:`warm_up`, whose configuration comes from a simulation), so that it is validated once.
    ``robot``: a robot profile in place of the one ``config.robot`` names (the robustness
    benchmark's scaled profiles).
    """

    def __init__(
        self,
        world: World,
        config: Config,
        prbf: PRBF | None = None,
        *,
        remember: bool = False,
        validated: bool = False,
        robot: RobotProfile | None = None,
    ):
        self.world = world
        self.config = c = config if validated else validate(config)
        #: The robot profile (:mod:`rbfnav.config.profiles`): ``robot``, else the config's
        #: (``Config.robot``); ``point`` is the paper's robot.
        self.robot = robot = robot if robot is not None else robot_profile(c)
        body = _body(robot, c.sensor_range)
        own = (body.max_speed * body.dt, robot.radius) if isinstance(body, DriveBody) else None
        if own is not None and own != (c.speed, c.robot_radius):  # a profile given as robot=
            c = self.config = c.replace(speed=own[0], robot_radius=own[1])
        self.prbf = prbf
        self.parts = variants.select(c)
        self.variant = Variant(
            **{seam: PART_CODES[seam][self.parts[seam]] for seam in variants.SEAMS}
        )
        self.prm = _params(world, c)
        _, reach = behaviours.follow_reach(self.prm)
        self.geo = _geometry(world, reach)
        evidence = None
        if remember and c.dyna != "off":
            xmin, ymin, xmax, ymax = world.bounds
            nx = math.ceil((xmax - xmin) / c.memory_cell)
            ny = math.ceil((ymax - ymin) / c.memory_cell)
            evidence = (xmin, ymin, c.memory_cell, nx, ny)
        capacity = c.replay_memory if remember and c.replay_sweeps else 0
        #: The learning steps remembered for replay and the obstacle memory of Dyna planning
        #: (both empty unless ``remember`` and those options are on).
        net = network(prbf) if prbf is not None else _placeholder_network(world)
        self.memory: Memory = new_memory(
            capacity,
            c.n_candidates,
            evidence,
            net.gnx * net.gny,
            None if prbf is None else prbf.tiles,
            forgets=isinstance(body, DriveBody),  # its ring clears what it finds free
        )
        weights = prbf.weights if prbf is not None else np.zeros(net.gnx * net.gny + 1)
        self.kit = Kit(
            weights,
            net,
            self.geo,
            self.prm,
            self.variant,
            self.memory,
            np.empty((3, 2 * net.window + 1)),
            sensors.gather_buffer(self.geo),
            np.ones(c.n_candidates, dtype=np.uint8),
            np.array([c.ring_margin]),
            new_ring(
                ring_block(net.window, net.ghx, net.ghy, c.speed * c.learning_interval),
                c.n_candidates,
                net.window,
            ),
            PaperLoop(1) if variants.paper_loop(c) else FullLoop(1),
            body,
        )
        #: The true position after every simulation step (and a drive's believed position in
        #: columns 2 and 3 of ``_track``: :attr:`believed_path`).
        self._track = np.zeros((self.prm.max_steps + 1, 4 if isinstance(body, DriveBody) else 2))
        self.path = self._track[:, :2]
        self.counters = np.zeros(4, dtype=np.int64)
        self._state: np.ndarray | None = None
        self._entries: dict[Any, tuple[Kit, Any]] = {}  # compiled entry points (_compiled)

    # --- whole episodes -------------------------------------------------------------
    def episode(
        self,
        start: tuple[float, float],
        heading: float,
        rng: np.random.Generator,
        *,
        learn: bool,
        max_length: float = math.inf,
    ) -> EpisodeResult:
        """One episode from ``start`` with initial ``heading``; the weights learn when ``learn``.

        The episode ends unsuccessful at the step cap, or once its path is longer than
        ``max_length`` metres (an evaluation that only needs to know a path is too long).
        """
        self._need_value("episode")
        st = np.empty(STATE_SIZE)
        k, path, counters = self.kit, self._track, self.counters
        x, y = float(start[0]), float(start[1])
        m = float(max_length)
        self.memory.plan.valid[2] = 0  # the weights may have changed since the last plan
        outcome = self._compiled(
            run_episode, x, y, float(heading), k, bool(learn), rng, path, counters, m, st
        )
        _built(_loop_key(k))
        while outcome == UNSEEN:  # at the pose the learner believes (rbfnav.core.drive)
            self.set_weights_around(float(st[S_X] + st[S_EX]), float(st[S_Y] + st[S_EY]))
            outcome = self._compiled(advance, st, counters, k, bool(learn), rng, path, False)
        if self._lazy:
            self.listed_cells()  # refuses a list that overflowed
        n = self.counters
        steps = int(st[S_STEPS])
        return EpisodeResult(
            steps,
            float(st[S_LENGTH]),
            outcome == REACHED,
            int(n[0]),
            int(n[1]),
            int(n[2]),
            int(n[3]),
            self.path[: steps + 1],
            self._track[: steps + 1, 2:] if self._track.shape[1] > 2 else None,
        )

    def _compiled(self, dispatcher: Any, *args: Any) -> int:
        """``dispatcher(*args)`` (:func:`~rbfnav.core.loop.run_episode` or
        :func:`~rbfnav.core.loop.advance`, whose fourth or third argument is this Kit): through
        numba's dispatcher the first time for this Kit, which compiles or loads it, then straight
        through the compiled entry point of the signature it matched (:func:`entry_point`).
        The dispatcher types every argument at every call, the Kit's dozens of arrays among
        them: about 50 us, as long as a short episode's simulation (an evaluation's rollout that
        starts beside the target); the entry point runs the same machine code."""
        entry = self._entries.get(dispatcher)
        if entry is not None and entry[0] is self.kit:
            return entry[1](*args)
        outcome = dispatcher(*args)
        self._entries[dispatcher] = (self.kit, entry_point(dispatcher, self.kit) or dispatcher)
        return outcome

    @property
    def _lazy(self) -> bool:
        """Whether the value function is a lazy PRBF (the tiles its memory plans on)."""
        return self.memory.tiles.shape[0] > 0

    def listed_cells(self) -> np.ndarray:
        """A lazy network's obstacle cells (flat indices), in the order they came, without
        reading the grid; :class:`ConfigError` when they outgrew the list."""
        m = self.memory
        n = int(m.ncells[0])
        if n > m.cells.shape[0]:
            raise _too_many_cells(n, m.cells.shape[0])
        return m.cells[:n]

    def set_weights_around(self, x: float, y: float) -> None:
        """Set a lazy network's weights around (x, y): the tiles that a learning step within
        a tile's side of there reads (and bring Dyna's plan cache up to them)."""
        prbf = self.prbf
        if prbf is None:
            return
        reach = float(value.value_reach(self.kit.net, self.prm.speed * self.prm.learning_interval))
        side = prbf.tile * max(prbf.grid[2], prbf.grid[3])
        tiles = prbf.materialise(x, y, reach + side)
        if len(tiles):
            planning.add_tiles(self.kit.net, self.prm, self.memory, tiles)

    def after_episode(self) -> None:
        """The between-episode hooks of the variant, in order (replay, then Dyna planning)."""
        for hook in self.parts["between"]:
            if hook == "replay":
                self.replay(self.config.replay_sweeps)
            elif hook == "plan":
                self.plan()

    def replay(self, sweeps: int) -> None:
        """``sweeps`` passes of lookahead backups over the remembered learning steps."""
        self._need_value("replay")
        planning.replay(self.kit, sweeps)

    def plan(self) -> int:
        """Dyna planning over the obstacle memory; returns the neurons the target reached."""
        self._need_value("plan")
        k = self.kit
        return int(planning.plan(k.weights, k.net, k.prm, k.memory))

    def set_obstacle_memory(self, evidence: np.ndarray) -> tuple[np.ndarray, ...]:
        """Make ``evidence`` the obstacle memory (no cell counted fresh) and bring Dyna's plan
        cache up to it; returns a snapshot for :meth:`restore_obstacle_memory`."""
        m = self.memory
        if self._lazy:
            cells = obstacle_cells(evidence)
            self._renew_memory(cells)
            return (cells,)
        m.evidence[:] = evidence
        m.fresh[0] = 0
        if self.prbf is not None:
            planning.search(self.kit.net, self.prm, m)
        return (m.evidence.copy(), *(a.copy() for a in m.plan))

    def restore_obstacle_memory(self, snapshot: tuple[np.ndarray, ...]) -> None:
        """Put back the obstacle memory (and its plan cache) of a :meth:`set_obstacle_memory`
        (of a lazy network: a new memory of the snapshot's cells, whose plan searches anew)."""
        if self._lazy:
            self._renew_memory(snapshot[0])
            return
        m = self.memory
        for array, saved in zip((m.evidence, *m.plan), snapshot, strict=True):
            array[:] = saved
        m.fresh[0] = 0

    def _renew_memory(self, cells: np.ndarray) -> None:
        """A new obstacle memory (of a lazy network) holding ``cells`` (flat indices), none of
        them fresh, with an empty plan cache (the remembered steps stay); the old one's pages
        go back to the OS."""
        old = self.memory
        g = old.ev_geom
        ny, nx = old.evidence.shape
        geom = (float(g[0]), float(g[1]), float(g[2]), nx, ny)
        m = new_memory(0, old.work.shape[0], geom, old.plan.init.shape[0], old.tiles)
        m = m._replace(xy=old.xy, free=old.free, count=old.count)
        m.evidence.reshape(-1)[cells] = 1
        if len(cells) > m.cells.shape[0]:
            raise _too_many_cells(len(cells), m.cells.shape[0])
        m.cells[: len(cells)] = cells
        m.ncells[0] = len(cells)
        self.memory = m
        self.kit = self.kit._replace(memory=m)

    # --- one decision at a time (the Gymnasium environment) ---------------------------
    def begin(self, start: tuple[float, float], heading: float) -> None:
        """Start an episode at ``start`` that an outside agent steers (see :meth:`drive`)."""
        self._state = new_state(float(start[0]), float(start[1]), float(heading), self.prm)
        self.counters[:] = 0
        self.memory.plan.valid[2] = 0  # the weights may have changed since the last plan
        self._track[0, :] = start[0]
        self._track[0, 1::2] = start[1]  # and a drive's belief, which starts at the truth

    def drive(self, heading: float, rng: np.random.Generator) -> Drive:
        """Take ``heading`` as this decision and run until the next one is due, the target or the cap.

        The obstacle behaviour runs inside, as in training; nothing learns.
        """
        st = self._state
        if st is None:
            raise RuntimeError("begin() an episode before drive()")
        st[S_PSI] = heading - st[S_ETH]  # chosen at the believed pose (0 for the point robot)
        st[S_SINCE] = 0  # the agent's choice is this learning step
        st[S_PENALISED] = 0.0
        before = int(st[S_STEPS])
        outcome = self._compiled(
            advance, st, self.counters, self.kit, False, rng, self._track, True
        )
        return Drive(
            outcome == REACHED, outcome == CAPPED, bool(st[S_PENALISED]), int(st[S_STEPS]) - before
        )

    @property
    def position(self) -> tuple[float, float]:
        """Where the robot believes it is, (x, y), in the episode begun by :meth:`begin`: its
        true position unless a drive's pose estimate errs (:attr:`true_position`)."""
        st = self._require_state()
        return float(st[S_X] + st[S_EX]), float(st[S_Y] + st[S_EY])

    @property
    def true_position(self) -> tuple[float, float]:
        """The robot's true (x, y) in the episode begun by :meth:`begin`."""
        st = self._require_state()
        return float(st[S_X]), float(st[S_Y])

    @property
    def steps(self) -> int:
        """Simulation steps of the episode begun by :meth:`begin`."""
        return int(self._require_state()[S_STEPS])

    @property
    def path_length(self) -> float:
        """Metres travelled in the episode begun by :meth:`begin`."""
        return float(self._require_state()[S_LENGTH])

    def _require_state(self) -> np.ndarray:
        if self._state is None:
            raise RuntimeError("no episode begun")
        return self._state

    def ranges(
        self, x: float, y: float, n: int, reach: float, radius: float, psi: float = 0.0
    ) -> np.ndarray:
        """A ring of ``n`` range readings at (x, y), sensor k at heading psi + 2 pi k / n: how far
        a disc of ``radius`` can move that way, capped at ``reach`` (the sensors of the map-free
        planners, :mod:`rbfnav.planners.tangentbug` and :mod:`rbfnav.planners.replanner`)."""
        out = np.empty(n)
        sensors.ranges(
            float(x),
            float(y),
            float(psi),
            float(reach),
            float(radius),
            self.geo,
            self.kit.near,
            out,
        )
        return out

    # --- the policy ---------------------------------------------------------------
    def heading_at(self, x: float, y: float, psi: float = 0.0) -> float:
        """The greedy policy's heading at (x, y), with the variant's sensors (nothing learns)."""
        self._need_value("heading_at")
        g, k, rng = self.prm.gamma, self.kit, np.random.default_rng(0)  # a drive's ring: noisy
        return float(learning.learning_step(x, y, psi, False, -1, 0.0, g, k, rng)[0])

    def learning_steps_at(self, xs: np.ndarray, ys: np.ndarray) -> float:
        """A learning step at each point, each updating the last one's neuron (``rbfnav bench``)."""
        self._need_value("learning_steps_at")
        return float(
            learning.learning_steps_at(
                np.ascontiguousarray(xs, dtype=np.float64),
                np.ascontiguousarray(ys, dtype=np.float64),
                self.kit,
                np.random.default_rng(0),
            )
        )

    def _need_value(self, what: str) -> None:
        if self.prbf is None:
            raise RuntimeError(f"{what}() needs a value function: build the Simulation with a PRBF")

    # --- the memory, for checkpoints -------------------------------------------------
    def memory_state(self) -> dict:
        """The robot's memory as plain data (JSON safe): obstacle cells and remembered steps."""
        m = self.memory
        kept = min(int(m.count[0]), m.xy.shape[0])  # replayable steps held (a ring buffer)
        if self._lazy and m.ncells[0] <= m.cells.shape[0]:  # its list: reading the grid commits it
            cells = np.sort(m.cells[: m.ncells[0]])
        else:
            cells = np.flatnonzero(m.evidence)
        return {
            "evidence": cells.tolist(),
            "count": int(m.count[0]),
            "xy": m.xy[:kept].tolist(),
            "free": m.free[:kept].tolist(),
        }

    def load_memory_state(self, state: dict) -> None:
        """Restore what :meth:`memory_state` returned; ValueError when it does not fit."""
        m = self.memory
        cells = np.asarray(state["evidence"], dtype=np.int64)
        if self._lazy:  # a new memory of these cells (and those it held), its grid never read
            known = m.cells[: min(int(m.ncells[0]), m.cells.shape[0])]
            self._renew_memory(np.unique(np.concatenate([known, cells])))
            m = self.memory
        else:
            m.evidence.reshape(-1)[cells] = 1
        n = len(state["xy"])
        if n > m.xy.shape[0]:
            raise ValueError("the remembered steps do not fit this configuration")
        if n:
            m.xy[:n] = np.asarray(state["xy"], dtype=np.float64)
            m.free[:n] = np.asarray(state["free"], dtype=np.uint8)
        m.count[0] = int(state["count"])


#: Standard deviations of the forward sensor's noise that the stop margin covers (one reading in
#: about 740 reads more than 3 sigma long, and the next step reads again).
STOP_SIGMAS = 3.0


def stop_margin(robot: RobotProfile, sensor_range: float) -> float:
    """Metres a drive's body stops early, so that its noisy forward sensor still stops it before
    contact: ``STOP_SIGMAS`` of the noise at the stopping distance and of a full step's
    translation noise (a step that goes further than commanded), and one step more where readings
    drop out (a lost reading lets the body go on one step, and the next reads again)."""
    s, n = robot.sensing, robot.noise
    step = robot.kinematics.max_speed * robot.kinematics.dt
    a3, a4 = robot.motion_noise.alphas[2:]
    rot = robot.kinematics.max_turn_rate * robot.kinematics.dt
    sigma = n * max(s.sigma, s.sigma_fraction * sensor_range)
    slip = n * math.sqrt(a3 * step * step + a4 * rot * rot)
    return STOP_SIGMAS * (sigma + slip) + (step if s.dropout * n > 0.0 else 0.0)


def _body(robot: RobotProfile | None, sensor_range: float) -> PointBody | DriveBody:
    """The Kit's body for a robot profile: the paper's point robot, or a drive's limits and its
    forward sensor's noise (scaled by the profile's ``noise``)."""
    if robot is None or robot.is_point:
        return PointBody(1)
    k, s, loc, n = robot.kinematics, robot.sensing, robot.localisation, robot.noise
    return DriveBody(
        k.dt,
        k.max_speed,
        k.max_turn_rate,
        k.max_accel,
        k.max_turn_accel,
        int(k.turning == "in-place"),
        k.turn_in_place_above,
        n * s.sigma,
        n * s.sigma_fraction,
        min(n * s.dropout, 1.0),
        s.range,
        stop_margin(robot, sensor_range),
        robot.padding,
        *(n * n * a for a in robot.motion_noise.alphas),
        drive.LOCALISATION_CODES[loc.mode],
        n * loc.sigma_xy,
        n * loc.sigma_theta,
        math.exp(-k.dt / loc.correlation),
        np.zeros(3),
    )


#: The cold compile of each loop, seconds on an idle 2-core machine (warm_up's part of
#: ``python benchmarks/compile_profile.py``, docs/performance.md).
COMPILE_SECONDS = {"PaperLoop": 28, "FullLoop": 90}


def compile_notice(sim: Simulation) -> str:
    """What a first run says while it builds the compiled loop ``sim`` runs, with its time."""
    loop = type(sim.kit.loop).__name__
    which = "the paper's parts" if loop == "PaperLoop" else "every part"
    return (
        f"rbfnav: building the compiled core ({which}): once per installation (per numba "
        f"cache), about "
        f"{COMPILE_SECONDS[loop]} s on an idle 2-core machine, twice that on a busy one"
    )


_MARKED: set[str] = set()


def entry_point(dispatcher: Any, kit: Kit) -> Any:
    """The compiled entry point of ``dispatcher``'s one signature whose Kit has ``kit``'s marks
    (its loop and body classes), or None when it has none or several. Called after the
    dispatcher has run with ``kit``, so a signature of its type exists; every Kit a Simulation
    builds with the same marks has the same numba type (its arrays' dtypes, dimensions and
    layouts are fixed), so one signature with those marks is kit's, and a Kit of another type
    (several signatures) keeps the dispatcher."""
    marks = (type(kit.loop), type(kit.body))
    found = []
    for sig in dispatcher.overloads:
        for t in sig:
            fields = getattr(t, "fields", ())
            if "loop" in fields and "body" in fields:
                own = tuple(t.types[fields.index(f)].instance_class for f in ("loop", "body"))
                if own == marks:
                    found.append(sig)
    return dispatcher.overloads[found[0]].entry_point if len(found) == 1 else None


def _loop_key(kit: Kit) -> str:
    """The name of the compiled loop a Kit runs: its loop and body marks' (one compile each)."""
    return f"{type(kit.loop).__name__}-{type(kit.body).__name__}"


def _built(loop: str) -> None:
    """After an episode of the loop named ``loop``: its kernels are in the cache (where numba
    can cache), once a process."""
    if loop not in _MARKED:
        from . import core

        core.mark_built(loop)
        _MARKED.add(loop)


def core_is_cached(sim: Simulation) -> bool:
    """Whether the compiled loop ``sim`` runs is in numba's cache already (else the first episode
    compiles it): one loop for the configurations of the paper's parts, one for the others."""
    from . import core

    return core.is_cached(_loop_key(sim.kit))


def warm_up(sim: Simulation) -> None:
    """Compile (or load from the cache) every kernel a training episode of ``sim`` runs, so that a
    progress bar's clock starts after it, on a two-step copy: ``sim`` (its weights and memory), and
    the learner and generator that drive it, are left untouched."""
    sim._need_value("warm_up")
    short = replace(sim.config, max_steps=2)  # still valid: max_steps >= 1 is its only check
    scratch = Simulation(sim.world, short, sim.prbf.copy(), remember=True, validated=True)
    scratch.episode(sim.world.target, 0.0, np.random.default_rng(0), learn=True)
    scratch.after_episode()


# --- the pieces the simulation is built from ---------------------------------------------


def _params(world: World, config: Config) -> Params:
    """The kernel's parameter tuple for ``config`` in ``world``."""
    c = config
    xmin, ymin, xmax, ymax = world.bounds
    return Params(
        speed=c.speed,
        robot_radius=c.robot_radius,
        sensor_range=c.sensor_range,
        reflex_steps=c.reflex_steps,
        learning_interval=c.learning_interval,
        n_candidates=c.n_candidates,
        max_steps=step_cap(world, c),
        reward=c.reward,
        eta=c.eta,
        gamma=c.gamma,
        negative_reward=c.negative_reward,
        stuck_check=c.stuck_check,
        stuck_threshold=c.stuck_threshold,
        stuck_escape_steps=c.stuck_escape_steps,
        bypass_steps=c.bypass_steps,
        bypass_min_steps=c.bypass_min_steps,
        bypass_max_steps=c.bypass_max_steps,
        target_x=world.target[0],
        target_y=world.target[1],
        target_radius=world.target_radius,
        xmin=xmin,
        ymin=ymin,
        xmax=xmax,
        ymax=ymax,
        ring_margin=c.ring_margin,
        ring_range=c.ring_range,
        dyna_every=c.dyna_every,
        plan_inner=c.robot_radius if c.plan_margin == "graded" else 0.0,
        stall_window=c.stall_window,
        stall_block=int(c.stall_knowledge == "block"),
        greedy_planning=int(c.greedy_planning == "dyna"),
        paper_score=SCORE_REWARD if c.greedy_score == "reward" else SCORE_VALUE,
        bypass_stops_learning=int(c.bypass_learning == "stop"),
    )


def _placeholder_network(world: World) -> Net:
    """A 2 x 2 network for a simulation without a value function: typed, never read."""
    xmin, ymin, xmax, ymax = world.bounds
    tx, ty = world.target
    q = np.ones(3)
    axes = np.array([xmin, xmax, ymin, ymax])
    return Net(axes, tx, ty, 1.0, xmin, ymin, xmax - xmin, ymax - ymin, 2, 2, 1, q, q, 0, 1)


#: The obstacle memories made by :func:`obstacle_grid`, by id: (a weak reference, their cells).
_GRID_CELLS: dict[int, tuple[weakref.ref, np.ndarray]] = {}


def obstacle_grid(shape: tuple[int, int], cells: np.ndarray) -> np.ndarray:
    """An obstacle memory of ``shape`` whose ``cells`` (flat indices) are 1, in memory the OS
    commits only where they are; :func:`obstacle_cells` then gives its cells without reading
    it (reading a page commits it too: a 1 km world's memory is 400 MB of cells, almost all 0).
    The grid is to be read, not changed."""
    grid = paged_zeros(shape, np.uint8)
    cells = np.unique(np.asarray(cells, dtype=np.int64))
    grid.reshape(-1)[cells] = 1
    key = id(grid)
    _GRID_CELLS[key] = (weakref.ref(grid, lambda _: _GRID_CELLS.pop(key, None)), cells)
    return grid


def _too_many_cells(n: int, listed: int) -> ConfigError:
    """The error of a lazy network's obstacle memory that holds more cells than it lists."""
    return ConfigError(
        f"the obstacle memory holds {n} cells, more than a lazy network lists ({listed}); "
        "choose a coarser memory_cell",
        field="memory_cell",
    )


def obstacle_cells(evidence: np.ndarray) -> np.ndarray:
    """The flat indices of the non-zero cells of an obstacle memory, ascending: what
    ``np.flatnonzero`` gives; of a grid of :func:`obstacle_grid`, without reading it; of
    another, read 8 cells at a time (a 4e8-cell memory in 0.1 s instead of 1 s)."""
    known = _GRID_CELLS.get(id(evidence))
    if known is not None and known[0]() is evidence:
        return known[1].copy()
    flat = np.ascontiguousarray(evidence).reshape(-1)
    whole = flat.size // 8 * 8
    words = np.flatnonzero(flat[:whole].view(np.uint64))
    cells = (words[:, None] * 8 + np.arange(8)).ravel()
    return np.concatenate([cells[flat[cells] != 0], whole + np.flatnonzero(flat[whole:])])


def cast(world: World, x: float, y: float, ux: float, uy: float, radius: float) -> float:
    """How far a disc of ``radius`` at (x, y) can move along unit (ux, uy) before touching an
    obstacle or a wall (exact; inf when nothing is in the way)."""
    return float(sensors.cast_disc(x, y, ux, uy, radius, world.segments, world.circles))


def _geometry(world: World, reach: float) -> Geometry:
    """The world's obstacles indexed in cells as large as the farthest reading needed (cached)."""
    cache = world.__dict__.setdefault("_obstacle_index", {})
    if reach not in cache:
        cache[reach] = obstacle_index(world.segments, world.circles, world.bounds, reach)
    return cache[reach]


def obstacle_index(segs: np.ndarray, circles: np.ndarray, bounds, cell: float) -> Geometry:
    """Bucket every segment and circle into the cells of a uniform grid its bounding box overlaps."""
    xmin, ymin, xmax, ymax = bounds
    nx = max(1, math.ceil((xmax - xmin) / cell))
    ny = max(1, math.ceil((ymax - ymin) / cell))
    if nx * ny > MAX_INDEX_CELLS:
        raise MapError(f"the obstacle index would need {nx * ny} cells")

    def buckets(lo_x, lo_y, hi_x, hi_y):
        i0 = np.clip(np.floor((lo_x - xmin) / cell).astype(np.int64), 0, nx - 1)
        i1 = np.clip(np.floor((hi_x - xmin) / cell).astype(np.int64), 0, nx - 1)
        j0 = np.clip(np.floor((lo_y - ymin) / cell).astype(np.int64), 0, ny - 1)
        j1 = np.clip(np.floor((hi_y - ymin) / cell).astype(np.int64), 0, ny - 1)
        cells, ids = [], []
        for k in range(len(i0)):
            jj, ii = np.mgrid[j0[k] : j1[k] + 1, i0[k] : i1[k] + 1]
            cells.append((jj * nx + ii).ravel())
            ids.append(np.full(cells[-1].size, k, dtype=np.int64))
        cells = np.concatenate(cells) if cells else np.zeros(0, np.int64)
        ids = np.concatenate(ids) if ids else np.zeros(0, np.int64)
        order = np.argsort(cells, kind="stable")
        start = np.zeros(nx * ny + 1, dtype=np.int64)
        np.cumsum(np.bincount(cells, minlength=nx * ny), out=start[1:])
        return start, np.ascontiguousarray(ids[order])

    s_lo_x, s_hi_x = np.minimum(segs[:, 0], segs[:, 2]), np.maximum(segs[:, 0], segs[:, 2])
    s_lo_y, s_hi_y = np.minimum(segs[:, 1], segs[:, 3]), np.maximum(segs[:, 1], segs[:, 3])
    seg_start, seg_ids = buckets(s_lo_x, s_lo_y, s_hi_x, s_hi_y)
    cx, cy, r = circles[:, 0], circles[:, 1], circles[:, 2]
    circ_start, circ_ids = buckets(cx - r, cy - r, cx + r, cy + r)
    return Geometry(
        segs,
        circles,
        seg_start,
        seg_ids,
        circ_start,
        circ_ids,
        float(xmin),
        float(ymin),
        float(cell),
        int(nx),
        int(ny),
    )


__all__ = ["Drive", "EpisodeCounts", "EpisodeResult", "Simulation"]
