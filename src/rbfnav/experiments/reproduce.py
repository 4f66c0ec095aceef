"""Reproduce the paper's experiments (Figs. 3 to 6 and their episode counts) with statistics over seeds.

``reproduce(["fig3"], out, seeds=20)`` trains every variant of a figure on
its built-in map with seeds 0..19, measures each run against the criterion
(:mod:`rbfnav.experiments.protocol`), and writes ``summary.json``,
``summary.md``, one picture per figure in the paper's style and
``learning_curve.png``.
"""

from __future__ import annotations

import json
import math
import time
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from ..config import Config
from ..errors import ConfigError
from ..files import atomic_write
from ..learning.learner import TDLearner
from ..learning.model import Model
from ..learning.prbf import PRBF
from ..maps import load_map
from ..planners import mapped
from ..policy.evaluation import evaluate, evaluate_planner, geodesic
from ..sim import Simulation
from . import report
from .claims import SAFE_RADIUS, SAFE_RUNS, judge_claims
from .effects import format_effect
from .protocol import (
    CRITERIA,
    LENIENT,
    Criterion,
    band_success,
    criterion_from,
    criterion_starts,
    door_values,
    finite_or_none,
    knows_obstacle,
    learner_evaluation,
    lenient_of,
    median_none_as_inf,
    run_to_criterion,
    summarise,
    traps,
)
from .readings import DEFAULT, Reading, load_reading, reading_list
from .study import Study, run_study


@dataclass(frozen=True)
class Panel:
    """One panel of a figure of the paper, redrawn from our runs."""

    kind: str
    """'episode': one learning episode from ``starts[0]``; 'greedy': greedy rollouts (learning
    off) from ``starts``; 'surface' and 'heatmap': V(x) over ``region``."""
    title: str
    """The caption; ``{episodes}``, ``{episode}``, ``{verdict}``, ``{wins}`` and ``{n}`` are filled in."""
    after: int | None = None
    """Training episodes before the panel is made (None: the illustration's budget)."""
    starts: tuple[tuple[float, float], ...] = ()
    """Start points of the panel's trajectories."""
    region: tuple[float, float, float, float] | None = None
    """(xmin, ymin, xmax, ymax) of a value panel; None: the whole map."""


@dataclass(frozen=True)
class Scene:
    """The picture of one figure: the variant whose seed-0 run it shows, and its panels in order."""

    variant: str
    title: str
    panels: tuple[Panel, ...]
    size: tuple[float, float]
    """Figure size in inches."""


@dataclass(frozen=True)
class Figure:
    """One of the paper's experiments: a map, its variants, the paper's claim and its picture."""

    map: str
    variants: dict[str, dict[str, Any]]
    claim: str
    """What the paper reports, in its words and numbers."""
    paper_episodes: dict[str, str]
    """The paper's episode count for each variant it gives one for."""
    scene: Scene


NEGATIVE = {"negative_reward": 1e-4}  # section 4.1: 0.0001, with r = 10 only at the end
ROOMS = (0.0, 2.5, 6.5, 8.0)  # the bounded rooms of paper-fig4
#: Fig. 4b: each bounded room of paper-fig4, (the middle of its door, its centre).
ROOM_DOORS = {
    "A": ((0.7, 4.65), (2.0, 6.35)),
    "B": ((0.7, 3.35), (2.0, 1.65)),
    "C": ((7.25, 7.0), (7.25, 6.05)),
}
#: Fig. 5: the training episodes after which the learning robot is measured ("the trajectory
#: after 40 learning episodes").
FIG5_EPISODES = 40
# section 4.3, judged on three complicated environments (paper-fig6, its thick-walled twin and
# paper-fig6-traps)
GRADUAL = {"basic": {}, "gradual": {"gradual_r0": 1.0, "gradual_dr": 0.05}}
GRADUAL_CLAIM = (
    "gradual learning learns a complicated environment in about 500 episodes; "
    "without it learning fails completely"
)
GRADUAL_PAPER = {"basic": "fails", "gradual": "~500"}
#: The panels of paper-fig6's picture, and of its thick-walled twin's (the same layout).
FIG6_PANELS = (
    Panel("greedy", "greedy trajectories from far starts ({wins}/{n} reach)",
          starts=tuple((x, 1.2) for x in (1.0, 3.0, 6.0, 8.0, 9.3))),
    Panel("heatmap", "V(x) after {episodes} episodes"),
)  # fmt: skip
FIGURES: dict[str, Figure] = {
    "fig3": Figure(
        "paper-fig3",
        {"basic": {}, "negative": NEGATIVE},
        "negative reinforcement learns in about 50 episodes; without it about 500 (10 times longer)",
        {"basic": "~500", "negative": "~50"},
        Scene("negative", "Fig. 3: successive learning phases with negative reinforcement", (
            Panel("episode", "first episode (episode {episode}, learning on)", 0, ((1.5, 5.0),)),
            Panel("episode", "after 10 episodes (episode {episode}, learning on)", 10, ((1.5, 5.0),)),
            Panel("episode", "after 50 episodes (episode {episode}, learning on)", 50, ((1.5, 5.0),)),
        ), (15, 5)),
    ),
    "fig4": Figure(
        "paper-fig4",
        {"basic": {}, "negative": NEGATIVE, "negative+stuck": {**NEGATIVE, "stuck_check": 500}},
        "in bounded rooms negative reinforcement creates local maxima that trap the robot; "
        "the stuck check helps only for a moment",
        {"negative": "trapped", "negative+stuck": "trapped"},
        Scene("negative", "Fig. 4: negative reinforcement in bounded rooms", (
            Panel("greedy", "greedy trajectory after {episodes} episodes ({verdict})",
                  starts=((2.0, 6.5),)),
            Panel("surface", "V(x) near the rooms", region=ROOMS),
            Panel("heatmap", "V(x) near the rooms, heat map", region=ROOMS),
        ), (16, 5.2)),
    ),
    "fig5": Figure(
        "paper-fig5",
        {"basic": {}, "bypass-random": {"bypass": "random"}, "bypass-fixed": {"bypass": "fixed"}},
        "heuristic bypass learns in about 40 episodes",
        {"bypass-random": "~40", "bypass-fixed": "~40"},
        Scene("bypass-random", "Fig. 5: heuristic bypass, random duration", (
            Panel("episode", "first episode, bypassing obstacles", 0, ((1.0, 5.5),)),
            Panel("greedy", "greedy trajectory after {episodes} episodes", 40, ((1.0, 5.5),)),
        ), (11, 5.4)),
    ),
    "fig6": Figure(
        "paper-fig6", GRADUAL, GRADUAL_CLAIM, GRADUAL_PAPER,
        Scene("gradual", "Fig. 6: after gradual learning", FIG6_PANELS, (12, 5.6)),
    ),
    "fig6-thick": Figure(
        "paper-fig6-thick", GRADUAL, "(paper-fig6 with walls 2 sigma thick) " + GRADUAL_CLAIM,
        GRADUAL_PAPER,
        Scene("gradual", "Fig. 6 with walls thicker than the RBF width: after gradual learning",
              FIG6_PANELS, (12, 5.6)),
    ),
    "fig6-traps": Figure(
        "paper-fig6-traps", GRADUAL, "(a second complicated environment, of traps) " + GRADUAL_CLAIM,
        GRADUAL_PAPER,
        Scene("gradual", "Fig. 6, second environment: after gradual learning", (
            Panel("greedy", "greedy trajectories from far starts ({wins}/{n} reach)",
                  starts=((5.0, 9.3), (9.3, 5.0), (5.0, 0.7), (0.8, 0.8), (9.2, 9.2))),
            Panel("heatmap", "V(x) after {episodes} episodes"),
        ), (12, 5.6)),
    ),
}  # fmt: skip


def figure_names(which: str) -> list[str]:
    """``all`` or one figure name, as a list of figure names."""
    if which == "all":
        return list(FIGURES)
    if which not in FIGURES:
        raise ConfigError(f"unknown figure {which!r}: choose {', '.join(FIGURES)} or all")
    return [which]


def variant_config(reading: Reading, figure: str, variant: str) -> Config:
    """A figure's variant under a reading: the reading's fields, then the variant's."""
    return reading.config().replace(**FIGURES[figure].variants[variant])


#: The figures of the final evaluation kept per run: success, path ratios, contacts, clearance.
FINAL_KEYS = (
    "success_rate",
    "path_ratio_median",
    "path_ratio_p90",
    "contacts_per_rollout",
    "clearance_median",
)


def _run_job(job: dict) -> dict:
    """One (reading, figure, variant, seed) run against the criterion, then a full greedy
    evaluation (every start, with clearance) of where it stopped, as plain data."""
    fig = FIGURES[job["figure"]]
    world = load_map(fig.map)
    config = variant_config(load_reading(job["reading"]), job["figure"], job["variant"])
    crit = criterion_from(job["criterion"])
    lenient = lenient_of(crit)
    r = run_to_criterion(world, config, job["seed"], crit, lenient=lenient)
    starts = criterion_starts(world, config, crit)
    traced = job["figure"] in ("fig4", "fig5")  # their quantities read the rollouts' paths
    last = learner_evaluation(r.learner, crit, starts, keep_paths=traced)
    final = _final_of(last)
    untrained = None
    if r.untrained is not None:
        untrained = {"met": r.untrained.met}
        if job["seed"] == 0:
            # the untrained policy's figures from a full evaluation (the run's own check stops
            # early); with init 'target' the initial weights do not depend on the seed
            fresh = TDLearner(world, config, seed=0)
            before = learner_evaluation(fresh, crit, starts, clearance=False)
            untrained.update(_final_of(before))
    return {
        "reading": job["reading"],
        "figure": job["figure"],
        "variant": job["variant"],
        "seed": job["seed"],
        "episodes_to_criterion": r.episodes_to_criterion,
        **({} if lenient is None else {"episodes_to_lenient": r.episodes_to_lenient}),
        "steps_to_criterion": r.steps_to_criterion,
        "episodes": r.episodes,
        "steps": r.steps,
        "seconds": r.seconds,
        "curve": [
            (c.episodes, round(c.success_rate, 4), _round(c.path_ratio_median), c.complete)
            for c in r.curve
        ],
        "untrained": untrained,
        "met_before_learning": r.met_before_learning,
        "final": final,
        "clearance": "body",
        "quantities": _quantities(job, world, config, crit, r, starts, last),
    }


def _quantities(job: dict, world, config: Config, crit: Criterion, r, starts, last) -> dict:
    """The paper's own quantity of the job's figure (protocol.py, "the paper's own
    quantities"), from the run ``r`` and its last full evaluation ``last``."""
    figure = job["figure"]
    learner = r.learner
    if figure == "fig3":
        reflexes = [e.reflexes for e in learner.history]
        return {
            "knows_obstacle": knows_obstacle(reflexes),
            "reflexes_first_10": float(np.mean(reflexes[:10])) if reflexes else None,
        }
    if figure == "fig4":
        return {
            "traps": traps(last, learner.prbf, world, config, crit.eval_seed),
            "doors": door_values(learner.prbf, ROOM_DOORS),
        }
    if figure == "fig5":
        return {
            "traps": traps(last, learner.prbf, world, config, crit.eval_seed),
            # at episode 40, or at the end of a smaller budget
            **_at_episode(
                world, config, job["seed"], crit, starts, min(FIG5_EPISODES, crit.max_episodes)
            ),
        }
    geo = geodesic(world, config.robot_radius)
    history = learner.history
    return {
        "bands": band_success(
            [(e.start_x, e.start_y) for e in history],
            [e.success for e in history],
            geo,
            learner.free.farthest("path"),
        )
    }


def _at_episode(world, config: Config, seed: int, crit: Criterion, starts, episodes: int) -> dict:
    """Fig. 5's quantity: the learner of the run's seed after ``episodes`` training episodes
    (the run's own learner then: its checks do not touch it), measured from the criterion's
    starts as the learning robot (learning and behaviours on, each rollout from those weights)
    and frozen (the criterion's greedy evaluation), with the frozen failures' traps."""
    learner = TDLearner(world, config, seed=seed)
    learner.learn(episodes)
    learning = evaluate(
        world, learner.prbf, config, starts=starts, seed=crit.eval_seed, keep_paths=False,
        clearance=False, optimum=crit.optimum, learning=True,
    )  # fmt: skip
    frozen = learner_evaluation(learner, crit, starts, keep_paths=True, clearance=False)
    return {
        "episodes": episodes,
        "learning": _rates_of(learning),
        "frozen": {
            **_rates_of(frozen),
            "traps": traps(frozen, learner.prbf, world, config, crit.eval_seed),
        },
    }


def _rates_of(ev) -> dict:
    """Success, median and 90th-percentile path ratio (failures as +inf; None when infinite)."""
    return {
        "success_rate": ev.success_rate,
        "path_ratio_median": finite_or_none(ev.path_ratio_quantile(0.5)),
        "path_ratio_p90": finite_or_none(ev.path_ratio_p90),
    }


def _round(v: float | None) -> float | None:
    """A curve's figure to 4 decimals (the curves are most of summary.json)."""
    return None if v is None else round(v, 4)


def _final_of(ev) -> dict:
    """An evaluation's :data:`FINAL_KEYS` (the median with failures as +inf, None when infinite)."""
    final = {k: finite_or_none(getattr(ev, k)) for k in FINAL_KEYS if k != "path_ratio_median"}
    final["path_ratio_median"] = finite_or_none(ev.path_ratio_quantile(0.5))
    return final


def _planner_job(job: dict) -> dict:
    """The map planners' full evaluations from the criterion's starts on one map."""
    world = load_map(job["map"])
    config = load_reading(DEFAULT).config()
    crit = criterion_from(job["criterion"])
    starts = criterion_starts(world, config, crit)
    out = {}
    for name in ("PotentialField", "GeodesicDescent"):
        heading = getattr(mapped, name)(world).heading
        ev = evaluate_planner(world, config, heading, starts, crit.eval_seed, optimum=crit.optimum)
        out[name] = _final_of(ev)
    return {"map": job["map"], "planners": out, "clearance": "body"}


def body_clearance(result: dict) -> dict:
    """A run's or planners' job result with its clearances the body's. A journal written before
    rbfnav measured every clearance from the body (a result without ``"clearance": "body"``)
    holds the centre's distance, the body's plus the robot's radius (0.1 m in every reading):
    it is read as the body's, so that one resumed or re-summarised reads as a new one."""
    if result.get("clearance") == "body":
        return result

    def body(final: dict | None) -> dict | None:
        c = (final or {}).get("clearance_median")
        return final if c is None else {**final, "clearance_median": c - SAFE_RADIUS}  # type: ignore[dict-item]

    out = {**result, "clearance": "body"}
    if "planners" in result:
        out["planners"] = {k: body(v) for k, v in result["planners"].items()}
    else:
        out["final"] = body(result.get("final"))
    return out


# --- the pictures' data ----------------------------------------------------------


def _greedy(learner: TDLearner, start, seed: int = 0) -> dict:
    rng = np.random.default_rng(seed)
    run = Simulation(learner.world, learner.config, learner.prbf).episode(
        start, 0.0, rng, learn=False
    )
    return {"path": run.path.copy(), "success": run.success, "steps": run.steps}


def _illustrate(job: dict) -> dict:
    """The data of one figure's panels (seed 0 of its scene's variant), in the scene's order, as
    arrays, which the journal keeps as lists at full precision (so that a resumed run draws the
    same pictures, pixel for pixel)."""
    fig = FIGURES[job["figure"]]
    scene = fig.scene
    world = load_map(fig.map)
    config = variant_config(load_reading(job["reading"]), job["figure"], scene.variant)
    learner = TDLearner(world, config, seed=0)
    panels = []
    for panel in scene.panels:
        after = job["episodes"] if panel.after is None else panel.after
        learner.learn(max(0, after - learner.episodes_done))
        data: dict[str, Any] = {"episodes": learner.episodes_done}
        if panel.kind == "episode":
            record, path = learner.episode(start=panel.starts[0])
            data.update(
                paths=[path],
                successes=[record.success],
                steps=[record.steps],
                episode=learner.episodes_done,
            )
        elif panel.kind == "greedy":
            runs = [_greedy(learner, start, seed=k) for k, start in enumerate(panel.starts)]
            data.update(
                paths=[r["path"] for r in runs],
                successes=[r["success"] for r in runs],
                steps=[r["steps"] for r in runs],
            )
        else:
            data["weights"] = learner.prbf.weights.copy()
        panels.append(data)
    return {"figure": job["figure"], "reading": job["reading"], "panels": panels}


#: The kinds of the reproduction's jobs and what runs each.
_KINDS = {"illustrate": _illustrate, "planners": _planner_job, "run": _run_job}


def _dispatch(job: dict) -> dict:
    """A pool job: an illustration, the planners of a map, or a run."""
    return _KINDS[job["kind"]](job)


# --- summaries ----------------------------------------------------------------------


def summarise_runs(
    runs: list[dict],
    criterion: Criterion,
    seeds: int,
    readings: list[Reading] | None = None,
    planners: list[dict] | None = None,
) -> dict:
    """The summary.json document: an experiment per (reading, figure, variant), the readings,
    the map planners' evaluations and the claims judged under every reading."""
    readings = readings or [load_reading(DEFAULT)]
    figures = dict.fromkeys(r["figure"] for r in runs)
    experiments = [
        _experiment(reading, name, variant, rs)
        for reading in readings
        for name in figures
        for variant in FIGURES[name].variants
        if (rs := _runs_of(runs, reading.name, name, variant))
    ]
    by_map = {(p["map"], name): ev for p in planners or [] for name, ev in p["planners"].items()}
    return {
        "criterion": criterion.to_dict(),
        "seeds": seeds,
        "readings": {
            r.name: {
                "summary": r.summary,
                "choice": r.choice,
                "based_on": r.based_on,
                "fields": r.fields,
            }
            for r in readings
        },
        "experiments": experiments,
        "planners": [{"map": m, "planner": name, **ev} for (m, name), ev in sorted(by_map.items())],
        "claims": judge_claims(experiments, by_map, [r.name for r in readings]),
    }


def _runs_of(runs: list[dict], reading: str, figure: str, variant: str) -> list[dict]:
    """The runs of one (reading, figure, variant), by seed."""
    return sorted(
        (
            r
            for r in runs
            if r["figure"] == figure
            and r["variant"] == variant
            and r.get("reading", DEFAULT) == reading
        ),
        key=lambda r: r["seed"],
    )


def _experiment(reading: Reading, name: str, variant: str, rs: list[dict]) -> dict:
    """summary.json's entry of one (reading, figure, variant) over its runs ``rs``."""
    fig = FIGURES[name]
    eps = [r["episodes_to_criterion"] for r in rs]
    stats = summarise(eps)
    steps = summarise([r["steps_to_criterion"] for r in rs])
    last_rate = [r["curve"][-1][1] for r in rs if r["curve"]]
    last_ratio = [r["curve"][-1][2] for r in rs if r["curve"] and r["curve"][-1][2] is not None]
    return {
        "reading": reading.name,
        "figure": name,
        "map": fig.map,
        "variant": variant,
        "seeds": len(rs),
        "episodes_to_criterion": eps,
        "steps_to_criterion": [r["steps_to_criterion"] for r in rs],
        "median_episodes": stats["median"],
        "q1_episodes": stats["q1"],
        "q3_episodes": stats["q3"],
        "reached_fraction": stats["reached_fraction"],
        "median_steps": steps["median"],
        "last_success_rate": float(np.median(last_rate)) if last_rate else None,
        "last_path_ratio": float(np.median(last_ratio)) if last_ratio else None,
        "paper": fig.paper_episodes.get(variant, ""),
        "config": variant_config(reading, name, variant).to_dict(),
        "seconds": float(sum(r["seconds"] for r in rs)),
        "untrained": _untrained(rs),
        "met_before_learning": sum(bool(r.get("met_before_learning")) for r in rs),
        "final": _final_medians(rs),
        "final_success_rates": [(r.get("final") or {}).get("success_rate") for r in rs],
        "quantities": [r.get("quantities") for r in rs],
        "lenient": _lenient(rs),
    }


def _lenient(runs: list[dict]) -> dict | None:
    """The runs under the lenient criterion (protocol.LENIENT): episodes to it per seed (0 when
    met before learning), their median and reached fraction; None when it was not checked."""
    if not all("episodes_to_lenient" in r for r in runs):
        return None
    eps = [r["episodes_to_lenient"] for r in runs]
    stats = summarise(eps)
    return {
        "episodes_to_criterion": eps,
        "median_episodes": stats["median"],
        "reached_fraction": stats["reached_fraction"],
        "met_before_learning": sum(e == 0 for e in eps),
    }


def _final_medians(runs: list[dict]) -> dict | None:
    """Medians over seeds of the runs' final evaluations (an infinite value sorts last)."""
    finals = [r["final"] for r in runs if r.get("final")]
    if not finals:
        return None
    return {key: median_none_as_inf([f[key] for f in finals]) for key in FINAL_KEYS}


def _untrained(runs: list[dict]) -> dict | None:
    """The evaluation before training: the figures of seed 0's full evaluation (success rate,
    median and 90th-percentile path ratio with failures as +inf, None when infinite) and whether
    every seed met the criterion untrained (None when the criterion does not evaluate untrained)."""
    us = [r["untrained"] for r in runs if r.get("untrained") is not None]
    if not us:
        return None
    full = next((u for u in us if "success_rate" in u), {})
    return {
        "success_rate": full.get("success_rate"),
        "path_ratio_median": full.get("path_ratio_median"),
        "path_ratio_p90": full.get("path_ratio_p90"),
        "met": all(u["met"] for u in us),
        "seeds": len(us),
    }


def summary_markdown(summary: dict, command: str) -> str:
    """The summary as readable tables: the runs, before training, the final evaluations, the map
    planners, and the claims under every reading."""
    lines = [
        "# Reproduction summary",
        "",
        f"Made by `{command}`.",
        "",
        _criterion_text(summary["criterion"]),
        "",
        "Readings (each a shipped file of Config fields, `rbfnav reproduce --list-readings`):",
        "",
    ]
    lines += [f"- **{name}**: {r['summary']}" for name, r in summary.get("readings", {}).items()]
    lines += _runs_table(summary["experiments"])
    lines += _untrained_table(summary["experiments"])
    clearance = summary.get("clearance", "centre")
    lines += _final_table(summary["experiments"], clearance)
    lines += _planners_table(summary.get("planners", []), clearance)
    lines += _traps_table(summary["experiments"])
    lines += [
        "",
        "*last success* and *last path ratio*: medians over seeds of each run's last evaluation "
        "(at the criterion, or after the last episode). An evaluation that stopped early, once the "
        "criterion could no longer be met, gives the success rate of the rollouts it ran (under "
        "v2, a rollout stopped once its path passed 1.5 times its geodesic counts as not reached).",
        "",
        "## Claims of the paper",
        "",
    ]
    for claim in summary.get("claims", []):
        lines += _claim_section(claim)
    return "\n".join(lines).rstrip("\n") + "\n"


def _criterion_text(c: dict) -> str:
    """The criterion the runs were judged by, in words."""
    p90 = c.get("path_ratio_p90")
    return (
        f"Criterion {c.get('name', 'v1')}: greedy evaluation every {c['eval_every']} episodes "
        f"from {c['eval_starts']} seeded {c.get('starts', 'uniform')} starts; learned when the "
        f"success rate is >= {c['success_rate']} and the median path ratio <= "
        f"{c['path_ratio_median']}"
        + (f" (failures as +inf) and its 90th percentile <= {p90}" if p90 is not None else "")
        + f"; runs that have not met it after {c['max_episodes']} episodes count as not reached "
        "(and sort last in the quartiles)"
        + (
            "; every run is also evaluated before training, and one that meets the criterion "
            "then counts as *met before learning*, not as learned."
            if c.get("untrained")
            else "."
        )
    )


def _runs_table(exps: list[dict]) -> list[str]:
    head = ["reading", "figure", "variant", "seeds", "reached", "median episodes", "IQR episodes"]
    head += ["median steps", "last success", "last path ratio", "paper"]
    rows = [
        [
            *_who(e),
            str(e["seeds"]),
            report.fixed(e["reached_fraction"]),
            report.episodes(e["median_episodes"]),
            f"{report.episodes(e['q1_episodes'])} to {report.episodes(e['q3_episodes'])}",
            report.episodes(e["median_steps"]),
            report.fixed(e["last_success_rate"]),
            report.fixed(e["last_path_ratio"]),
            e["paper"],
        ]
        for e in exps
    ]
    return ["", *report.table(head, rows)]


def _who(e: dict) -> list[str]:
    return [e.get("reading", DEFAULT), e["figure"], e["variant"]]


def _untrained_table(exps: list[dict]) -> list[str]:
    before = [e for e in exps if e.get("untrained")]
    if not before:
        return []
    head = ["reading", "figure", "variant", "success", "median path ratio", "p90 path ratio"]
    head += ["meets the criterion", "runs met before learning"]
    rows = [
        [
            *_who(e),
            report.fixed(u["success_rate"]),
            report.or_inf(u["path_ratio_median"]),
            report.or_inf(u["path_ratio_p90"]),
            "yes" if u["met"] else "no",
            f"{e['met_before_learning']} of {e['seeds']}",
        ]
        for e in before
        if (u := e["untrained"])
    ]
    return [
        "",
        "Before training (the untrained learner: a full evaluation of seed 0, whose initial "
        "weights are every seed's under init 'target'; path ratios with failures as inf):",
        "",
        *report.table(head, rows),
    ]


def _evaluation_cells(f: dict) -> list[str]:
    """Success, path ratios, contacts and clearance of a final evaluation, as cells."""
    return [
        report.fixed(f["success_rate"]),
        report.or_inf(f["path_ratio_median"]),
        report.or_inf(f["path_ratio_p90"]),
        report.fixed(f["contacts_per_rollout"]),
        report.fixed(f["clearance_median"], 3),
    ]


def _evaluation_head(clearance: str) -> list[str]:
    """The final evaluation's column names; ``clearance``: what its clearance measures, "body"
    (every summary since clearances were the body's) or "centre" (a summary.json from before)."""
    last = f"median least clearance, {clearance} to obstacle (m)"
    return ["success", "median path ratio", "p90 path ratio", "contacts per rollout", last]


def _final_table(exps: list[dict], clearance: str) -> list[str]:
    final = [e for e in exps if e.get("final")]
    if not final:
        return []
    rows = [[*_who(e), *_evaluation_cells(e["final"])] for e in final]
    return [
        "",
        "Where the runs stopped (a full greedy evaluation from every start at the criterion "
        "or after the last episode, medians over seeds; path ratios with failures as inf):",
        "",
        *report.table(["reading", "figure", "variant", *_evaluation_head(clearance)], rows),
    ]


def _traps_table(exps: list[dict]) -> list[str]:
    """The trap counts of Figs. 4 and 5 (protocol.traps), summed over seeds: the failed frozen
    rollouts, those whose tail circles one point, and the traps among them."""
    rows = []
    for e in exps:
        for when, get in (("end", lambda q: q.get("traps")),
                          ("episode 40", lambda q: (q.get("frozen") or {}).get("traps"))):  # fmt: skip
            counts = [get(q) for q in e.get("quantities") or [] if q]
            counts = [c for c in counts if c]
            if not counts:
                continue
            total = {k: sum(c[k] for c in counts) for k in ("rollouts", "failures", "circling")}
            traps = sum(c["traps"] for c in counts)
            rows.append([*_who(e), when, str(total["rollouts"]), str(total["failures"]),
                         str(total["circling"]), str(traps)])  # fmt: skip
    if not rows:
        return []
    head = ["reading", "figure", "variant", "evaluated at", "rollouts", "failures", "circling"]
    return [
        "",
        "Traps (failed frozen rollouts whose last 2,000 steps circle a local maximum of V with at "
        "most 1 contact; protocol.traps), summed over seeds:",
        "",
        *report.table([*head, "traps"], rows),
    ]


def _planners_table(planners: list[dict], clearance: str) -> list[str]:
    if not planners:
        return []
    rows = [[p["map"], p["planner"], *_evaluation_cells(p)] for p in planners]
    return [
        "",
        "Planners that know the map, from the same starts with the same robot:",
        "",
        *report.table(["map", "planner", *_evaluation_head(clearance)], rows),
    ]


def _claim_section(claim: dict) -> list[str]:
    """One claim of the paper: its verdict under every reading, then its effect sizes."""
    yes_no = {True: "yes", False: "no", None: report.MISSING}
    lenient = claim.get("verdict_lenient", "not judged")
    rows = []
    for reading, j in claim["readings"].items():
        jl = j.get("lenient") or {"holds": None, "evidence": "not checked"}
        rows.append(
            [reading, yes_no[j["holds"]], j["evidence"], yes_no[jl["holds"]], jl["evidence"]]
        )
    head = ["reading", "holds", "the figures", "holds (lenient)", "the figures (lenient)"]
    lines = [
        f"### {claim['claim']}: {claim['verdict']}",
        "",
        f"The paper: {claim['text']}. The rule: {claim['rule']}. Under the lenient criterion "
        f"(success >= {LENIENT.success_rate}, median <= {LENIENT.path_ratio_median}, "
        f"p90 <= {LENIENT.path_ratio_p90}, the same starts; reported, not counted): "
        f"{lenient}.",
        "",
        *report.table(head, rows),
        "",
    ]
    effects = [
        [r, e["name"], format_effect(e), e["paper_text"]]
        for r, j in claim["readings"].items()
        for e in j.get("effects", [])
    ]
    if effects:
        lines += [
            "How large the effect is (95% bootstrap interval over seeds):",
            "",
            *report.table(["reading", "effect", "here [95% CI]", "the paper"], effects),
            "",
        ]
    return lines + _quantity_section(claim)


def _quantity_section(claim: dict) -> list[str]:
    """A claim judged by the paper's own quantity: the verdict under every reading, then the
    quantities with their intervals."""
    judged = {r: j["quantity"] for r, j in claim["readings"].items() if "quantity" in j}
    if not judged:
        return []
    yes_no = {True: "yes", False: "no", None: report.MISSING}
    rows = [[r, yes_no[q["holds"]], q["evidence"]] for r, q in judged.items()]
    values = [
        [r, e["name"], format_effect(e), e["paper_text"]]
        for r, q in judged.items()
        for e in q.get("effects", [])
    ]
    lines = [
        f"By the paper's own quantity: {claim.get('verdict_quantity', 'not judged')}. The rule: "
        f"{claim.get('quantity_rule', '')}.",
        "",
        *report.table(["reading", "holds", "the figures"], rows),
        "",
    ]
    if values:
        lines += [
            "The paper's quantities (95% bootstrap interval over seeds):",
            "",
            *report.table(["reading", "quantity", "here [95% CI]", "the paper"], values),
            "",
        ]
    return lines


def jobs_of(
    names: list[str], readings: list[Reading], seeds: int, criterion: Criterion
) -> list[dict]:
    """The reproduction's jobs: an illustration per (reading, figure), the map planners of the
    safety claim's maps, and a run per (reading, figure, variant, seed); each names its kind."""
    crit = criterion.to_dict()
    illustrated = min(criterion.max_episodes, 300)
    jobs: list[dict] = [
        {"kind": "illustrate", "figure": n, "episodes": illustrated, "reading": r.name}
        for r in readings
        for n in names
    ]
    safe_maps = dict.fromkeys(FIGURES[f].map for f, _ in SAFE_RUNS if f in names)
    jobs += [{"kind": "planners", "map": m, "criterion": crit} for m in safe_maps]
    jobs += [
        {"kind": "run", "figure": n, "variant": v, "seed": s, "criterion": crit, "reading": r.name}
        for r in readings
        for n in names
        for v in FIGURES[n].variants
        for s in range(seeds)
    ]
    return jobs


def reproduction_study(
    names: list[str], readings: list[Reading], seeds: int, criterion: Criterion
) -> Study:
    """The reproduction of the figures ``names`` under ``readings`` as a
    :class:`~rbfnav.experiments.study.Study` (see :func:`jobs_of`)."""
    if seeds < 1:
        raise ConfigError(f"must be >= 1, got {seeds}", field="--seeds")
    jobs = jobs_of(names, readings, seeds, criterion)
    return Study("reproduction", jobs, _dispatch, desc="reproducing", cost=_expected_cost)


def reproduce(
    which: str,
    out: str | Path,
    *,
    seeds: int = 20,
    reading: str = DEFAULT,
    n_jobs: int | None = None,
    backend: str = "local",
    address: str | None = None,
    criterion: Criterion | None = None,
    progress_bar: bool = True,
    command: str = "rbfnav reproduce",
    resume: bool = False,
    options: dict | None = None,
) -> dict:
    """Run the figures' experiments under one reading (or ``all``) and write the summaries,
    the claims' verdicts and the pictures into ``out``.

    Each finished job is written to ``out/jobs.jsonl`` as it lands; ``resume`` runs only the
    jobs it lacks (:mod:`rbfnav.experiments.study`).
    """
    criterion = criterion or CRITERIA["v2"]
    readings = reading_list(reading)
    study = reproduction_study(figure_names(which), readings, seeds, criterion)
    study = replace(study, options=options)
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise ConfigError("exists and is not a folder", source=str(out))
    t0 = time.perf_counter()
    rows = run_study(
        study,
        out,
        resume=resume,
        backend=backend,
        n_jobs=n_jobs,
        address=address,
        progress_bar=progress_bar,
    )
    kinds = [job["kind"] for job in study.jobs]
    of = {kind: [r for k, r in zip(kinds, rows, strict=True) if k == kind] for kind in _KINDS}
    runs = [body_clearance(r) for r in of["run"]]
    planners = [body_clearance(r) for r in of["planners"]]
    summary = summarise_runs(runs, criterion, seeds, readings, planners)
    summary["clearance"] = "body"  # what every clearance in it measures (summary_markdown)
    summary["seconds"] = time.perf_counter() - t0
    keys = ("reading", "figure", "variant", "seed", "episodes", "steps", "seconds", "curve")
    summary["runs"] = [{k: r[k] for k in keys} for r in runs]
    suffix = {r.name: "" if len(readings) == 1 else f"-{r.name}" for r in readings}
    _write_pictures(out, of["illustrate"], suffix)
    _write_curves(out, runs, readings, criterion, suffix)
    _write_quantities(out, summary["claims"])
    # compact: a reproduction under every reading holds thousands of runs' curves
    text = json.dumps(summary, separators=(",", ":"))
    atomic_write(out / "summary.json", lambda f: f.write(text.encode()))
    atomic_write(out / "summary.md", lambda f: f.write(summary_markdown(summary, command).encode()))
    return summary


#: The picture of each claim's own quantity across readings (``quantity-CLAIM.png``): its
#: title, the y axis, the series (label, the quantity's name in summary.json), a log axis, and
#: the rule's threshold.
_FIG6_BANDS = (
    ("gradual", "gradual: training success at ~500 episodes, far starts"),
    ("basic", "basic: training success at ~500 episodes, far starts"),
)
QUANTITY_PLOTS: dict[str, tuple[str, str, tuple[tuple[str, str], ...], bool, float | None]] = {
    "fig3": ("Fig. 3: episodes until the learning robot knows the obstacle",
             "episodes (mean reflexes over 10 stay <= 1)",
             (("basic", "knows the obstacle: basic"),
              ("negative", "knows the obstacle: negative")), True, 10.0),
    "fig4": ("Fig. 4: traps in the rooms, against basic",
             "share of rollouts trapped, minus basic's",
             (("negative", "trap rate of negative minus basic's"),
              ("negative+stuck", "trap rate of negative+stuck minus basic's")), False, 0.1),
    "fig5": ("Fig. 5: the learning robot after 40 episodes",
             "median path ratio (failures as inf)",
             (("bypass-random, learning", "bypass-random at episode 40, the learning robot: "
               "median path ratio"),
              ("bypass-fixed, learning", "bypass-fixed at episode 40, the learning robot: "
               "median path ratio"),
              ("bypass-random, frozen", "bypass-random at episode 40, frozen: median path ratio"),
              ("bypass-fixed, frozen", "bypass-fixed at episode 40, frozen: median path ratio")),
             False, 1.5),
    "fig6": ("Fig. 6 (paper-fig6): training success from far starts at ~500 episodes",
             "training success, far third by path", _FIG6_BANDS, False, 0.5),
    "fig6-thick": ("Fig. 6 (paper-fig6-thick): training success from far starts at ~500 "
                   "episodes", "training success, far third by path", _FIG6_BANDS, False, 0.5),
    "fig6-traps": ("Fig. 6 (paper-fig6-traps): training success from far starts at ~500 "
                   "episodes", "training success, far third by path", _FIG6_BANDS, False, 0.5),
}  # fmt: skip


def _as_float(v: float | str) -> float:
    return {"inf": math.inf, "-inf": -math.inf, "undefined": math.nan}.get(v, v)  # type: ignore[arg-type]


def quantity_series(claim: dict, names: tuple[tuple[str, str], ...]) -> dict[str, list]:
    """A claim's quantities ``names`` (label, name) as (reading, value, low, high) per reading
    that has them, for :func:`rbfnav.viz.plotting.quantity_figure`."""
    series: dict[str, list] = {label: [] for label, _ in names}
    for reading, j in claim["readings"].items():
        found = {e["name"]: e for e in (j.get("quantity") or {}).get("effects", [])}
        for label, name in names:
            e = found.get(name)
            if e is not None and "value" in e:
                lo, hi = e["ci95"]
                series[label].append((reading, _as_float(e["value"]), _as_float(lo), _as_float(hi)))
    return series


def _write_quantities(out: Path, claims: list[dict]) -> None:
    """A picture per claim of its own quantity across the readings."""
    from ..viz import plotting

    for claim in claims:
        spec = QUANTITY_PLOTS.get(claim["claim"])
        if spec is None:
            continue
        title, ylabel, names, log, line = spec
        series = quantity_series(claim, names)
        if not any(series.values()):
            continue
        picture = plotting.quantity_figure(title, series, ylabel, log=log, line=line)
        plotting.save_figure(picture, out / f"quantity-{claim['claim']}.png")


def _write_pictures(out: Path, pictures: list[dict], suffix: dict[str, str]) -> None:
    """One picture per illustrated (reading, figure), in the paper's style."""
    from ..viz import plotting

    for pic in pictures:
        fig = FIGURES[pic["figure"]]
        world = load_map(fig.map)
        config = load_reading(pic["reading"]).config()
        models = []
        for data in pic["panels"]:
            model = None
            if "weights" in data:
                prbf = PRBF.for_world(world, config, np.random.default_rng(0))
                prbf.weights[:] = data["weights"]
                model = Model(world, config, prbf)
            models.append(model)
        picture = plotting.reproduction_figure(fig.scene, pic["panels"], world, models)
        plotting.save_figure(picture, out / f"{pic['figure']}{suffix[pic['reading']]}.png")


def _write_curves(
    out: Path,
    runs: list[dict],
    readings: list[Reading],
    criterion: Criterion,
    suffix: dict[str, str],
) -> None:
    """The learning curves of every (figure, variant), one picture per reading."""
    from ..viz import plotting

    for r in readings:
        curves: dict[tuple[str, str], list] = {}
        for run in runs:
            if run["reading"] == r.name:
                curves.setdefault((run["figure"], run["variant"]), []).append(run["curve"])
        picture = plotting.learning_curves(curves, criterion)
        plotting.save_figure(picture, out / f"learning_curve{suffix[r.name]}.png")


#: How long a figure's runs take, roughly (paper-fig3's = 1).
_COST = {"fig3": 1.0, "fig4": 3.0, "fig5": 2.0, "fig6": 4.0, "fig6-thick": 4.0, "fig6-traps": 4.0}


def _expected_cost(job: dict) -> float:
    """A rough guess of a job's length, to start the longest first."""
    kind = job["kind"]
    if kind == "planners":
        return 0.5
    heavy = _COST[job["figure"]]
    return heavy * (0.5 if kind == "run" and job["variant"] == "gradual" else 1.0)
