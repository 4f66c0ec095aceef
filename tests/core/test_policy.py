"""The one candidate loop of the greedy search."""

import math

import numpy as np
import pytest

from rbfnav.core import policy
from tests.helpers import beyond


def test_best_candidate_skips_blocked_ways_and_scores_the_target_r(empty_world):
    c, sim = beyond(empty_world)
    prbf, kit, score = sim.prbf, sim.kit, policy.SCORE_BACKUP
    free = np.ones(c.n_candidates, dtype=np.uint8)
    # 0.1 m from the target disc, facing it: the move reaches the target and scores r
    a, q, found = policy.best_candidate(
        4.6, 2.0, 0.0, kit.weights, kit.net, kit.prm, free, kit.scratch, score
    )
    assert found and q == c.reward and math.cos(a) > 0.9
    # far away the best is gamma V(c); blocking it hands the choice to another candidate
    a, q, _ = policy.best_candidate(
        1.0, 2.0, 0.0, kit.weights, kit.net, kit.prm, free, kit.scratch, score
    )
    assert q == pytest.approx(c.gamma * prbf(1.0 + 0.2 * math.cos(a), 2.0 + 0.2 * math.sin(a)))
    free[0] = 0
    a2, _, _ = policy.best_candidate(
        1.0, 2.0, 0.0, kit.weights, kit.net, kit.prm, free, kit.scratch, score
    )
    assert a2 != pytest.approx(a)
    free[:] = 0
    assert not policy.best_candidate(
        1.0, 2.0, 0.0, kit.weights, kit.net, kit.prm, free, kit.scratch, score
    )[2]
