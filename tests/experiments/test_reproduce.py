"""The reproduction's outputs on a tiny run: the schema and the files, not the paper's numbers."""

import json

import pytest

from rbfnav.cli import main
from rbfnav.experiments.protocol import Criterion
from rbfnav.experiments.reproduce import FIGURES, reproduce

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
    for name in ("summary.md", "fig3.png", "learning_curve.png"):
        assert (tmp_path / name).stat().st_size > 0
    assert "| fig3 | basic |" in (tmp_path / "summary.md").read_text()


def test_variants_cover_the_issue():
    want = {
        "fig3": {"basic", "negative"},
        "fig4": {"basic", "negative", "negative+stuck"},
        "fig5": {"basic", "bypass-random", "bypass-fixed"},
        "fig6": {"basic", "gradual"},
    }
    assert {k: set(f.variants) for k, f in FIGURES.items()} == want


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
    assert "Criterion v2" in md and "Before training" in md and "| fig3 | basic |" in md
