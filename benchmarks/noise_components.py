"""Which of a robot's noises costs a learner its success: each switched off in turn.

    python benchmarks/noise_components.py [--map paper-fig6] [--robot turtlebot3-burger]
        [--preset fast-online] [--episodes 3] [--seeds 3] [--starts 50]
        [--variants full perfect-pose no-sensing-noise no-motion-noise pose-only]
        [--set KEY=VALUE ...]

Each variant is the profile with some of its noise removed, written to a temporary profile file
and given as ``Config.robot``: ``full`` (the profile), ``perfect-pose`` (localisation
``perfect``), ``no-sensing-noise`` (sigma, sigma_fraction and dropout 0), ``no-motion-noise``
(alphas 0), ``pose-only`` (neither sensing nor motion noise, the pose estimate's error alone).
Per variant and seed: the preset trained ``--episodes`` episodes, then evaluated from
``--starts`` uniform starts of evaluation seed 0 (success, median and p90 path ratio). ``--set`` changes
a field of the preset's configuration (a YAML value: ``--set ring_range=1.5``), for trying how a
setting moves those figures.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import yaml

from rbfnav import TDLearner, load_map
from rbfnav.config import from_mapping, load_preset
from rbfnav.config.profiles import ROBOTS_DIR, load_robot, robot_names
from rbfnav.config.yamlfile import key_values
from rbfnav.errors import RbfnavError
from rbfnav.learning.model import planning_memory
from rbfnav.policy.evaluation import eval_starts, evaluate

VARIANTS = ("full", "perfect-pose", "no-sensing-noise", "no-motion-noise", "pose-only")


def variant_file(robot: str, name: str, folder: Path) -> Path:
    """The profile ``robot`` with variant ``name``'s noise removed, as a YAML file in ``folder``."""
    source = ROBOTS_DIR / f"{robot}.yaml" if robot in robot_names() else Path(robot)
    load_robot(source)  # refuse a bad profile before writing its variant
    data = yaml.safe_load(source.read_text())
    if name == "perfect-pose":
        data["localisation"]["mode"] = "perfect"
    if name in ("no-sensing-noise", "pose-only"):
        data["sensing"].update(sigma=0.0, sigma_fraction=0.0, dropout=0.0)
    if name in ("no-motion-noise", "pose-only"):
        data["motion_noise"]["alphas"] = [0.0] * 4
    path = folder / f"{Path(robot).stem}-{name}.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def main() -> None:
    """Print one line per variant: each seed's success, median and p90 path ratio, and the time."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--map", default="paper-fig6")
    ap.add_argument("--robot", default="turtlebot3-burger")
    ap.add_argument("--preset", default="fast-online")
    ap.add_argument("--episodes", type=int, default=3)
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--starts", type=int, default=50)
    ap.add_argument("--variants", nargs="+", choices=VARIANTS, default=list(VARIANTS))
    ap.add_argument("--set", nargs="+", default=[], metavar="KEY=VALUE")
    a = ap.parse_args()
    world = load_map(a.map)
    try:  # refuse a bad field before any run
        changes = key_values(a.set)
        from_mapping(changes, load_preset(a.preset), source="--set")
    except RbfnavError as exc:
        ap.error(str(exc))
    with tempfile.TemporaryDirectory() as folder:
        for name in a.variants:
            robot = str(variant_file(a.robot, name, Path(folder)))
            config = from_mapping({**changes, "robot": robot}, load_preset(a.preset), "--set")
            t0 = time.perf_counter()
            rows = []
            for seed in range(a.seeds):
                learner = TDLearner(world, config, seed=seed)
                learner.learn(a.episodes)
                starts = eval_starts(world, config, a.starts, 0)
                ev = evaluate(
                    world,
                    learner.prbf,
                    learner.config,
                    starts=starts,
                    memory=planning_memory(learner),
                )
                rows.append(
                    f"{ev.success_rate:.2f}/{ev.path_ratio_median:.3f}"
                    f"/{ev.path_ratio_quantile(0.9):.3f}"
                )
            print(
                f"{a.map} {name:17s} {' '.join(a.set)} success/median by seed: {'  '.join(rows)}  ({time.perf_counter() - t0:.0f} s)",
                flush=True,
            )


if __name__ == "__main__":
    main()
