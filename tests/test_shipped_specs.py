"""Every study spec shipped under docs/ is accepted, and runs for one seed and two episodes.

A spec that the code refuses (one whose variant the configuration's checks came to reject) is a
broken instruction in the docs: each is loaded as written, then run cut down, maps as written
but the first only, through the command a reader would type.
"""

from pathlib import Path

import pytest
import yaml

from rbfnav.cli import main
from rbfnav.experiments.ablation import load_ablation
from rbfnav.experiments.sweep import load_spec

DOCS = Path(__file__).resolve().parents[1] / "docs"
#: Study specs: YAML files under docs/ with a top-level `variants` (ablations) or `grid` or
#: `episodes` (sweeps); the maps under docs/ are YAML too.
SPECS = sorted(
    p
    for p in DOCS.rglob("*.yaml")
    if isinstance(d := yaml.safe_load(p.read_text()), dict) and ("variants" in d or "episodes" in d)
)


def test_the_docs_ship_study_specs():
    names = {p.relative_to(DOCS).as_posix() for p in SPECS}
    assert {"beyond/ablation.yaml", "beyond/fresh.yaml", "sweeps/fig3-init.yaml"} <= names


@pytest.mark.slow
@pytest.mark.parametrize("path", SPECS, ids=lambda p: p.relative_to(DOCS).as_posix())
def test_a_shipped_spec_loads_and_runs(tmp_path, path):
    data = yaml.safe_load(path.read_text())
    first = data["maps"][0]
    local = path.parent / first
    data["maps"] = [str(local) if local.exists() else first]
    data["seeds"] = 1
    small = tmp_path / path.name
    if "variants" in data:
        load_ablation(path)  # the whole spec as written
        crit = data.get("criterion") or {}
        data["criterion"] = {**crit, "max_episodes": 2, "eval_every": 2, "eval_starts": 3}
        small.write_text(yaml.safe_dump(data))
        assert main(["ablate", str(small), "--out", str(tmp_path / "out"), "--jobs", "2"]) == 0
    else:
        load_spec(path)
        data.update(episodes=2, eval_starts=3)
        small.write_text(yaml.safe_dump(data))
        assert main(["sweep", str(small), "--out", str(tmp_path / "out"), "--jobs", "2"]) == 0
    assert (tmp_path / "out" / "results.csv").is_file()
