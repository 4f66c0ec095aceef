import pytest

from rbfnav import TDLearner, builtin_names, load_map


def test_the_four_paper_maps_ship():
    assert {"paper-fig3", "paper-fig4", "paper-fig5", "paper-fig6"} <= set(builtin_names())


@pytest.mark.parametrize("name", builtin_names())
def test_builtin_maps_load_and_the_target_is_reachable(name):
    w = load_map(name)
    assert w.name == name
    learner = TDLearner(w, seed=0)  # builds the free space: fails if the target is cut off
    assert learner.free.mask.sum() > 1000
