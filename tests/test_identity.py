"""No change in behaviour: seeded runs give the results stored before the Simulation seam.

``tests/fixtures/identity.json`` was written by ``tests/fixtures/identity.py``
at the commit before the refactoring: the paper's learner and the fast preset
on every built-in map, one run per learning-step kernel and obstacle
behaviour, and both Gymnasium environments. Weights must match bit for bit,
records and evaluations exactly.
"""

import json

import pytest

from tests.fixtures import identity

STORED = json.loads(identity.HERE.read_text())


@pytest.fixture(scope="module")
def current() -> dict:
    return identity.snapshot()


@pytest.mark.parametrize("name", sorted(STORED))
def test_same_results_as_before_the_seam(current, name):
    assert current[name] == STORED[name]
