"""The body's drive: how the robot follows the heading its behaviours command (docs/robots.md).

The paper's robot (a Kit whose ``body`` is :class:`~.structs.PointBody`) takes the commanded
heading at once and moves ``speed`` metres a step: :func:`follow` gives them back unchanged and
:func:`halt` does nothing, so its loop is the one before drives existed, bit for bit.

A differential drive (:class:`~.structs.DriveBody`) has a heading theta, a speed v and a turn
rate omega of its own (slots of the episode state). Each simulation step it turns towards the
command as fast as it can stop turning again in time (omega within its limit, changed by at most
the turn acceleration times dt), and speeds up or slows down within its acceleration towards its
top speed, or towards standing still while the heading error exceeds ``in_place_above`` when it
turns on the spot: the paper's reflex is "stop, turn, go straight", and a differential drive can
turn where it stands, where an arc would sweep into the obstacle it just met.
"""

from __future__ import annotations

import math

from numba.extending import overload

from . import JIT_OPTIONS, inline, jit
from .structs import drives

# Slots of the episode state a drive keeps (see rbfnav.core.loop): its true heading, speed and
# turn rate; the believed pose minus the true one.
S_THETA, S_V, S_OMEGA = 20, 21, 22
S_EX, S_EY, S_ETH = 23, 24, 25
# What the learner believes its pose to be (DriveBody.localise).
PERFECT, ODOMETRY, LOCALISED = 0, 1, 2
LOCALISATION_CODES = {"perfect": PERFECT, "odometry": ODOMETRY, "localised": LOCALISED}
#: Metres kept between the body and an obstacle after a clipped move (rbfnav.core.loop's too).
CONTACT_GAP = 1e-9


@inline
def wrap(a):
    """An angle in [-pi, pi)."""
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def follow(st, psi, rng, kit):
    """One simulation step of the body towards heading ``psi``: (the heading it moves along, the
    metres it may move), a drive's rotation noise and pose error drawn from ``rng``. Compiled code
    only (inlined into the loop)."""
    raise TypeError("follow runs in compiled code only")


def moved(st, d, free, theta, rng, kit):
    """The metres the body truly moves of the ``d`` it was to (the point robot: ``d``; a drive's
    with translation noise, within [0, free - CONTACT_GAP]); a drive's dead reckoning counts
    ``d``. Compiled code only."""
    raise TypeError("moved runs in compiled code only")


def believed(st, x, y, psi, kit):
    """The pose the learner believes of true (x, y) and heading psi: itself for the point robot.
    Compiled code only."""
    raise TypeError("believed runs in compiled code only")


def commanded(st, psi, kit):
    """The true heading of a heading ``psi`` chosen at the believed pose: itself for the point
    robot. Compiled code only."""
    raise TypeError("commanded runs in compiled code only")


def start_belief(st, rng, kit) -> None:
    """The pose error at an episode's start: none, or a localised estimate's stationary draw.
    Compiled code only."""
    raise TypeError("start_belief runs in compiled code only")


def record(path, step, st, x, y, kit) -> None:
    """Row ``step`` of a drive's path gets its believed position in columns 2 and 3 (the point
    robot's path has two columns only). Compiled code only."""
    raise TypeError("record runs in compiled code only")


def sensor_pose(x, y, kit):
    """Where the sensors truly are when the learner believes it is at (x, y): (true x, true y,
    the believed heading's error); the point robot's belief is the truth. Compiled code only."""
    raise TypeError("sensor_pose runs in compiled code only")


def share_error(st, kit) -> None:
    """Give the sensors the believed pose's error of ``st`` (a drive's ``error``, read by
    :func:`sensor_pose`); nothing for the point robot. Compiled code only."""
    raise TypeError("share_error runs in compiled code only")


def clears(kit):
    """Whether the ring's free readings clear the obstacle memory's cells they cross: a drive
    whose belief can err (localised with an error, or dead reckoning of a noisy motion) or whose
    readings are noisy, either of which smears the points it remembers. Exact readings at a
    belief that cannot err smear nothing, and clearing would only erode the walls their rays
    graze: the point robot's memory, and such a drive's, only grows. Compiled code only."""
    raise TypeError("clears runs in compiled code only")


def sensed(free, rng, kit):
    """What the forward sensor reads of a free distance ``free`` (the true geometry's): the point
    robot's exact reading; a drive's with Gaussian noise and dropouts, drawn from ``rng``.
    Compiled code only."""
    raise TypeError("sensed runs in compiled code only")


def stop_at(kit):
    """The reading at or below which the body stops: ``sensor_range``, plus a drive's margin.
    Compiled code only."""
    raise TypeError("stop_at runs in compiled code only")


def padding(kit):
    """Metres the forward sensor grows the body by: 0 for the point robot, a drive's
    ``padding``. Compiled code only."""
    raise TypeError("padding runs in compiled code only")


def exact(kit):
    """Whether the forward sensor's readings are exact (the point robot), so that a reading may
    be skipped while an earlier one bounds it (rbfnav.core.loop). Compiled code only."""
    raise TypeError("exact runs in compiled code only")


def halt(st, kit) -> None:
    """The body stops (an obstacle on its way): a drive's speed becomes 0. Compiled code only."""
    raise TypeError("halt runs in compiled code only")


@jit
def turn_and_speed(st, psi, rng, b):
    """A differential drive's step towards heading ``psi`` (its limits ``b``, a
    :class:`~.structs.DriveBody`): updates theta, v and omega in ``st`` (theta with the step's
    rotation noise) and a localised pose error; returns (theta, the metres it may move). Not
    inlined: its branches would leave numba's inliner a variable out of scope."""
    err = wrap(psi - st[S_THETA])
    # the fastest turn that can still stop at the command: |omega| <= sqrt(2 alpha |err|)
    want = min(abs(err) / b.dt, math.sqrt(2.0 * b.max_turn_accel * abs(err)), b.max_turn_rate)
    want = math.copysign(want, err)
    dw = b.max_turn_accel * b.dt
    omega = min(max(want, st[S_OMEGA] - dw), st[S_OMEGA] + dw)
    theta = wrap(st[S_THETA] + omega * b.dt)
    turning = b.in_place != 0 and abs(wrap(psi - theta)) > b.in_place_above
    target = 0.0 if turning else b.max_speed
    dv = b.max_accel * b.dt
    v = max(min(max(target, st[S_V] - dv), st[S_V] + dv, b.max_speed), 0.0)
    rot = omega * b.dt
    trans = v * b.dt
    slip = 0.0
    var = b.a1 * rot * rot + b.a2 * trans * trans
    if var > 0.0:
        slip = math.sqrt(var) * rng.standard_normal()
        theta = wrap(theta + slip)
    st[S_THETA] = theta
    st[S_OMEGA] = omega
    st[S_V] = v
    if b.localise == ODOMETRY:  # dead reckoning turned by the commanded rotation only
        st[S_ETH] = wrap(st[S_ETH] - slip)
    elif b.localise == LOCALISED and (b.sigma_xy > 0.0 or b.sigma_theta > 0.0):
        fresh = math.sqrt(1.0 - b.keep * b.keep)
        st[S_EX] = b.keep * st[S_EX] + fresh * b.sigma_xy * rng.standard_normal()
        st[S_EY] = b.keep * st[S_EY] + fresh * b.sigma_xy * rng.standard_normal()
        st[S_ETH] = b.keep * st[S_ETH] + fresh * b.sigma_theta * rng.standard_normal()
    return theta, trans


@jit
def slid(st, d, free, theta, rng, b):
    """A drive's true translation of a commanded ``d`` metres along true heading ``theta``: ``d``
    plus noise of variance alpha3 d^2 + alpha4 rot^2 (none while it stands), within the free way;
    dead reckoning counts ``d`` along the believed heading."""
    if d <= 0.0:
        return 0.0
    rot = st[S_OMEGA] * b.dt
    true_d = d
    var = b.a3 * d * d + b.a4 * rot * rot
    if var > 0.0:
        # d > 0 came clipped to free - CONTACT_GAP, so that bound is positive
        true_d = min(max(d + math.sqrt(var) * rng.standard_normal(), 0.0), free - CONTACT_GAP)
    if b.localise == ODOMETRY:
        seen = theta + st[S_ETH]
        st[S_EX] += d * math.cos(seen) - true_d * math.cos(theta)
        st[S_EY] += d * math.sin(seen) - true_d * math.sin(theta)
    return true_d


@overload(follow, inline="always", jit_options=JIT_OPTIONS)
def _follow(st, psi, rng, kit):
    if not drives(kit):
        return lambda st, psi, rng, kit: (psi, kit.prm.speed)
    return lambda st, psi, rng, kit: turn_and_speed(st, psi, rng, kit.body)


@overload(moved, inline="always", jit_options=JIT_OPTIONS)
def _moved(st, d, free, theta, rng, kit):
    if not drives(kit):
        return lambda st, d, free, theta, rng, kit: d
    return lambda st, d, free, theta, rng, kit: slid(st, d, free, theta, rng, kit.body)


@overload(believed, inline="always", jit_options=JIT_OPTIONS)
def _believed(st, x, y, psi, kit):
    if not drives(kit):
        return lambda st, x, y, psi, kit: (x, y, psi)
    return lambda st, x, y, psi, kit: (x + st[S_EX], y + st[S_EY], psi + st[S_ETH])


@overload(commanded, inline="always", jit_options=JIT_OPTIONS)
def _commanded(st, psi, kit):
    if not drives(kit):
        return lambda st, psi, kit: psi
    return lambda st, psi, kit: psi - st[S_ETH]


@jit
def stationary_error(st, rng, b):
    """A localised estimate's error at an episode's start, drawn from its stationary spread."""
    if b.localise == LOCALISED and (b.sigma_xy > 0.0 or b.sigma_theta > 0.0):
        st[S_EX] = b.sigma_xy * rng.standard_normal()
        st[S_EY] = b.sigma_xy * rng.standard_normal()
        st[S_ETH] = b.sigma_theta * rng.standard_normal()


@overload(start_belief, inline="always", jit_options=JIT_OPTIONS)
def _start_belief(st, rng, kit):
    if not drives(kit):
        return lambda st, rng, kit: None
    return lambda st, rng, kit: stationary_error(st, rng, kit.body)


@overload(record, inline="always", jit_options=JIT_OPTIONS)
def _record(path, step, st, x, y, kit):
    if not drives(kit):
        return lambda path, step, st, x, y, kit: None

    def write(path, step, st, x, y, kit):
        path[step, 2] = x + st[S_EX]
        path[step, 3] = y + st[S_EY]

    return write


@jit
def noisy_reading(free, rng, b):
    """A drive's reading of ``free`` metres: its range beyond it (nothing drawn), lost (read as
    ``sense_range``) with chance ``dropout``, else Gaussian about it with sigma
    max(sigma, sigma_fraction * free), within [0, sense_range]."""
    if not free < b.sense_range:  # out of range, or nothing at all on the way (inf)
        return b.sense_range
    if b.dropout > 0.0 and rng.random() < b.dropout:
        return b.sense_range
    sigma = max(b.sigma, b.sigma_fraction * free)
    reading = free + sigma * rng.standard_normal() if sigma > 0.0 else free
    return min(max(reading, 0.0), b.sense_range)


@overload(sensed, inline="always", jit_options=JIT_OPTIONS)
def _sensed(free, rng, kit):
    if not drives(kit):
        return lambda free, rng, kit: free
    return lambda free, rng, kit: noisy_reading(free, rng, kit.body)


@jit
def belief_errs(b):
    """Whether a drive's believed pose can differ from its true one."""
    if b.localise == LOCALISED:
        return b.sigma_xy > 0.0 or b.sigma_theta > 0.0
    if b.localise == ODOMETRY:
        return b.a1 > 0.0 or b.a2 > 0.0 or b.a3 > 0.0 or b.a4 > 0.0
    return False


@jit
def memory_errs(b):
    """Whether a drive's ring can put an obstacle point where there is none: its belief can err,
    or its readings are noisy (a short reading puts a point in free space)."""
    return belief_errs(b) or b.sigma > 0.0 or b.sigma_fraction > 0.0


@overload(clears, inline="always", jit_options=JIT_OPTIONS)
def _clears(kit):
    if not drives(kit):
        return lambda kit: False
    return lambda kit: memory_errs(kit.body)


@overload(sensor_pose, inline="always", jit_options=JIT_OPTIONS)
def _sensor_pose(x, y, kit):
    if not drives(kit):
        return lambda x, y, kit: (x, y, 0.0)
    return lambda x, y, kit: (x - kit.body.error[0], y - kit.body.error[1], kit.body.error[2])


@overload(share_error, inline="always", jit_options=JIT_OPTIONS)
def _share_error(st, kit):
    if not drives(kit):
        return lambda st, kit: None

    def share(st, kit):
        kit.body.error[0] = st[S_EX]
        kit.body.error[1] = st[S_EY]
        kit.body.error[2] = st[S_ETH]

    return share


@overload(stop_at, inline="always", jit_options=JIT_OPTIONS)
def _stop_at(kit):
    if not drives(kit):
        return lambda kit: kit.prm.sensor_range
    return lambda kit: kit.prm.sensor_range + kit.body.margin


@overload(padding, inline="always", jit_options=JIT_OPTIONS)
def _padding(kit):
    if not drives(kit):
        return lambda kit: 0.0
    return lambda kit: kit.body.padding


@overload(exact, inline="always", jit_options=JIT_OPTIONS)
def _exact(kit):
    if not drives(kit):
        return lambda kit: True
    return lambda kit: False


@overload(halt, inline="always", jit_options=JIT_OPTIONS)
def _halt(st, kit):
    if not drives(kit):
        return lambda st, kit: None

    def stop(st, kit):
        st[S_V] = 0.0

    return stop
