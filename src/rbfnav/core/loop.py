"""The loop of an episode: simulation steps t_s, with a learning step every tenth (section 3).

Every simulation step the robot reads its forward sensor; an obstacle on its
way within ``sensor_range`` stops it and starts the contact behaviour (the
reflex or the bypass). Every ``learning_interval`` undisturbed steps comes a
learning step (:func:`rbfnav.core.learning.learning_step`), then the
within-episode hook. The stuck check of section 4.1 and the target test end
the loop's body. All randomness comes from the ``numpy.random.Generator``
passed in, so a seeded generator gives the same episode bit for bit.
"""

from __future__ import annotations

import math

import numpy as np

from . import jit
from .behaviours import BYPASS, ESCAPE, NORMAL, follow_heading, follow_reach, on_obstacle
from .drive import (
    CONTACT_GAP,
    S_THETA,
    believed,
    commanded,
    exact,
    follow,
    halt,
    moved,
    padding,
    record,
    sensed,
    share_error,
    start_belief,
    stop_at,
)
from .learning import discount, learning_step
from .planning import stall_block, within_episode
from .sensors import cast_gathered, gather
from .value import covered, eq6, value_reach

#: Simulation steps of straight motion the forward sensor looks ahead when it gathers obstacles
#: (see :func:`advance`): a longer look gathers more, and is re-read less often.
LOOKAHEAD_STEPS = 12
#: Metres by which a free distance known from an earlier reading must exceed what a step's
#: decisions compare it with before the step may skip its own reading (see :func:`advance`).
SKIP_MARGIN = 1e-5

# Slots of the episode state array used by :func:`advance`.
S_X, S_Y, S_PSI, S_MODE, S_REMAINING, S_SIDE, S_SINCE, S_PREV_K = 0, 1, 2, 3, 4, 5, 6, 7
S_PENALISED, S_REF_X, S_REF_Y, S_LENGTH, S_STEPS, S_ELAPSED, S_MAX_LENGTH = 8, 9, 10, 11, 12, 13, 14
S_STALL_X, S_STALL_Y, S_STALL_N, S_RELAXED, S_STALLS = 15, 16, 17, 18, 19
STATE_SIZE = 26  # and rbfnav.core.drive's S_THETA, S_V, S_OMEGA, S_EX, S_EY, S_ETH: 20 to 25
# What stopped :func:`advance`: UNSEEN is a learning step due where a lazy network's weights are
# not all set (the caller sets them, :meth:`rbfnav.learning.prbf.PRBF.materialise`, and goes on).
DUE, REACHED, CAPPED, UNSEEN = 0, 1, 2, 3


@jit
def new_state(x, y, psi, prm):
    """The state of an episode starting at (x, y) with heading psi; a learning step comes first."""
    st = np.zeros(STATE_SIZE)
    st[S_X] = x
    st[S_Y] = y
    st[S_PSI] = psi
    st[S_MODE] = NORMAL
    st[S_SIDE] = 1.0
    st[S_SINCE] = prm.learning_interval
    st[S_PREV_K] = -1.0
    st[S_REF_X] = x
    st[S_REF_Y] = y
    st[S_MAX_LENGTH] = np.inf
    st[S_STALL_X] = x
    st[S_STALL_Y] = y
    st[S_THETA] = psi  # a drive's body faces the first heading, standing still
    return st


@jit
def stall_rule(x, y, st, kit):
    """Before a learning step at (x, y): the ring's margin for it (``kit.ring_now``); returns True
    when the robot is stalled for the second window running (``Config.stall_knowledge``).

    Every ``stall_window`` learning steps the robot's displacement since the
    last such check is measured; below one step length the robot is stalled
    (it oscillates, or cannot get on), and the ring checks the body alone
    for the next ``stall_window`` learning steps, so that a passage the
    margin closes but the body can pass is tried. Off (the margin always)
    when ``stall_window`` is 0.
    """
    prm = kit.prm
    window = prm.stall_window
    if window <= 0:
        return False
    again = False
    st[S_STALL_N] += 1.0
    if st[S_STALL_N] >= window:
        if math.hypot(x - st[S_STALL_X], y - st[S_STALL_Y]) < prm.speed * prm.learning_interval:
            st[S_RELAXED] = window
            st[S_STALLS] += 1.0
            again = st[S_STALLS] >= 2.0
        else:
            st[S_STALLS] = 0.0
        st[S_STALL_X] = x
        st[S_STALL_Y] = y
        st[S_STALL_N] = 0.0
    if st[S_RELAXED] > 0.0:
        st[S_RELAXED] -= 1.0
        kit.ring_now[0] = 0.0
    else:
        kit.ring_now[0] = prm.ring_margin
    return again


@jit
def advance(st, counters, kit, learn, rng, path, stop_when_due):
    """Run simulation steps from state ``st`` until the target, the step cap (or the state's
    length cap, ``S_MAX_LENGTH``) or, with ``stop_when_due``, the moment the next learning step
    is due, or a learning step due where a lazy network's weights are not all set; returns
    REACHED, CAPPED, DUE or UNSEEN.

    ``path`` receives the position after every simulation step (row = step
    count). ``st`` and ``counters`` ([learning steps, reflexes, bypasses,
    stuck escapes]) are updated in place, so a caller can stop and go on.

    The forward sensor is read only when its reading can matter. Outside a
    bypass a reading gathers the obstacles ``LOOKAHEAD_STEPS`` steps beyond
    the index's reach, and the free distance it finds, less the metres moved
    since, bounds the free distance from below while the heading stays the
    same bits. A step whose bound exceeds both the sensor range and a step
    length by ``SKIP_MARGIN`` skips its reading: a reading would find more
    than either, so the step stops for nothing and moves a full step, as it
    does after a reading. Where a reading finds less than the index's own
    reach (less the body's radius), the obstacle it hits lies within that
    reach and the farther gather finds the same distance, bit for bit; so
    every episode is the one that reads the sensor every step
    (``tests/test_identity.py``). The margin covers the rounding of the
    positions along the way (about 1e-15 m a step, which near a grazing
    contact shifts a free distance by up to its square root times the body's
    diameter, about 1e-7 m).
    """
    prm = kit.prm
    geo = kit.geo
    near = kit.near
    x = st[S_X]
    y = st[S_Y]
    psi = st[S_PSI]
    mode = int(st[S_MODE])
    remaining = int(st[S_REMAINING])
    side = st[S_SIDE]
    since = int(st[S_SINCE])
    prev_k = int(st[S_PREV_K])
    penalised = st[S_PENALISED] != 0.0
    ref_x = st[S_REF_X]
    ref_y = st[S_REF_Y]
    length = st[S_LENGTH]
    step = int(st[S_STEPS])
    elapsed = int(st[S_ELAPSED])  # simulation steps since the last learning step
    max_length = st[S_MAX_LENGTH]
    rho = prm.robot_radius
    pad = padding(kit)  # the forward sensor casts the body grown by it (0: the point robot)
    _, reach = follow_reach(prm)
    far = reach + LOOKAHEAD_STEPS * prm.speed
    clear_at = max(prm.sensor_range, prm.speed + CONTACT_GAP) + SKIP_MARGIN
    sensed_psi = math.nan  # the heading of the last forward reading (NaN: none to go on from)
    ahead = -math.inf  # a lower bound of the free distance along sensed_psi from (x, y)
    ux = uy = 0.0  # the heading's unit vector, set by the first reading (sensed_psi is NaN)
    tr2 = prm.target_radius * prm.target_radius
    needs = value_reach(kit.net, prm.speed * prm.learning_interval)
    lazy = kit.memory.tiles.shape[0] > 0
    outcome = CAPPED
    while step < prm.max_steps and length <= max_length:
        if mode == NORMAL and since >= prm.learning_interval:
            if stop_when_due:
                outcome = DUE
                break
            # the learner's pose: the true one, or a drive's belief of it (rbfnav.core.drive)
            bx, by, bpsi = believed(st, x, y, psi, kit)
            if lazy and not covered(bx, by, needs, kit.net, kit.memory.tiles):
                outcome = UNSEEN
                break
            # --- a learning step t (points 1-4 of section 3) ---
            r = -prm.negative_reward if penalised else 0.0
            gamma_t = discount(elapsed, kit)
            stalled_again = stall_rule(bx, by, st, kit)
            share_error(st, kit)  # a drive's sensors read from its true body
            bpsi, prev_k = learning_step(bx, by, bpsi, learn, prev_k, r, gamma_t, kit, rng)
            if stalled_again and learn and prm.stall_block > 0:
                stall_block(bx, by, bpsi, kit)
            psi = commanded(st, bpsi, kit)
            elapsed = 0
            penalised = False
            since = 0
            counters[0] += 1
            within_episode(learn, counters, kit)
            if prm.stuck_check > 0 and counters[0] % prm.stuck_check == 0:
                # section 4.1: too little displacement since the last check -> escape
                if math.hypot(bx - ref_x, by - ref_y) < prm.stuck_threshold:
                    mode = ESCAPE
                    remaining = prm.stuck_escape_steps
                    psi = 2.0 * math.pi * rng.random()
                    counters[3] += 1
                ref_x = bx
                ref_y = by

        step += 1
        elapsed += 1
        if mode == BYPASS:
            ns, nc = gather(x, y, reach, geo, near)
            psi = follow_heading(x, y, psi, side, geo, prm, near, ns, nc)
            theta, move = follow(st, psi, rng, kit)  # the point robot: psi and a full step
            ux = math.cos(theta)
            uy = math.sin(theta)
            free = cast_gathered(x, y, ux, uy, rho, geo, near, ns, nc)
            sensed_psi = math.nan
        else:
            theta, move = follow(st, psi, rng, kit)
            if exact(kit) and theta == sensed_psi and ahead > clear_at:
                # still straight on, and the last reading showed the way free well beyond what
                # this step compares it with: the reading would decide as that bound does (the
                # decisions below only test free <= sensor_range and free - CONTACT_GAP < speed)
                free = ahead
            else:
                ux = math.cos(theta)
                uy = math.sin(theta)
                ns, nc = gather(x, y, far, geo, near)
                free = cast_gathered(x, y, ux, uy, rho + pad, geo, near, ns, nc)
                sensed_psi = theta
                ahead = min(free, far - rho)
        if mode != BYPASS and move > 0.0 and sensed(free, rng, kit) <= stop_at(kit):
            # an obstacle on the way: stop, then the contact behaviour (a drive turning on the
            # spot moves nowhere, and meets nothing)
            penalised = penalised or prm.negative_reward > 0.0
            halt(st, kit)
            mode, psi, remaining, side = on_obstacle(mode, psi, remaining, side, rng, kit, counters)
            sensed_psi = math.nan
            if mode == BYPASS and prm.bypass_stops_learning:
                prev_k = -1  # learning stops during the bypass: nothing bridges it
        else:
            if pad > 0.0 and mode != BYPASS and free < math.inf:
                # the grown body's way told the sensor; the true body's tells where the move ends
                free = cast_gathered(x, y, ux, uy, rho, geo, near, ns, nc)
            d = moved(st, min(move, max(0.0, free - CONTACT_GAP)), free, theta, rng, kit)
            x += d * ux
            y += d * uy
            length += d
            ahead -= d
            if mode == NORMAL:
                since += 1
            elif move > 0.0:  # a drive's turn on the spot does not count as the reflex's way
                remaining -= 1
                if remaining <= 0:
                    mode = NORMAL
                    since = prm.learning_interval  # a fresh learning step right away
        path[step, 0] = x
        path[step, 1] = y
        record(path, step, st, x, y, kit)
        if (x - prm.target_x) ** 2 + (y - prm.target_y) ** 2 <= tr2:
            # point 2: the target is reached, reward r, and the episode ends
            outcome = REACHED
            if learn and prev_k >= 0:
                r = prm.reward - (prm.negative_reward if penalised else 0.0)
                eq6(kit.weights, prev_k, r, prm.eta)  # terminal: V = 0 after the target
            break
    st[S_X] = x
    st[S_Y] = y
    st[S_PSI] = psi
    st[S_MODE] = mode
    st[S_REMAINING] = remaining
    st[S_SIDE] = side
    st[S_SINCE] = since
    st[S_PREV_K] = prev_k
    st[S_PENALISED] = 1.0 if penalised else 0.0
    st[S_REF_X] = ref_x
    st[S_REF_Y] = ref_y
    st[S_LENGTH] = length
    st[S_STEPS] = step
    st[S_ELAPSED] = elapsed
    return outcome


@jit
def run_episode(x, y, psi, kit, learn, rng, path, counters, max_length, st):
    """One episode from (x, y) with heading psi into the state ``st``; returns the outcome of
    :func:`advance` (UNSEEN: go on with ``advance`` once the weights there are set).

    The episode also ends, unsuccessful, once its path is longer than ``max_length`` metres
    (``inf``: only the step cap).

    ``kit.weights`` change in place when ``learn``. ``path`` (``max_steps +
    1`` rows) receives the start in row 0 and the position after every
    simulation step; ``counters`` (zeroed here) receive [learning steps,
    reflexes, bypasses, stuck escapes].
    """
    counters[:] = 0
    st[:] = new_state(x, y, psi, kit.prm)
    st[S_MAX_LENGTH] = max_length
    start_belief(st, rng, kit)
    path[0, 0] = x
    path[0, 1] = y
    record(path, 0, st, x, y, kit)
    return advance(st, counters, kit, learn, rng, path, False)
