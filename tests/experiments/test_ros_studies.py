"""Sweeps and ablations on ROS maps: jobs name their map by reference, never carry its cells,
and a study resumes, on the built-in depot and on a ROS map file beside the spec."""

import json
import shutil

import pytest

from rbfnav.cli import main
from rbfnav.experiments.journal import NAME, Journal
from rbfnav.maps import builtin_path, load_map, load_ref, map_ref
from tests.helpers import cut_journal, results_table

pytestmark = pytest.mark.slow


def _ros_map_file(folder):
    """depot's two files (map_server YAML and PGM) copied into ``folder``: a ROS map file."""
    folder.mkdir(exist_ok=True)
    src = builtin_path("depot")
    shutil.copy(src, folder / "mine.yaml")
    shutil.copy(src.with_name("depot.pgm"), folder / "depot.pgm")
    return folder / "mine.yaml"


def test_a_map_reference_is_json_and_loads_the_same_world(tmp_path):
    path = _ros_map_file(tmp_path / "maps")
    world = load_map(path)
    ref = map_ref("maps/mine.yaml", world, path)
    assert json.loads(json.dumps(ref)) == ref and ref["_path"] == str(path.resolve())
    assert load_ref(ref).digest() == world.digest() == load_map("depot").digest()
    assert load_ref(map_ref("depot", load_map("depot"))).name == "depot"


def test_a_journal_refuses_arrays_and_ignores_where_a_map_lies(tmp_path):
    import numpy as np

    with pytest.raises(TypeError, match="plain JSON"):
        Journal(tmp_path, "sweep", [{"grid": np.zeros(3)}], resume=False)
    here = {"map_ref": {"name": "m.yaml", "sha256": "ab", "_path": "/one/m.yaml"}}
    moved = {"map_ref": {"name": "m.yaml", "sha256": "ab", "_path": "/two/m.yaml"}}
    j = Journal(tmp_path, "sweep", [here], resume=False)
    j.record(0, {"x": 1})
    assert Journal(tmp_path, "sweep", [moved], resume=True).pending() == []


def test_sweep_runs_and_resumes_on_depot_and_a_ros_map_file(tmp_path):
    _ros_map_file(tmp_path / "maps")
    spec = tmp_path / "spec.yaml"
    spec.write_text(
        "maps: [depot, maps/mine.yaml]\nseeds: 1\nepisodes: 2\n"
        "config: {max_steps: 1500}\neval_starts: 3\n"
    )
    whole, part = tmp_path / "whole", tmp_path / "part"
    assert main(["sweep", str(spec), "--out", str(whole), "--jobs", "2"]) == 0
    rows = results_table(whole)
    assert [r["map"] for r in rows] == ["depot", "maps/mine.yaml"]
    # the same map by name and by file: the same results
    assert {k: v for k, v in rows[0].items() if k != "map"} == {
        k: v for k, v in rows[1].items() if k != "map"
    }
    shutil.copytree(whole, part)
    cut_journal(part, 1)
    assert main(["sweep", str(spec), "--resume", str(part), "--jobs", "2"]) == 0
    assert results_table(part) == rows


def test_ablate_runs_and_resumes_on_depot_and_a_ros_map_file(tmp_path):
    _ros_map_file(tmp_path / "maps")
    spec = tmp_path / "ab.yaml"
    spec.write_text(
        "maps: [depot, maps/mine.yaml]\nseeds: 1\n"
        "criterion: {max_episodes: 2, eval_every: 2, eval_starts: 3}\n"
        "variants:\n  paper: {max_steps: 1500}\n"
    )
    whole, part = tmp_path / "whole", tmp_path / "part"
    assert main(["ablate", str(spec), "--out", str(whole), "--jobs", "2"]) == 0
    shutil.copytree(whole, part)
    cut_journal(part, 1)
    assert main(["ablate", str(spec), "--resume", str(part), "--jobs", "1"]) == 0
    assert results_table(part) == results_table(whole)
    assert len(results_table(whole)) == 2


def test_a_map_file_edited_since_the_study_started_is_refused_on_resume(tmp_path, capsys):
    path = _ros_map_file(tmp_path / "maps")
    spec = tmp_path / "spec.yaml"
    spec.write_text(
        "maps: [maps/mine.yaml]\nseeds: 2\nepisodes: 1\nconfig: {max_steps: 500}\neval_starts: 2\n"
    )
    out = tmp_path / "out"
    assert main(["sweep", str(spec), "--out", str(out), "--jobs", "1"]) == 0
    cut_journal(out, 1)
    path.write_text(path.read_text().replace("target: [19.5, 3.7]", "target: [19.5, 3.9]"))
    assert main(["sweep", str(spec), "--resume", str(out), "--jobs", "1"]) == 2
    assert "another study" in capsys.readouterr().err


def test_a_journal_holds_no_path_of_this_machine(tmp_path):
    _ros_map_file(tmp_path / "maps")
    spec = tmp_path / "spec.yaml"
    spec.write_text(
        "maps: [maps/mine.yaml]\nseeds: 1\nepisodes: 1\nconfig: {max_steps: 300}\neval_starts: 2\n"
    )
    out = tmp_path / "out"
    assert main(["sweep", str(spec), "--out", str(out), "--jobs", "1"]) == 0
    text = (out / NAME).read_text()
    assert str(tmp_path) not in text and '"sha256"' in text
