import csv
import json

import pytest

from rbfnav import RbfnavError
from rbfnav.cli import main
from rbfnav.config import load_preset
from rbfnav.experiments.ablation import ablate, jobs_of, load_ablation, summarise_rows

SMALL = "size: [5, 4]\ntarget: [4, 2]\nobstacles:\n  - {type: rectangle, min: [2.4, 0.8], max: [2.6, 3.2]}\n"
SPEC = """maps: [small.yaml]
seeds: 2
base: fast
criterion: {max_episodes: 4, eval_every: 2, eval_starts: 5}
variants:
  fast: {}
  no-dyna: {dyna: "off", plan_margin: cut, max_steps: 1500}
"""


def write_spec(tmp_path, text=SPEC):
    (tmp_path / "small.yaml").write_text(SMALL)
    p = tmp_path / "spec.yaml"
    p.write_text(text)
    return p


def test_spec_variants_start_from_the_base_preset(tmp_path):
    spec = load_ablation(write_spec(tmp_path))
    assert spec.variants["fast"] == load_preset("fast")
    assert spec.variants["no-dyna"] == load_preset("fast").replace(
        dyna="off", plan_margin="cut", max_steps=1500
    )
    assert spec.criterion.max_episodes == 4 and spec.seeds == [0, 1]
    assert [(j["variant"], j["seed"]) for j in jobs_of(spec)] == [
        ("fast", 0),
        ("fast", 1),
        ("no-dyna", 0),
        ("no-dyna", 1),
    ]
    assert load_ablation(write_spec(tmp_path), seeds=3).seeds == [0, 1, 2]


@pytest.mark.parametrize(
    "text, match",
    [
        ("maps: [paper-fig3]\n", "variants"),
        ("maps: [paper-fig3]\nvariants: {a: {eta: 2}}\n", "eta"),
        ("maps: [paper-fig3]\nvariants: {a: {}}\ncolour: red\n", "unknown key"),
        ("maps: [paper-fig3]\nvariants: {a: {}}\ncriterion: {speed: 2}\n", "bad criterion"),
        ("maps: [paper-fig3]\nvariants: {a: {}}\nbase: slow\n", "unknown preset"),
        ("maps: [nowhere.yaml]\nvariants: {a: {}}\n", "no such map"),
        ("maps: [paper-fig3]\nvariants: {a: {}}\nseeds: [1, x]\n", "seeds"),
        ("maps: [paper-fig3\n", "malformed YAML"),
    ],
)
def test_bad_specs_are_refused_with_the_reason(tmp_path, text, match):
    with pytest.raises(RbfnavError, match=match):
        load_ablation(write_spec(tmp_path, text))


def test_ablation_writes_one_row_per_job_and_one_cell_per_variant(tmp_path):
    spec = load_ablation(write_spec(tmp_path))
    cells = ablate(spec, tmp_path / "out", "rbfnav ablate spec.yaml", n_jobs=1, progress_bar=False)
    rows = list(csv.DictReader((tmp_path / "out" / "results.csv").open()))
    assert len(rows) == 4 and {r["variant"] for r in rows} == {"fast", "no-dyna"}
    for r in rows:
        assert 0.0 <= float(r["success_rate"]) <= 1.0
        assert int(r["episodes"]) <= 4 and int(r["learning_steps"]) > 0
    assert [c["variant"] for c in cells] == ["fast", "no-dyna"]
    md = (tmp_path / "out" / "summary.md").read_text()
    assert "rbfnav ablate spec.yaml" in md and md.count("| small.yaml |") == 2


def test_summary_of_hand_made_rows():
    def row(v, seed, ep, steps, success, ratio):
        return {
            "map": "m",
            "variant": v,
            "seed": seed,
            "episodes_to_criterion": ep,
            "learning_steps_to_criterion": steps,
            "success_rate": success,
            "path_ratio_median": ratio,
            "min_clearance": 0.02 * (seed + 1),
            "path_clearance": 0.1,
            "train_seconds": 1.0,
        }

    rows = [
        row("a", 0, 10, 300, 1.0, 1.01),
        row("a", 1, 20, 500, 0.99, 1.03),
        row("a", 2, None, None, 0.5, 1.2),
    ]
    (cell,) = summarise_rows(rows)
    assert cell["reached"] == 2 and cell["seeds"] == 3
    assert cell["episodes_median"] == 20.0  # the unreached run counts as the largest
    assert cell["learning_steps_median"] == 500.0
    assert cell["success_rate_median"] == 0.99 and cell["success_rate_min"] == 0.5
    assert cell["path_ratio_median"] == 1.03 and cell["min_clearance"] == 0.02


def test_cli_ablate_bad_spec_is_one_line_and_writes_nothing(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["ablate", str(write_spec(tmp_path, "maps: [x]\n")), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "variants" in err[0]
    assert not out.exists()


def test_a_spec_can_name_criterion_v2(tmp_path):
    text = SPEC.replace("criterion: {max_episodes: 4,", "criterion: {name: v2, max_episodes: 4,")
    spec = load_ablation(write_spec(tmp_path, text))
    assert spec.criterion.name == "v2" and spec.criterion.starts == "blocked"
    assert spec.criterion.max_episodes == 4 and spec.criterion.path_ratio_p90 == 1.5
    with pytest.raises(RbfnavError, match="unknown criterion 'v9'"):
        load_ablation(write_spec(tmp_path, SPEC.replace("criterion: {", "criterion: {name: v9, ")))


@pytest.mark.slow
def test_the_ablation_of_the_docs_builds_the_preset_it_measures():
    """docs/beyond/ablation.yaml spells the fast preset out idea by idea: it must stay the preset."""
    from pathlib import Path

    spec = load_ablation(Path(__file__).resolve().parents[2] / "docs/beyond/ablation.yaml")
    assert spec.variants["fast"] == load_preset("fast")
    assert spec.variants["+exploring-starts"] == load_preset("fast").replace(
        plan_margin="cut", stall_window=0
    )


@pytest.mark.parametrize("name", ["ablation", "online"])
def test_the_committed_tables_are_their_summary_json(name):
    from pathlib import Path

    from rbfnav.experiments.ablation import summary_markdown
    from rbfnav.experiments.protocol import criterion_from

    docs = Path(__file__).resolve().parents[2] / "docs" / "beyond" / name
    s = json.loads((docs / "summary.json").read_text())
    md = summary_markdown(s["cells"], criterion_from(s["criterion"]), s["command"])
    assert md == (docs / "summary.md").read_text()


def test_the_variants_preset_may_be_named_preset_and_a_variant_may_name_its_own(tmp_path):
    text = SPEC.replace("base: fast", "preset: fast").replace(
        "fast: {}", "fast: {}\n  online: {preset: fast-online}"
    )
    spec = load_ablation(write_spec(tmp_path, text))
    assert spec.variants["fast"] == load_preset("fast")
    assert spec.variants["online"] == load_preset("fast-online")
    with pytest.raises(RbfnavError, match="not both"):
        load_ablation(write_spec(tmp_path, SPEC.replace("base: fast", "base: fast\npreset: fast")))


def test_an_ablation_puts_its_variants_on_a_robot(tmp_path):
    text = SPEC.replace("seeds: 2", "seeds: 1").replace(
        "  fast: {}", "  fast: {}\n  tb3: {robot: turtlebot3-burger}"
    )
    spec = load_ablation(write_spec(tmp_path, text))
    jobs = {j["variant"]: j for j in jobs_of(spec)}
    assert jobs["tb3"]["config"]["robot"] == "turtlebot3-burger"
    assert "robot" not in jobs["fast"]["config"]  # the point robot adds no key
    ablate(spec, tmp_path / "out", "rbfnav ablate spec.yaml", n_jobs=1, progress_bar=False)
    rows = {r["variant"]: r for r in csv.DictReader((tmp_path / "out" / "results.csv").open())}
    assert set(rows) == {"fast", "tb3", "no-dyna"}
    assert rows["tb3"]["learning_steps"] != rows["fast"]["learning_steps"]
