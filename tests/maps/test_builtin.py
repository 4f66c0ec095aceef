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


def test_the_real_maps_ship_with_their_attribution():
    """The built-ins drawn by other projects are ROS maps, each named in builtin/SOURCES.md with
    its repository, path and licence."""
    from rbfnav.maps import builtin_path

    sources = (builtin_path("depot").parent / "SOURCES.md").read_text()
    for name in builtin_names():
        if name.startswith("paper-"):
            continue
        assert "image:" in builtin_path(name).read_text(), name
        row = next(line for line in sources.splitlines() if line.startswith(f"| `{name}` |"))
        assert "Apache-2.0" in row and "(" in row, name


@pytest.mark.slow
def test_the_shipped_untrained_verdicts_are_what_an_evaluation_gives():
    import json

    from rbfnav.maps import _BUILTIN
    from tests.helpers import benchmark_script

    script = benchmark_script("untrained_criteria")
    stored = json.loads((_BUILTIN / "untrained.json").read_text())
    assert set(stored) == set(builtin_names())
    for name in ("paper-fig3", "tb3-world"):
        # the verdict and the success count exactly; path ratios within rounding, since the last
        # bits of a float differ between CPUs and library versions
        fresh, kept = script.untrained_v2(name), stored[name]
        assert fresh["met"] == kept["met"] and fresh["success_rate"] == kept["success_rate"]
        for key in ("path_ratio_median", "path_ratio_p90"):
            assert (fresh[key] is None) == (kept[key] is None)
            if kept[key] is not None:
                assert fresh[key] == pytest.approx(kept[key], abs=2e-3)
