"""No change in behaviour: seeded runs give the results stored before the Simulation seam, and
the same run twice gives the same bits.

``tests/fixtures/identity.json`` (written by ``python -m tests.fixtures.identity --write``) holds
the paper's learner and the fast preset on every paper map, one run per learning-step kernel and
obstacle behaviour, and both Gymnasium environments. Across machines, counts and decisions must
match exactly and floats within ``identity.TOLERANCE`` (see its docstring for why not bits);
on one machine, a rerun must match bit for bit.
"""

import json

import pytest

from tests.fixtures import identity

STORED = json.loads(identity.HERE.read_text())


def test_the_snapshot_covers_every_entry():
    assert sorted(STORED) == sorted(identity.NAMES)


@pytest.mark.parametrize("name", sorted(STORED))
def test_same_results_as_before_the_seam(name):
    # one entry per test, so that the test workers (pytest -n) share the snapshot's runs
    current = identity.snapshot((name,))
    assert identity.mismatches(current[name], STORED[name], name) == []


def test_the_comparison_tells_a_changed_result_from_rounding():
    entry = STORED["paper/paper-fig3"]
    rounded = json.loads(json.dumps(entry))
    rounded["weights"]["sum"] *= 1 + 1e-13  # a last-bit difference of another machine
    assert identity.mismatches(rounded, entry) == []
    for change in (
        lambda e: e["weights"].__setitem__("sum", e["weights"]["sum"] * (1 + 1e-6)),
        lambda e: e["episodes"][0].__setitem__(0, e["episodes"][0][0] + 1),  # one more step
        lambda e: e["evaluation"][0].__setitem__(2, not e["evaluation"][0][2]),  # a success
    ):
        changed = json.loads(json.dumps(entry))
        change(changed)
        assert identity.mismatches(changed, entry) != []


#: A few entries, each with another kernel: the paper's step, the lookahead with Dyna, an env.
TWICE = ("paper/paper-fig5", "ring+dyna/paper-fig6", "env/discrete")


def test_the_same_seed_gives_the_same_bits_twice_in_one_process():
    first = identity.snapshot(TWICE, exact=True)
    assert identity.snapshot(TWICE, exact=True) == first
    assert all("weights_sha256" in first[n] for n in TWICE[:2])
