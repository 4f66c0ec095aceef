"""The variant table: every configuration selects one known part per seam."""

import pytest

from rbfnav import Config
from rbfnav.config import load_preset, variants
from rbfnav.sim import PART_CODES


def test_every_part_of_the_table_is_a_part_of_the_core():
    for part in variants.PARTS:
        if part.seam == "between":
            assert part.name in {"replay", "plan"}
        else:
            assert part.name in PART_CODES[part.seam], part
    assert set(variants.SEAMS) == set(PART_CODES)


def test_the_papers_learner_and_the_fast_preset():
    assert variants.select(Config()) == {
        "step": "paper",
        "sense": "none",
        "spread": "nearest",
        "contact": "reflex",
        "within": "none",
        "discount": "interval",
        "between": (),
    }
    assert variants.select(load_preset("fast")) == {
        "step": "lookahead",
        "sense": "ring",
        "spread": "nlms",
        "contact": "reflex",
        "within": "dyna",
        "discount": "interval",
        "between": ("plan",),
    }


@pytest.mark.parametrize(
    "changes, seam, part",
    [
        ({"bypass": "random"}, "contact", "bypass-random"),
        ({"bypass": "fixed"}, "contact", "bypass-fixed"),
        ({"candidate_filter": "ring"}, "step", "sensed-td"),
        ({"update": "lookahead", "eta": 1.0, "replay_sweeps": 2}, "between", ("replay",)),
        ({"discount": "elapsed"}, "discount", "elapsed"),
    ],
)
def test_options_select_their_parts(changes, seam, part):
    assert variants.select(Config().replace(**changes))[seam] == part
