"""The peers benchmark: deep-RL agents, planners and our learner, on one criterion and one robot.

Every contender is judged by the project's criterion
(:class:`rbfnav.experiments.protocol.Criterion`, v2: the same 100 seeded
blocked starts, the body's geodesic, failures as +inf, success rate >= 0.95,
median path ratio <= 1.2 and 90th percentile <= 1.5), checked while it learns
until it meets it, and the benchmark reports what it spent until then
(episodes, environment steps, metres driven), its first trip (the first
training episode, from the same blocked start per seed for every
contender), full evaluations after 1, 3, 10 and 30 training episodes, and
its wall time per decision:

* Stable-Baselines3's PPO, SAC and DQN on ``rbfnav/Navigation-v0`` and
  ``rbfnav/NavigationDiscrete-v0`` (:class:`SB3Peer`), SAC also with the
  ring's readings in its observation, at SB3's defaults and with RL Zoo's
  tuned hyperparameters, checked every ``sb3_eval_every`` environment steps;
* the paper's learner, its improvements and the ``fast`` preset
  (:class:`OurLearner`), checked every ``eval_every`` episodes, its steps
  counted as learning steps (one learning step is one environment step);
* the freespace replanner (:class:`MapFreePlanner`, D* Lite's behaviour,
  memory kept across episodes) and TangentBug (:class:`MemorylessPlanner`),
  with the same robot and ring as the preset;
* geodesic descent and the potential field (:class:`MapBaseline`), which know
  the map, and the untrained learner (:class:`Untrained`): one evaluation.

``run_peers`` writes one JSON file per (map, contender, seed) into
``OUT/runs/`` and reuses a file whose settings match, then ``summary.json``
and ``summary.md``. Adding a contender is one entry in :func:`default_contenders`
(or ``--ours NAME=CONFIG.yaml`` on the command line).
"""

from .contenders import (
    PPO_DQN_BUDGET,
    SAC_BUDGET,
    ZOO_SAC_MOUNTAINCAR,
    Contender,
    MapBaseline,
    MapFreePlanner,
    MemorylessPlanner,
    OurLearner,
    SB3Peer,
    Trip,
    Untrained,
    default_contenders,
    parse_ours,
    planner_evaluation,
    planner_policy,
    ring_view,
)
from .evaluator import EnvEvaluator, Policy, body_geodesic
from .report import summarise_peers, summary_markdown
from .results import FIRST_TRIP, PeerRun, PeerSettings, checkpoint, curve_entry
from .runner import FORMAT, MapEntry, check_selection, resolve_maps, run_path, run_peers

__all__ = [
    "FIRST_TRIP",
    "FORMAT",
    "PPO_DQN_BUDGET",
    "SAC_BUDGET",
    "ZOO_SAC_MOUNTAINCAR",
    "Contender",
    "EnvEvaluator",
    "MapBaseline",
    "MapEntry",
    "MapFreePlanner",
    "MemorylessPlanner",
    "OurLearner",
    "PeerRun",
    "PeerSettings",
    "Policy",
    "SB3Peer",
    "Trip",
    "Untrained",
    "body_geodesic",
    "check_selection",
    "checkpoint",
    "curve_entry",
    "default_contenders",
    "parse_ours",
    "planner_evaluation",
    "planner_policy",
    "resolve_maps",
    "ring_view",
    "run_path",
    "run_peers",
    "summarise_peers",
    "summary_markdown",
]
