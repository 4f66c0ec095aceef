"""The greedy policy: the best of K candidate points on the circle reachable in one learning step.

Point 1 of section 3 (Fig. 2): the robot tests V on the circle of the
positions it can reach by the next learning step and heads for the best.
:func:`best_candidate` is the one candidate loop of the project; what a
candidate scores is its V (the paper) or its one-step backup.
"""

from __future__ import annotations

import math

from . import jit
from .value import value_into

#: Candidates whose values differ by less than this fraction count as tied in the greedy search.
TIE_TOLERANCE = 1e-12

# What a candidate scores (see :func:`best_candidate`).
SCORE_VALUE, SCORE_BACKUP, SCORE_REWARD = 0, 1, 2


@jit
def _reaches_target(x, y, cx, cy, prm):
    """True when the straight move from (x, y) to (cx, cy) passes through the target disc."""
    dx = cx - x
    dy = cy - y
    ll = dx * dx + dy * dy
    s = ((prm.target_x - x) * dx + (prm.target_y - y) * dy) / ll if ll > 0.0 else 0.0
    s = min(1.0, max(0.0, s))
    ex = x + s * dx - prm.target_x
    ey = y + s * dy - prm.target_y
    return ex * ex + ey * ey <= prm.target_radius * prm.target_radius


@jit
def best_candidate(x, y, psi, weights, net, prm, free, scratch, score):
    """The greedy search over the free candidates; returns (heading, score, found).

    Candidate k lies at heading psi + 2 pi k / K, one step length away.
    ``SCORE_VALUE`` (the paper's step 1) scores it V(c); ``SCORE_BACKUP`` scores
    it r when the move to it passes through the target disc and gamma V(c)
    otherwise: the one-step Bellman backup; ``SCORE_REWARD`` (section 2's greedy
    policy) scores it gamma V(c), plus r when the move passes through the disc. Candidates with ``free[k] == 0``
    and those outside the world's outer rectangle are skipped. Candidates
    start at the current heading, and a later one wins only if it beats the
    best so far by more than ``TIE_TOLERANCE`` (relative), so ties keep the
    robot going straight whatever the rounding of V. ``found`` is False when
    no candidate is left (the heading is then psi).
    """
    radius = prm.speed * prm.learning_interval
    best_q = 0.0
    found = False
    best = psi
    for k in range(prm.n_candidates):
        if free[k] == 0:
            continue
        a = psi + 2.0 * math.pi * k / prm.n_candidates
        cx = x + radius * math.cos(a)
        cy = y + radius * math.sin(a)
        if cx <= prm.xmin or cx >= prm.xmax or cy <= prm.ymin or cy >= prm.ymax:
            continue
        if score == SCORE_VALUE:
            q = value_into(cx, cy, weights, net, scratch)
        elif score == SCORE_REWARD:
            q = prm.gamma * value_into(cx, cy, weights, net, scratch)
            if _reaches_target(x, y, cx, cy, prm):
                q += prm.reward
        elif _reaches_target(x, y, cx, cy, prm):
            q = prm.reward
        else:
            q = prm.gamma * value_into(cx, cy, weights, net, scratch)
        if not found or q > best_q + TIE_TOLERANCE * abs(best_q):
            best_q = q
            best = a
            found = True
    return best, best_q, found
