"""The shipped readings of the paper: they load, and each changes one choice of ``paper``."""

import pytest

from rbfnav import Config
from rbfnav.cli import main
from rbfnav.errors import ConfigError
from rbfnav.experiments.readings import DEFAULT, load_reading, reading_list, reading_names

#: The choices the issue names, each to be read differently by one shipped reading.
CHOICES = {
    "initial V",
    "width and spacing",
    "greedy candidates",
    "discount across a reflex or bypass",
    "bypass duration",
}


def test_at_least_six_readings_ship_paper_first():
    names = reading_names()
    assert names[0] == DEFAULT == "paper" and len(names) >= 6
    assert [r.name for r in reading_list("all")] == names


def test_every_other_reading_changes_one_choice_of_paper_and_nothing_else():
    paper = load_reading("paper")
    choices = set()
    for name in reading_names():
        r = load_reading(name)
        r.config()  # valid
        if r.based_on is None:
            continue
        assert r.based_on == "paper", name
        own = r.own
        assert own, f"{name} changes nothing"
        for field, value in own.items():
            assert paper.fields.get(field, getattr(Config(), field)) != value, (name, field)
        untouched = set(paper.fields) - set(own)
        assert all(r.fields[f] == paper.fields[f] for f in untouched), name
        choices.add(r.choice)
    assert choices >= CHOICES


def test_the_paper_reading_fixes_each_open_choice():
    c = load_reading("paper").config()
    assert c.init == "target" and c.init_scale == 0.001 and c.sigma == 0.5 * c.grid_spacing
    assert c.candidate_filter == "off" and c.discount == "interval" and c.nearest_tie == "target"
    # the paper's own numbers stay (section 4)
    assert (c.reward, c.eta, c.gamma, c.learning_interval) == (10.0, 0.1, 0.9, 10)


def test_the_defaults_reading_is_the_library_defaults():
    assert load_reading("defaults").config() == Config()


def test_an_unknown_reading_is_a_clear_error(tmp_path, capsys):
    with pytest.raises(ConfigError, match="unknown reading 'nope'"):
        load_reading("nope")
    out = tmp_path / "o"
    assert main(["reproduce", "fig3", "--reading", "nope", "--out", str(out)]) == 2
    assert "unknown reading 'nope'" in capsys.readouterr().err and not out.exists()


def test_list_readings(capsys):
    assert main(["reproduce", "--list-readings"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert [line.split()[0] for line in lines] == reading_names()
    assert any("changes initial V of paper" in line for line in lines)
