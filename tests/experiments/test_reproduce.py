"""The reproduction's outputs on a tiny run: the schema and the files, not the paper's numbers."""

import json

import pytest
from shapely.geometry import LineString
from shapely.ops import unary_union

from rbfnav import Config
from rbfnav.cli import REPRODUCE_FIGURES, main
from rbfnav.experiments.protocol import Criterion
from rbfnav.experiments.readings import reading_names
from rbfnav.experiments.reproduce import FIGURES, reproduce
from rbfnav.maps import load_map

REQUIRED = {
    "figure",
    "map",
    "variant",
    "seeds",
    "episodes_to_criterion",
    "steps_to_criterion",
    "median_episodes",
    "reached_fraction",
}


@pytest.mark.slow
def test_reproduce_fig3_tiny(tmp_path):
    crit = Criterion(eval_every=5, eval_starts=10, max_episodes=10)
    summary = reproduce("fig3", tmp_path, seeds=2, n_jobs=1, criterion=crit, progress_bar=False)
    on_disk = json.loads((tmp_path / "summary.json").read_text())
    assert on_disk["criterion"] == {**crit.to_dict()}
    assert {
        "success_rate",
        "path_ratio_median",
        "eval_every",
        "eval_starts",
        "max_episodes",
    } <= set(on_disk["criterion"])
    exps = on_disk["experiments"]
    assert [e["variant"] for e in exps] == list(FIGURES["fig3"].variants)
    for e in exps:
        assert REQUIRED <= set(e) and e["seeds"] == 2
        assert len(e["episodes_to_criterion"]) == len(e["steps_to_criterion"]) == 2
        for eps, steps in zip(e["episodes_to_criterion"], e["steps_to_criterion"], strict=True):
            assert (eps is None) == (steps is None)
            assert eps is None or (eps % 5 == 0 and 5 <= eps <= 10 and steps > 0)
        reached = [v for v in e["episodes_to_criterion"] if v is not None]
        assert e["reached_fraction"] == len(reached) / 2
    assert summary["experiments"] == exps
    (claim,) = [c for c in on_disk["claims"] if c["claim"] == "fig3"]
    (effect,) = claim["readings"]["paper"]["effects"]
    assert effect["name"] == "speed-up of negative over basic" and len(effect["ci95"]) == 2
    assert "How large the effect is" in (tmp_path / "summary.md").read_text()
    assert "verdict_lenient" in claim and "lenient" in claim["readings"]["paper"]
    assert all(len(e["lenient"]["episodes_to_criterion"]) == 2 for e in exps)
    for name in ("summary.md", "fig3.png", "learning_curve.png"):
        assert (tmp_path / name).stat().st_size > 0
    assert "| fig3 | basic |" in (tmp_path / "summary.md").read_text()


def test_variants_cover_the_issue():
    want = {
        "fig3": {"basic", "negative"},
        "fig4": {"basic", "negative", "negative+stuck"},
        "fig5": {"basic", "bypass-random", "bypass-fixed"},
        "fig6": {"basic", "gradual"},
        "fig6-thick": {"basic", "gradual"},
        "fig6-traps": {"basic", "gradual"},
    }
    assert {k: set(f.variants) for k, f in FIGURES.items()} == want
    assert tuple(FIGURES) == REPRODUCE_FIGURES  # the command line's choices


def test_the_pictures_trajectories_start_where_the_straight_way_is_blocked():
    """Every start drawn in a figure's picture is a blocked start (the swept body meets an
    obstacle on the straight way to the target), checked with shapely."""
    config = Config()
    for fig in FIGURES.values():
        world = load_map(fig.map)
        union = unary_union([o.geometry() for o in world.obstacles])
        for panel in fig.scene.panels:
            for start in panel.starts:
                way = LineString([start, world.target]).buffer(config.robot_radius)
                assert way.intersects(union), (fig.map, start)


def test_bad_figure_and_seeds(tmp_path, capsys):
    assert main(["reproduce", "fig3", "--out", str(tmp_path / "o"), "--seeds", "0"]) == 2
    assert "--seeds" in capsys.readouterr().err and not (tmp_path / "o").exists()


def test_reproduce_under_criterion_v2_reports_the_untrained_learner(tmp_path, capsys):
    out = tmp_path / "v2"
    flags = "--seeds 1 --criterion v2 --max-episodes 10 --eval-every 10 --eval-starts 10 --jobs 1"
    args = ["reproduce", "fig3", "--out", str(out), *flags.split()]
    assert main(args) == 0
    summary = json.loads((out / "summary.json").read_text())
    crit = summary["criterion"]
    assert crit["starts"] == "blocked" and crit["path_ratio_p90"] == 1.5 and crit["name"] == "v2"
    for e in summary["experiments"]:
        u = e["untrained"]
        assert set(u) >= {"success_rate", "path_ratio_median", "path_ratio_p90", "met"}
        assert e["met_before_learning"] == (1 if u["met"] else 0)
    md = (out / "summary.md").read_text()
    assert "Criterion v2" in md and "Before training" in md and "| paper | fig3 | basic |" in md
    for e in summary["experiments"]:
        assert e["reading"] == "paper" and e["config"]["init_scale"] == 0.001
        assert set(e["final"]) >= {"success_rate", "contacts_per_rollout", "clearance_median"}
    assert [c["claim"] for c in summary["claims"]] == ["fig3"]
    assert "### fig3: " in md


@pytest.mark.slow
def test_reproduce_every_reading(tmp_path):
    """``--reading all``: an experiment per reading and variant, a picture per reading, the
    claims judged under each, the safe claim's planners evaluated from the same starts."""
    crit = Criterion(name="v2", starts="blocked", eval_every=5, eval_starts=5, max_episodes=5)
    summary = reproduce(
        "fig5", tmp_path, seeds=1, reading="all", n_jobs=1, criterion=crit, progress_bar=False
    )
    names = reading_names()
    assert [e["reading"] for e in summary["experiments"]] == [n for n in names for _ in range(3)]
    assert list(summary["readings"]) == names
    for n in names:
        assert (tmp_path / f"fig5-{n}.png").stat().st_size > 0
        assert (tmp_path / f"learning_curve-{n}.png").stat().st_size > 0
    claims = {c["claim"]: c for c in summary["claims"]}
    assert set(claims) == {"fig5", "safe"} and set(claims["fig5"]["readings"]) == set(names)
    assert {p["planner"] for p in summary["planners"]} == {"PotentialField", "GeodesicDescent"}
    bypass = {e["reading"]: e["config"] for e in summary["experiments"]}
    assert bypass["short-bypass"]["bypass_steps"] == 100 and bypass["paper"]["bypass_steps"] == 200


def test_the_committed_summary_md_is_its_summary_json_as_tables():
    from pathlib import Path

    from rbfnav.experiments.reproduce import summary_markdown

    docs = Path(__file__).resolve().parents[2] / "docs" / "reproduction"
    md = (docs / "summary.md").read_text()
    command = md.splitlines()[2].removeprefix("Made by `").removesuffix("`.")
    assert summary_markdown(json.loads((docs / "summary.json").read_text()), command) == md


def test_a_journal_of_centre_clearances_is_read_as_the_bodys():
    """body_clearance: a job result written before every clearance was the body's (no
    "clearance" mark) holds the centre's distance; it reads as the body's, less 0.1 m, and a
    marked one is left alone."""
    from rbfnav.experiments.reproduce import body_clearance

    old = {"figure": "fig5", "final": {"clearance_median": 0.25, "success_rate": 1.0}}
    new = body_clearance(old)
    assert new["final"] == {"clearance_median": pytest.approx(0.15), "success_rate": 1.0}
    assert new["clearance"] == "body" and old["final"]["clearance_median"] == 0.25
    assert body_clearance(new) is new
    assert body_clearance({"final": None})["final"] is None
    planners = body_clearance(
        {"map": "m", "planners": {"PotentialField": {"clearance_median": 0.3}}}
    )
    assert planners["planners"]["PotentialField"]["clearance_median"] == pytest.approx(0.2)
