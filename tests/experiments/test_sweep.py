import csv

import pytest

from rbfnav import ConfigError
from rbfnav.experiments.backends import run_jobs
from rbfnav.experiments.sweep import jobs_of, load_spec, sweep

SPEC = """maps: [paper-fig3, small.yaml]
seeds: 2
episodes: 2
grid:
  eta: [0.05, 0.1]
config: {max_steps: 1500}
eval_starts: 4
"""
SMALL = "size: [5, 4]\ntarget: [4, 2]\nobstacles:\n  - {type: rectangle, min: [2.4, 0.8], max: [2.6, 3.2]}\n"


def write_spec(tmp_path, text=SPEC):
    (tmp_path / "small.yaml").write_text(SMALL)
    p = tmp_path / "spec.yaml"
    p.write_text(text)
    return p


def test_spec_expands_to_every_combination(tmp_path):
    spec = load_spec(write_spec(tmp_path))
    assert spec.seeds == [0, 1] and [m for m, _, _ in spec.maps] == ["paper-fig3", "small.yaml"]
    jobs = jobs_of(spec)
    assert len(jobs) == 2 * 2 * 2
    assert {(j["map"], j["point"]["eta"], j["seed"]) for j in jobs} == {
        (m, e, s) for m in ("paper-fig3", "small.yaml") for e in (0.05, 0.1) for s in (0, 1)
    }


@pytest.mark.parametrize(
    "text, match",
    [
        ("maps: [paper-fig3]\nseeds: 2\n", "episodes"),
        ("maps: [paper-fig3]\nseeds: 2\nepisodes: 3\ncolour: 1\n", "unknown"),
        ("maps: [paper-fig3]\nseeds: 0\nepisodes: 3\n", "seeds"),
        ("maps: [paper-fig3]\nseeds: 2\nepisodes: 3\ngrid: {eta: [0.1, 2.0]}\n", "eta"),
        ("maps: [paper-fig3]\nseeds: 2\nepisodes: 3\ngrid: {etaa: [0.1]}\n", "etaa"),
        ("maps: [nowhere.yaml]\nseeds: 2\nepisodes: 3\n", "no such map"),
        ("maps: [paper-fig3]\nseeds: [1, -2]\nepisodes: 3\n", "seeds"),
    ],
)
def test_bad_specs(tmp_path, text, match):
    with pytest.raises(Exception, match=match) as exc:
        load_spec(write_spec(tmp_path, text))
    assert isinstance(exc.value, ConfigError) or "map" in type(exc.value).__name__.lower()


def _rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def _untimed(rows):
    return [{k: v for k, v in r.items() if not k.endswith("_seconds")} for r in rows]


@pytest.mark.slow
def test_local_sweep_writes_results_and_summary(tmp_path):
    spec = write_spec(tmp_path)
    sweep(spec, tmp_path / "a", n_jobs=2, progress_bar=False)
    rows = _rows(tmp_path / "a" / "results.csv")
    assert len(rows) == 8
    assert {"map", "seed", "eta", "episodes", "success_rate", "path_ratio_median"} <= set(rows[0])
    md = (tmp_path / "a" / "summary.md").read_text()
    assert "95% CI" in md and md.count("| paper-fig3 |") == 2
    # in-process and pooled runs agree on everything but timings
    sweep(spec, tmp_path / "b", n_jobs=1, progress_bar=False)
    assert _untimed(rows) == _untimed(_rows(tmp_path / "b" / "results.csv"))


def _square(x):
    return x * x


def test_run_jobs_keeps_the_jobs_order():
    assert run_jobs(_square, list(range(7)), n_jobs=2, progress_bar=False) == [
        x * x for x in range(7)
    ]
    with pytest.raises(ConfigError):
        run_jobs(_square, [1], backend="dask", progress_bar=False)


@pytest.mark.slow
def test_ray_backend_gives_the_same_results(tmp_path):
    spec = write_spec(tmp_path)
    sweep(spec, tmp_path / "local", n_jobs=2, progress_bar=False)
    sweep(spec, tmp_path / "ray", backend="ray", n_jobs=2, progress_bar=False)
    assert _untimed(_rows(tmp_path / "local" / "results.csv")) == _untimed(
        _rows(tmp_path / "ray" / "results.csv")
    )


@pytest.mark.slow
def test_sigterm_stops_a_local_sweep_and_its_workers(tmp_path):
    """A killed sweep exits like Ctrl-C (130) and leaves no worker processes behind."""
    import os
    import signal
    import subprocess
    import sys
    import time

    spec = write_spec(tmp_path, SPEC.replace("episodes: 2", "episodes: 400"))
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "rbfnav.cli",
            "sweep",
            str(spec),
            "--out",
            str(tmp_path / "out"),
            "--jobs",
            "2",
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    workers: list[int] = []
    t0 = time.monotonic()
    while len(workers) < 2 and time.monotonic() - t0 < 60:
        time.sleep(0.2)
        out = subprocess.run(["pgrep", "-P", str(proc.pid)], capture_output=True, text=True)
        workers = [int(p) for p in out.stdout.split()]
    assert len(workers) >= 2, "the pool did not start"
    time.sleep(1.0)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130 and "interrupted" in err and "Traceback" not in err
    time.sleep(0.5)
    for pid in workers:
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            continue
        status = (
            open(f"/proc/{pid}/stat").read().split()[2]
            if os.path.exists(f"/proc/{pid}/stat")
            else "X"
        )
        assert status == "Z", f"worker {pid} outlived the sweep"
    assert not (tmp_path / "out" / "results.csv").exists()


def test_intervals_stay_in_range_and_count_the_values_they_use():
    from rbfnav.experiments.sweep import _ci, summary_markdown

    mean, _, lo, hi = _ci([0.0, 1.0])  # a t-interval here would be [-5.85, 6.85]
    assert mean == 0.5 and 0.0 <= lo <= mean <= hi <= 1.0
    assert _ci([0.9, 0.95, 1.0]) == _ci([0.9, 0.95, 1.0])  # seeded
    assert _ci([1.067])[2:] == (None, None)  # one value: no interval
    rows = [
        {"map": "m", "seed": 0, "eta": 0.1, "success_rate": 0.2, "path_ratio_median": 1.067},
        {"map": "m", "seed": 1, "eta": 0.1, "success_rate": 0.9, "path_ratio_median": None},
    ]
    md = summary_markdown(rows, ["eta"], "rbfnav sweep x")
    line = next(x for x in md.splitlines() if x.startswith("| m |"))
    cells = [c.strip() for c in line.strip("|").split("|")]
    assert cells[2] == "2" and cells[6] == "2"  # seeds, and the success-rate values used
    assert cells[9] == "n/a (one value)" and cells[10] == "1"  # the path ratio had one value


def test_a_spec_config_may_start_from_a_preset(tmp_path):
    from rbfnav.config import from_mapping, load_preset

    text = SPEC.replace(
        "config: {max_steps: 1500}", "config: {preset: fast-online, max_steps: 1500}"
    )
    spec = load_spec(write_spec(tmp_path, text))
    (job, *_) = jobs_of(spec)
    assert from_mapping(job["config"]) == load_preset("fast-online").replace(
        max_steps=1500, eta=job["point"]["eta"]
    )
    with pytest.raises(ConfigError, match="unknown preset 'nope'"):
        load_spec(write_spec(tmp_path, SPEC.replace("max_steps: 1500", "preset: nope")))


ROBOT_SPEC = """maps: [paper-fig3]
seeds: 1
episodes: 1
grid:
  robot_noise: [0.0, 1.0]
config: {robot: turtlebot3-burger, max_steps: 1500}
eval_starts: 3
"""


def test_a_sweep_runs_a_robot_and_its_noise_as_spec_keys(tmp_path):
    spec = load_spec(write_spec(tmp_path, ROBOT_SPEC))
    jobs = jobs_of(spec)
    assert [j["point"]["robot_noise"] for j in jobs] == [0.0, 1.0]
    assert {j["config"]["robot"] for j in jobs} == {"turtlebot3-burger"}
    sweep(write_spec(tmp_path, ROBOT_SPEC), tmp_path / "out", n_jobs=1, progress_bar=False)
    rows = _rows(tmp_path / "out" / "results.csv")
    assert [float(r["robot_noise"]) for r in rows] == [0.0, 1.0]
    # the same seed on the noiseless and the noisy TurtleBot3: the noise changes the run
    assert rows[0]["train_steps"] != rows[1]["train_steps"]
    assert all(float(r["min_clearance"]) > 0.0 for r in rows)  # the true body's, never in contact
