"""The data the compiled core works on: named tuples of arrays and scalars, built by the Simulation.

Numba compiles each kernel for the *types* of these tuples, so every field
keeps one type (float64 scalars and arrays, int64 counts). Nothing here is
compiled; :mod:`rbfnav.sim` builds them once per simulation.
"""

from __future__ import annotations

import math
import mmap
from typing import NamedTuple

import numpy as np


def paged_zeros(shape: int | tuple[int, ...], dtype: type = np.float64) -> np.ndarray:
    """An array of zeros in memory of its own that the OS commits a 4 KiB page at a time, as
    it is first written: the sparse arrays of a lazy network.

    ``np.zeros`` gives lazily committed memory too, but numpy asks the kernel for 2 MiB huge
    pages on large arrays, so that one write commits 2 MiB (measured: a thousand writes
    scattered over 800 MB committed 760 MB; the same writes here, 4 MB).
    """
    shape = (shape,) if isinstance(shape, int) else tuple(shape)
    size = math.prod(shape)
    nbytes = size * np.dtype(dtype).itemsize
    if nbytes == 0:
        return np.zeros(shape, dtype=dtype)
    return np.frombuffer(mmap.mmap(-1, nbytes), dtype=dtype, count=size).reshape(shape)


#: Most obstacle cells a lazy network's obstacle memory lists (:attr:`Memory.cells`).
MAX_LISTED_CELLS = 16_000_000
#: Edges from each neuron of the planning graph (the king and knight moves of core/planning.py).
N_MOVES = 16


class Params(NamedTuple):
    """Scalar parameters of an episode, in the kernel's units (see :class:`rbfnav.config.Config`)."""

    speed: float
    robot_radius: float
    sensor_range: float
    reflex_steps: int
    learning_interval: int
    n_candidates: int
    max_steps: int
    reward: float
    eta: float
    gamma: float
    negative_reward: float
    stuck_check: int
    stuck_threshold: float
    stuck_escape_steps: int
    bypass_steps: int
    bypass_min_steps: int
    bypass_max_steps: int
    target_x: float
    target_y: float
    target_radius: float
    xmin: float
    ymin: float
    xmax: float
    ymax: float
    ring_margin: float
    ring_range: float
    """Range (metres) of the ring sensors' readings that go into the obstacle memory."""
    dyna_every: int
    """Learning steps between Dyna plans within an episode (read by the 'dyna' within part only)."""
    plan_inner: float
    """Dyna planning's second pass: the clearance (metres) its ways keep, 0 = no second pass
    (``plan_margin``: 'graded' gives robot_radius, 'cut' 0)."""
    stall_window: int
    """Learning steps of the stall rule (``Config.stall_window``; 0 = off)."""
    stall_block: int
    """1: a second stall window running blocks V's wanted move in the obstacle memory
    (``Config.stall_knowledge``: 'block'); 0: off."""
    greedy_planning: int
    """1: greedy rollouts too record the ring's readings and run Dyna planning
    (``Config.greedy_planning``: 'dyna'); 0: they only read V."""
    paper_score: int
    """What a candidate of the paper's greedy search scores (core/policy.py): SCORE_VALUE, or
    SCORE_REWARD (``Config.greedy_score``: 'reward')."""
    bypass_stops_learning: int
    """1: a bypass forgets the learning step before it, so that no update of equation (6)
    bridges the bypass (``Config.bypass_learning``: 'stop'); 0: the first learning step after
    it updates that step's neuron, with one gamma ('bridge')."""


class Variant(NamedTuple):
    """Which part runs at each seam of the core: the integer codes of :data:`rbfnav.sim.PART_CODES`.

    The Simulation resolves the configuration into these codes once
    (:mod:`rbfnav.config.variants`); each seam has one switch next to its parts.
    """

    step: int
    """The learning step (core/learning.py)."""
    sense: int
    """What the robot senses around it at a learning step (core/sensors.py)."""
    spread: int
    """How a value target moves the weights (core/value.py)."""
    contact: int
    """What the robot does when its forward sensor sees an obstacle (core/behaviours.py)."""
    within: int
    """What runs after each learning step inside an episode (core/planning.py)."""
    discount: int
    """How the bootstrapped value of a learning step is discounted (core/learning.py)."""


class PlanCache(NamedTuple):
    """What a Dyna plan keeps for the next (see :func:`rbfnav.core.planning.plan`), so that a
    plan tests only the edges near the obstacle cells new since the last one and searches
    again only the neurons whose shortest way those cells cut.

    Everything here follows from the obstacle memory and the network; a
    cache that does not stand for the memory any more is rebuilt, so it
    changes how long a plan takes, never what it gives.
    """

    cuts: np.ndarray
    """(grid neurons, 16) uint8: bit 1 set when an obstacle cell lies within
    ``robot_radius + ring_margin`` of the move m from neuron p, bit 2 when within ``plan_inner``."""
    planned: np.ndarray
    """The obstacle memory (cells) that ``cuts`` stands for."""
    init: np.ndarray
    """The sources' distances (the target disc 0, the neuron nearest the target its distance to
    the disc), inf elsewhere."""
    dist: np.ndarray
    """Shortest distances over the edges bit 1 leaves (the first pass), inf where unreached."""
    parent: np.ndarray
    """The neuron each first-pass distance came from (-1: a source or unreached)."""
    gparent: np.ndarray
    """The neuron each distance of the graded pass (``plan_margin: graded``) came from, for the
    neurons the first pass did not reach (-1: a neuron neither pass reached)."""
    final: np.ndarray
    """The distances the last plan gave (both passes)."""
    values: np.ndarray
    """The weights those distances give: reward gamma^(final / step length), 0 where inf."""
    work: np.ndarray
    """The distances of both passes as a search computes them; between searches, ``final``'s
    (a repaired search starts from them)."""
    mark: np.ndarray
    """Work array of flags, 0 between plans but for the neurons marked for the next repair (1)."""
    marked: np.ndarray
    """(grid neurons,) int64: the neurons marked for the next repair, ``nmarked[0]`` of them
    (so that a repair finds them without reading every neuron)."""
    nmarked: np.ndarray
    """(1,): how many ``marked`` holds."""
    valid: np.ndarray
    """(3,): [0] 1 when ``dist``, ``parent``, ``final`` and ``values`` stand for ``cuts`` (and a
    lazy network's set tiles), 2 when they stand for them but for tiles set since, to be
    repaired, 0 when a search must start from scratch; [1] the neurons the last search's first
    pass reached; [2] 1 while a greedy rollout's weights hold ``values`` of every neuron of the
    plan's graph (set by its plans, cleared as an episode starts), so that its next plan writes
    only the values that change."""
    synced: np.ndarray
    """(1,) of a lazy network's plans: the entries of ``Memory.cells`` that ``cuts`` stands for."""
    counts: np.ndarray
    """(grid neurons, 16, 2) uint16: how many of the planned cells set bit 1 and bit 2 of each
    move's ``cuts``, so that a cell the memory forgets uncuts exactly the moves it alone cut;
    kept for a memory that forgets (a drive's, whose ring clears what later rays find free:
    rbfnav.core.sensors.clear_ray), (0, 16, 2) otherwise."""


class Memory(NamedTuple):
    """What the robot remembers of its learning steps, for replay (a ring buffer).

    Row i of ``xy`` holds (x, y, psi) of a learning step and row i of ``free``
    what the ring sensors reported there (1 = the candidate's way was free);
    ``count[0]`` counts the steps ever recorded. ``work`` is the current
    step's sensor reading. A capacity of 0 records nothing.

    ``evidence`` is the obstacle memory for Dyna planning: a grid of cells
    ``ev_geom[2]`` metres wide from (``ev_geom[0]``, ``ev_geom[1]``), where a
    cell is 1 once a ring sensor's reading has put an obstacle point in it.
    An empty (0 x 0) grid records nothing. ``fresh[0]`` counts the cells
    that became 1 since the last Dyna plan. ``cells[:ncells[0]]`` lists the cells (flat
    indices) in the order they became 1, so that a lazy network's plans need not scan the grid;
    ``ncells[0]`` beyond the list's length says it overflowed.

    ``plan`` is what the last Dyna plan left for the next one to build on
    (:class:`PlanCache`). ``tiles`` is the value function's: (tiles down, tiles across) uint8
    of a lazy network, 1 where a tile's weights are set (``PRBF.tiles``, the same array), the
    graph Dyna plans on; (0, 0) for a network whose weights are all set. It is here, not in
    :class:`Net`, which every call of the value function passes.
    """

    xy: np.ndarray
    free: np.ndarray
    count: np.ndarray
    work: np.ndarray
    evidence: np.ndarray
    ev_geom: np.ndarray
    fresh: np.ndarray
    cells: np.ndarray
    ncells: np.ndarray
    plan: PlanCache
    tiles: np.ndarray


class Net(NamedTuple):
    """The PRBF network: grid neurons (row-major, x fastest, neuron ``j * gnx + i`` at
    ``(cx[i], cy[j])``) followed by the target neuron (index ``gnx * gny``, at (tx, ty))."""

    axes: np.ndarray
    """(gnx + gny,) the grid's columns' x, then its rows' y (one array: each array of a Net is
    passed and counted at every call of the value function)."""
    tx: float
    ty: float
    inv_two_sigma2: float
    gx0: float
    gy0: float
    ghx: float
    ghy: float
    gnx: int
    gny: int
    window: int
    """Half-width m, in grid cells, of the window of neurons summed around x."""
    qx: np.ndarray
    """exp(-j^2 hx^2 / (2 sigma^2)) for j = -m..m."""
    qy: np.ndarray
    """exp(-j^2 hy^2 / (2 sigma^2)) for j = -m..m."""
    target_ties: int
    """1: the target neuron is the nearest when it is as near as the nearest grid neuron."""
    tile: int
    """Side (neurons) of the tiles a lazy network's weights are set in (:attr:`Memory.tiles`)."""


class Geometry(NamedTuple):
    """Obstacles as segments and circles, with a uniform-grid index of which lie in which cell.

    Cell ``c`` holds segments ``seg_ids[seg_start[c]:seg_start[c + 1]]`` (and
    likewise circles): every primitive whose bounding box overlaps the cell.
    """

    segs: np.ndarray
    circles: np.ndarray
    seg_start: np.ndarray
    seg_ids: np.ndarray
    circ_start: np.ndarray
    circ_ids: np.ndarray
    x0: float
    y0: float
    cell: float
    nx: int
    ny: int


class Ring(NamedTuple):
    """Work arrays of the batched greedy search (:func:`rbfnav.core.policy.best_candidate`).

    The K candidates of one learning step lie within one step length of the robot, so their
    windows of neurons share one block of the grid, at most ``B`` neurons a side. Each free
    candidate's Gaussian factors are laid into the block, exact zeros outside its own window,
    and the block is summed once, across candidates. Where a block is too wide for its shared
    sum to pay (a fine grid), ``own`` is 1 and each column holds its candidate's own window
    (B = 2m + 1), summed window by window. Empty arrays (``ex.shape[0] == 0``): the search
    goes one candidate at a time (what the tests compare both with).
    """

    ex: np.ndarray
    """(B, K) the x factors of the block's columns, column v the v-th free candidate's."""
    ey: np.ndarray
    """(B, K) the y factors of the block's rows."""
    col: np.ndarray
    """(B, K) the block's column sums per candidate."""
    pos: np.ndarray
    """(2, K) the x and y of block column v's candidate."""
    lim: np.ndarray
    """(2, 3, K) int64: per axis, each candidate's nearest grid line and its window's first and
    last lines."""
    fac: np.ndarray
    """(4, K) the factor chains' work: each candidate's ratios up and down, and their powers."""
    chain: np.ndarray
    """(2, B, K) row j of each chain: each candidate's factor j lines above its nearest line,
    then j lines below (j up to the window's half-width m < B)."""
    sq: np.ndarray
    """(2, K) per axis, each candidate's squared distance to its nearest line."""
    ks: np.ndarray
    """(K,) int64: the candidate index of block column v."""
    v: np.ndarray
    """(K,) V at each candidate (indexed by candidate)."""
    acc: np.ndarray
    """(3, K) each candidate's numerator, sum of x factors and sum of y factors."""
    heading: np.ndarray
    """(K,) the heading of block column v's candidate."""
    count: np.ndarray
    """(1,) int64: the block's columns at the last search (the free candidates inside the world)."""
    own: np.ndarray
    """(1,) int64: 1 when each column of ``ex`` and ``ey`` holds its candidate's own window
    (B = 2m + 1, a grid too fine for a common block), summed candidate by candidate; 0 for a
    common block."""


def new_ring(block: int, n_candidates: int, window: int = 0) -> Ring:
    """The work arrays of a batched search over blocks of ``block`` neurons a side; with
    ``block`` 0, of one over each candidate's own window of half-width ``window`` (0: none, the
    search goes one candidate at a time)."""
    own = block == 0 and window > 0
    b = 2 * window + 1 if own else max(block, 0)
    k = n_candidates if b > 0 else 0
    return Ring(
        np.zeros((b, k)),
        np.zeros((b, k)),
        np.zeros((b, k)),
        np.zeros((2, k)),
        np.zeros((2, 3, k), dtype=np.int64),
        np.zeros((4, k)),
        np.zeros((2, b, k)),
        np.zeros((2, k)),
        np.zeros(k, dtype=np.int64),
        np.zeros(n_candidates),
        np.zeros((3, k)),
        np.zeros(k),
        np.zeros(1, dtype=np.int64),
        np.array([1 if own else 0], dtype=np.int64),
    )


class FullLoop(NamedTuple):
    """The Kit's mark of a configuration beyond the paper's parts (a sensed or lookahead step,
    ring sensors, the phi spread, Dyna planning): its loop is compiled with every part of every
    seam."""

    full: int


class PaperLoop(NamedTuple):
    """The Kit's mark of a configuration of the paper's parts only (the paper's learning step,
    no ring sensors, no planning; the reflex or either bypass, either discount): its loop is
    compiled without the other parts, in about half the time. A type, not a value: numba
    compiles one loop per Kit type and caches both (docs/performance.md)."""

    paper: int


class PointBody(NamedTuple):
    """The Kit's mark of the paper's robot: it takes the commanded heading at once and moves
    ``Params.speed`` a step (:mod:`rbfnav.core.drive` compiles to nothing for it)."""

    point: int


class DriveBody(NamedTuple):
    """A differential drive's limits (a robot profile's kinematics, docs/robots.md): the body
    turns and speeds up towards what its behaviours command, within these."""

    dt: float
    """Seconds per simulation step."""
    max_speed: float
    """m/s."""
    max_turn_rate: float
    """rad/s."""
    max_accel: float
    """m/s^2."""
    max_turn_accel: float
    """rad/s^2."""
    in_place: int
    """1: stand while the heading error exceeds ``in_place_above`` (turn on the spot)."""
    in_place_above: float
    """rad."""
    sigma: float
    """The forward sensor's Gaussian noise (m), at any range (times the profile's noise scale)."""
    sigma_fraction: float
    """... and as a fraction of the range: a reading's sigma is the larger of the two."""
    dropout: float
    """Chance that a reading is lost, read as ``sense_range``."""
    sense_range: float
    """The sensor's largest range (m)."""
    margin: float
    """Metres added to ``Params.sensor_range`` before a reading stops the body, so that a noisy
    or lost reading still stops it before contact (:func:`rbfnav.sim.stop_margin`)."""
    padding: float
    """Metres the forward sensor grows the body by (the profile's ``padding``); a move's end and
    the judge use the true body."""
    a1: float
    """The odometry motion model's alpha1 (rotation noise from rotation; Thrun et al. 5.4), times
    the square of the profile's noise scale, so that the scale multiplies the noise's sigma."""
    a2: float
    """alpha2: rotation noise from translation."""
    a3: float
    """alpha3: translation noise from translation."""
    a4: float
    """alpha4: translation noise from rotation."""
    localise: int
    """What the learner believes its pose to be: 0 the true pose, 1 dead reckoning from the
    commanded motion (odometry), 2 the truth plus a correlated bounded error (localised)."""
    sigma_xy: float
    """Localised: the error's standard deviation in x and in y (m)."""
    sigma_theta: float
    """Localised: the error's standard deviation in heading (rad)."""
    keep: float
    """Localised: the error's correlation from one step to the next, exp(-dt / correlation)."""
    error: np.ndarray
    """The believed pose's error (x, y, heading) at the learning step under way, for the
    sensors, which sit on the true body (rbfnav.core.drive.sensor_pose)."""


def drives(kit) -> bool:
    """Whether a Kit's numba type (at compile time) has a :class:`DriveBody`."""
    return kit.types[kit.fields.index("body")].instance_class is DriveBody


def full_loop(kit) -> bool:
    """Whether a Kit's numba type (at compile time, in an ``overload``) is marked
    :class:`FullLoop`: the seams beyond the paper's parts are compiled only then."""
    return kit.types[kit.fields.index("loop")].instance_class is FullLoop


class Kit(NamedTuple):
    """Everything a kernel of an episode reads or writes, but the episode state and the generator."""

    weights: np.ndarray
    """y_p, the PRBF's output weights (changed in place by learning)."""
    net: Net
    geo: Geometry
    prm: Params
    variant: Variant
    memory: Memory
    scratch: np.ndarray
    """(3, 2m + 1) work array of the value function, so that the hot loop allocates nothing."""
    near: np.ndarray
    """Work array of :func:`rbfnav.core.sensors.gather`."""
    open_ring: np.ndarray
    """(K,) ones: every candidate free, the paper's greedy search."""
    ring_now: np.ndarray
    """(1,) the margin the ring sensors grow the body by at this learning step: ``ring_margin``,
    or 0 while the stall rule has dropped it (see :func:`rbfnav.core.loop.stall_rule`)."""
    ring: Ring
    """The batched greedy search's work arrays (empty: one candidate at a time)."""
    loop: FullLoop | PaperLoop
    """Which loop is compiled for the configuration (:class:`PaperLoop`, :class:`FullLoop`)."""
    body: PointBody | DriveBody
    """The robot's drive: the paper's point robot, or a differential drive's limits."""


def new_memory(
    capacity: int,
    n_candidates: int,
    evidence: tuple[float, float, float, int, int] | None = None,
    grid_neurons: int = 0,
    tiles: np.ndarray | None = None,
    forgets: bool = False,
) -> Memory:
    """An empty :class:`Memory` for up to ``capacity`` learning steps (0 = record none) and,
    with ``evidence = (x0, y0, cell, nx, ny)``, an empty obstacle memory; the plan cache covers
    ``grid_neurons`` grid neurons (of a lazy network, whose ``tiles`` are given: arrays of zeros,
    whose pages the OS commits as the plans write them). ``forgets``: the plan cache counts
    the cells behind every cut (:attr:`PlanCache.counts`), for a memory that forgets cells."""
    x0, y0, cell, nx, ny = evidence if evidence is not None else (0.0, 0.0, 1.0, 0, 0)
    n = grid_neurons
    counts = np.zeros((n if forgets else 0, N_MOVES, 2), dtype=np.uint16)
    if tiles is not None and tiles.shape[0] > 0:
        return Memory(
            np.zeros((capacity, 3)),
            np.zeros((capacity, n_candidates), dtype=np.uint8),
            np.zeros(1, dtype=np.int64),
            np.ones(n_candidates, dtype=np.uint8),
            paged_zeros((ny, nx), np.uint8),
            np.array([x0, y0, cell], dtype=np.float64),
            np.zeros(1, dtype=np.int64),
            paged_zeros(min(nx * ny, MAX_LISTED_CELLS), np.int64),
            np.zeros(1, dtype=np.int64),
            PlanCache(
                paged_zeros((n, N_MOVES), np.uint8),
                paged_zeros((ny, nx), np.uint8),
                *(paged_zeros(n) for _ in range(2)),
                paged_zeros(n, np.int64),
                paged_zeros(n, np.int64),
                *(paged_zeros(n) for _ in range(3)),
                paged_zeros(n, np.uint8),
                paged_zeros(n, np.int64),
                np.zeros(1, dtype=np.int64),
                np.zeros(3, dtype=np.int64),
                np.zeros(1, dtype=np.int64),
                np.zeros((0, N_MOVES, 2), dtype=np.uint16),  # a lazy memory never forgets
            ),
            tiles,
        )
    return Memory(
        np.zeros((capacity, 3)),
        np.zeros((capacity, n_candidates), dtype=np.uint8),
        np.zeros(1, dtype=np.int64),
        np.ones(n_candidates, dtype=np.uint8),
        np.zeros((ny, nx), dtype=np.uint8),
        np.array([x0, y0, cell], dtype=np.float64),
        np.zeros(1, dtype=np.int64),
        np.zeros(0, dtype=np.int64),
        np.zeros(1, dtype=np.int64),
        PlanCache(
            np.zeros((n, N_MOVES), dtype=np.uint8),
            np.zeros((ny, nx), dtype=np.uint8),
            np.full(n, np.inf),
            np.full(n, np.inf),
            np.full(n, -1, dtype=np.int64),
            np.full(n, -1, dtype=np.int64),
            np.full(n, np.inf),
            np.zeros(n),
            np.full(n, np.inf),
            np.zeros(n, dtype=np.uint8),
            np.zeros(n, dtype=np.int64),
            np.zeros(1, dtype=np.int64),
            np.zeros(3, dtype=np.int64),
            np.zeros(1, dtype=np.int64),
            counts,
        ),
        np.zeros((0, 0), dtype=np.uint8) if tiles is None else tiles,
    )
