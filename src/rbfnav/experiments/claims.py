"""The paper's claims, each with the rule that decides whether a reproduction supports it.

The rules were written down before the runs they judge (docs/reproduction.md
quotes them) and are the same for every reading. A rule reads one reading's
experiments (``summary.json``'s, keyed by (figure, variant)) and the map
planners' evaluations, and gives a :class:`Judgement`: whether the claim
holds (None when the runs it needs are missing), and the figures behind it.
A claim's verdict over several readings is "reproduced" (it holds under
every reading of the paper), "reproduced under readings ..." or "not
reproduced under any reading"; the ``defaults`` reading, the library's own
defaults, and ``grid-dip``, the paper reading before the correction of V at
the target, are reported but not counted.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np

from .effects import at40, band, effects_of, per_seed, quantities_of, trap_rate, trap_share

Experiments = dict[tuple[str, str], dict[str, Any]]
"""One reading's experiments by (figure, variant)."""
Planners = dict[tuple[str, str], dict[str, Any]]
"""The map planners' full evaluations by (map, planner), as :meth:`Evaluation.summary` gives."""

#: Readings reported but not counted: the library's defaults, and the paper reading with the dip
#: at the target that the correction removed (kept to make the published tables again).
NOT_A_READING = ("defaults", "grid-dip")


class Judgement(NamedTuple):
    """Whether a claim holds under one reading, and why."""

    holds: bool | None
    """None: the experiments the rule needs were not run."""
    evidence: str


@dataclass(frozen=True)
class Claim:
    """One claim of the paper and its rule."""

    name: str
    text: str
    """The paper's words."""
    rule: str
    """The rule, in words (as docs/reproduction.md quotes it)."""
    judge: Callable[[Experiments, Planners], Judgement]
    quantity: str = ""
    """The rule on the paper's own quantity (protocol.py), in words; empty: the rule above is
    already on the figure's quantity."""
    judge_quantity: Callable[[Experiments], Judgement] | None = None


def _episodes(e: dict) -> float:
    """Median episodes to the criterion; a median among unreached runs counts as +inf."""
    m = e["median_episodes"]
    return float("inf") if m is None else float(m)


def _final(e: dict, key: str) -> float | None:
    return (e.get("final") or {}).get(key)


def _fmt_ep(e: dict) -> str:
    m = e["median_episodes"]
    med = "not reached" if m is None else f"{m:g}"
    return f"median {med} episodes, reached by {e['reached_fraction']:.2f} of seeds"


def _need(exps: Experiments, *keys: tuple[str, str]) -> list[dict] | None:
    found = [exps.get(k) for k in keys]
    return None if any(f is None for f in found) else found  # type: ignore[return-value]


def _missing(*keys: tuple[str, str]) -> Judgement:
    return Judgement(None, "not run: " + ", ".join("/".join(k) for k in keys))


def _fig3(exps: Experiments, _planners: Planners) -> Judgement:
    keys = (("fig3", "basic"), ("fig3", "negative"))
    found = _need(exps, *keys)
    if found is None:
        return _missing(*keys)
    basic, negative = found
    if negative["met_before_learning"] or basic["met_before_learning"]:
        return Judgement(None, "met before learning: nothing was learned")
    holds = negative["reached_fraction"] >= 0.5 and _episodes(basic) >= 5.0 * _episodes(negative)
    ratio = ""
    if math.isfinite(_episodes(negative)):
        ratio = f"; basic / negative = {_episodes(basic) / max(_episodes(negative), 1.0):.3g}"
    return Judgement(holds, f"negative {_fmt_ep(negative)}; basic {_fmt_ep(basic)}{ratio}")


def _fig4(exps: Experiments, _planners: Planners) -> Judgement:
    keys = (("fig4", "basic"), ("fig4", "negative"), ("fig4", "negative+stuck"))
    found = _need(exps, *keys)
    if found is None:
        return _missing(*keys)
    rates = [_final(e, "success_rate") for e in found]
    if any(r is None for r in rates):
        return Judgement(None, "no final evaluation")
    basic, negative, stuck = rates
    holds = negative <= basic - 0.1 and stuck <= basic - 0.1
    return Judgement(
        holds,
        f"final success: basic {basic:.2f}, negative {negative:.2f}, negative+stuck {stuck:.2f}",
    )


def _fig5(exps: Experiments, _planners: Planners) -> Judgement:
    keys = (("fig5", "bypass-random"), ("fig5", "bypass-fixed"))
    found = _need(exps, *keys)
    if found is None:
        return _missing(*keys)
    ok = [e["reached_fraction"] >= 0.5 and _episodes(e) <= 100 for e in found]
    return Judgement(
        any(ok), f"bypass-random {_fmt_ep(found[0])}; bypass-fixed {_fmt_ep(found[1])}"
    )


def _gradual(figure: str) -> Callable[[Experiments, Planners], Judgement]:
    def judge(exps: Experiments, _planners: Planners) -> Judgement:
        keys = ((figure, "basic"), (figure, "gradual"))
        found = _need(exps, *keys)
        if found is None:
            return _missing(*keys)
        basic, gradual = found
        holds = gradual["reached_fraction"] >= 0.5 and basic["reached_fraction"] <= 0.1
        return Judgement(holds, f"gradual {_fmt_ep(gradual)}; basic {_fmt_ep(basic)}")

    return judge


def _med(e: dict, get, missing: float) -> float:
    """The median over seeds of a run quantity (NaN when no seed has it)."""
    a = per_seed(e, get, missing)
    a = a[~np.isnan(a)]
    return float(np.median(a)) if a.size else math.nan


def _fmt(v: float) -> str:
    return "n/a" if math.isnan(v) else f"{v:.3g}"


def _needq(exps: Experiments, *keys: tuple[str, str]) -> list[dict] | Judgement:
    """The experiments ``keys`` with their quantities, or the Judgement that they are missing."""
    found = _need(exps, *keys)
    if found is None:
        return _missing(*keys)
    if any(not any(q is not None for q in e.get("quantities") or []) for e in found):
        return Judgement(None, "the runs have no quantities (made before they were measured)")
    return found


def _fig3_quantity(exps: Experiments) -> Judgement:
    found = _needq(exps, ("fig3", "basic"), ("fig3", "negative"))
    if isinstance(found, Judgement):
        return found
    knows = [per_seed(e, lambda q: q["knows_obstacle"], math.inf) for e in found]
    b, n = (float(np.median(k)) for k in knows)
    share = float(np.isfinite(knows[1]).mean())
    # counted from one episode: a robot that never meets the obstacle knows it at 0 as well
    # a finite median: half the seeds never knowing it is no speed-up, even over basic's inf
    holds = share >= 0.5 and math.isfinite(n) and b >= 5.0 * max(n, 1.0)
    ratio = b / max(n, 1.0) if math.isfinite(n) else math.nan
    return Judgement(
        holds,
        f"knows the obstacle after a median of {_fmt(n)} episodes (negative, {share:.2f} of "
        f"seeds) against {_fmt(b)} (basic): basic / negative = {_fmt(ratio)}",
    )


def _fig4_quantity(exps: Experiments) -> Judgement:
    found = _needq(exps, ("fig4", "basic"), ("fig4", "negative"), ("fig4", "negative+stuck"))
    if isinstance(found, Judgement):
        return found
    rates = [_med(e, trap_rate, math.nan) for e in found]
    shares = [_med(e, trap_share, math.nan) for e in found]
    basic = rates[0]
    holds = all(
        r >= basic + 0.1 and not math.isnan(sh) and sh >= 0.5
        for r, sh in zip(rates[1:], shares[1:], strict=True)
    )
    names = ("basic", "negative", "negative+stuck")
    parts = [
        f"{name} {_fmt(r)} of rollouts trapped ({_fmt(sh)} of its failures)"
        for name, r, sh in zip(names, rates, shares, strict=True)
    ]
    return Judgement(holds, "; ".join(parts))


def _fig5_quantity(exps: Experiments) -> Judgement:
    found = _needq(exps, ("fig5", "bypass-random"), ("fig5", "bypass-fixed"))
    if isinstance(found, Judgement):
        return found
    ok, parts = [], []
    for name, e in zip(("bypass-random", "bypass-fixed"), found, strict=True):
        success = _med(e, at40("learning", "success_rate"), math.nan)
        ratio = _med(e, at40("learning", "path_ratio_median"), math.inf)
        ok.append(success >= 0.9 and ratio <= 1.5)
        parts.append(f"{name}: success {_fmt(success)}, median path ratio {_fmt(ratio)}")
    return Judgement(any(ok), "the learning robot at episode 40: " + "; ".join(parts))


def _gradual_quantity(figure: str) -> Callable[[Experiments], Judgement]:
    def judge(exps: Experiments) -> Judgement:
        found = _needq(exps, (figure, "basic"), (figure, "gradual"))
        if isinstance(found, Judgement):
            return found
        basic, gradual = (_med(e, band("far"), math.nan) for e in found)
        holds = not math.isnan(gradual + basic) and gradual >= 0.5 and basic <= 0.1
        return Judgement(
            holds,
            f"training success from far starts at ~500 episodes: gradual {_fmt(gradual)}, "
            f"basic {_fmt(basic)}",
        )

    return judge


#: The learners whose trajectories the conclusion describes (Figs. 5 and 6).
SAFE_RUNS = (("fig5", "bypass-random"), ("fig6", "gradual"), ("fig6-traps", "gradual"))
#: The robot's radius in every reading (metres). The safety rule was set, before the runs of
#: 2026-12, on the centre's distance, which is the body's clearance plus this radius:
#: c + r >= 0.75 (c_PF + r), stated on the body's clearance as c >= 0.75 c_PF - 0.25 r.
SAFE_RADIUS = 0.1


def _safe(exps: Experiments, planners: Planners) -> Judgement:
    parts, verdicts = [], []
    for key in SAFE_RUNS:
        e = exps.get(key)
        if e is None or not e.get("final"):
            continue
        pf = planners.get((e["map"], "PotentialField"))
        if pf is None:
            continue
        contacts = _final(e, "contacts_per_rollout")
        clear = _final(e, "clearance_median")
        ok = contacts <= 0.5 and clear >= 0.75 * pf["clearance_median"] - 0.25 * SAFE_RADIUS
        verdicts.append(ok)
        parts.append(
            f"{'/'.join(key)}: contacts {contacts:.2f} per rollout, median least clearance "
            f"{clear:.3f} m (PotentialField {pf['clearance_median']:.3f} m)"
        )
    if not verdicts:
        return _missing(*SAFE_RUNS)
    return Judgement(all(verdicts), "; ".join(parts))


CLAIMS: tuple[Claim, ...] = (
    Claim(
        "fig3",
        "negative reinforcement learns in about 50 episodes; without it about 500 (10 times longer)",
        "negative reaches the criterion in at least half of the seeds, and the median episodes of "
        "basic (unreached = infinite) are at least 5 times negative's",
        _fig3,
        "negative knows the obstacle (its mean reflexes over 10 training episodes stay <= 1 from "
        "then on) in at least half of the seeds, and basic's median episodes until it knows it "
        "(never = infinite) are at least 5 times negative's",
        _fig3_quantity,
    ),
    Claim(
        "fig4",
        "in bounded rooms negative reinforcement creates local maxima that trap the robot; the "
        "stuck check helps only for a moment",
        "the final greedy success rate (median over seeds) of negative and of negative+stuck are "
        "both at least 0.10 below basic's",
        _fig4,
        "the median shares of frozen rollouts that are traps (circling a local maximum of V with "
        "<= 1 contact) of negative and of negative+stuck are each at least 0.10 above basic's, "
        "and traps are at least half of each one's failed rollouts (median over seeds)",
        _fig4_quantity,
    ),
    Claim(
        "fig5",
        "heuristic bypass learns in about 40 episodes",
        "bypass-random or bypass-fixed reaches the criterion in at least half of the seeds with a "
        "median of at most 100 episodes",
        _fig5,
        "after 40 training episodes the learning robot of bypass-random or bypass-fixed (learning "
        "and behaviours on) has a median success of at least 0.9 and a median path ratio of at "
        "most 1.5 from the 100 blocked starts (medians over seeds)",
        _fig5_quantity,
    ),
    Claim(
        "fig6",
        "gradual learning learns a complicated environment in about 500 episodes; without it "
        "learning fails completely (paper-fig6)",
        "gradual reaches the criterion in at least half of the seeds (within the episode budget) "
        "and basic in at most a tenth",
        _gradual("fig6"),
        "gradual's median training success from starts in the far third of the map by path "
        "(episodes 450-549) is at least 0.5, and basic's at most 0.1",
        _gradual_quantity("fig6"),
    ),
    Claim(
        "fig6-thick",
        "the same, on paper-fig6 with walls 2 sigma thick, through which V cannot leak "
        "(paper-fig6-thick)",
        "as fig6",
        _gradual("fig6-thick"),
        "as fig6",
        _gradual_quantity("fig6-thick"),
    ),
    Claim(
        "fig6-traps",
        "the same, on the second complicated environment (paper-fig6-traps)",
        "as fig6",
        _gradual("fig6-traps"),
        "as fig6",
        _gradual_quantity("fig6-traps"),
    ),
    Claim(
        "safe",
        "learned trajectories are very safe and smooth, at a large distance from obstacles, with "
        "shapes similar to a potential field's",
        "for each of fig5/bypass-random, fig6/gradual and fig6-traps/gradual run: at most 0.5 "
        "contacts (reflexes or bypasses) per greedy rollout, and a median least clearance (body "
        "to obstacle) at least 0.75 of PotentialField's from the same starts less 0.025 m (the "
        "rule as set on the centre's distance, 0.75 of PotentialField's, which is the body's "
        "plus the 0.1 m radius)",
        _safe,
    ),
)


def verdict(holds: dict[str, bool | None]) -> str:
    """A claim's verdict from whether it holds under each reading (``defaults`` not counted)."""
    counted = {r: h for r, h in holds.items() if r not in NOT_A_READING and h is not None}
    if not counted:
        return "not judged"
    yes = [r for r, h in counted.items() if h]
    if len(yes) == len(counted):
        return "reproduced" if len(counted) > 1 else f"reproduced under reading {yes[0]}"
    if yes:
        return f"reproduced under reading{'s' if len(yes) > 1 else ''} " + ", ".join(yes)
    return "not reproduced under any reading" if len(counted) > 1 else "not reproduced"


def _under_lenient(exps: Experiments) -> Experiments | None:
    """The experiments with their episodes to the criterion replaced by those to the lenient
    criterion (protocol.LENIENT), for the same rules; None when it was not checked."""
    if not exps or any(e.get("lenient") is None for e in exps.values()):
        return None
    out = {}
    for key, e in exps.items():
        lenient = e["lenient"]
        out[key] = {
            **e,
            "episodes_to_criterion": lenient["episodes_to_criterion"],
            "median_episodes": lenient["median_episodes"],
            "reached_fraction": lenient["reached_fraction"],
            "met_before_learning": lenient["met_before_learning"],
        }
    return out


def judge_claims(
    experiments: list[dict], planners: Planners, readings: list[str]
) -> list[dict[str, Any]]:
    """Every claim judged under every reading, with its verdict, as plain data."""
    out = []
    for claim in CLAIMS:
        per: dict[str, dict[str, Any]] = {}
        for reading in readings:
            exps = {(e["figure"], e["variant"]): e for e in experiments if e["reading"] == reading}
            j = claim.judge(exps, planners)
            per[reading] = {
                "holds": j.holds,
                "evidence": j.evidence,
                "effects": effects_of(claim.name, exps),
            }
            if claim.judge_quantity is not None:
                jq = claim.judge_quantity(exps)
                per[reading]["quantity"] = {
                    "holds": jq.holds,
                    "evidence": jq.evidence,
                    "effects": quantities_of(claim.name, exps),
                }
            lenient = _under_lenient(exps)
            if lenient is not None:
                jl = claim.judge(lenient, planners)
                per[reading]["lenient"] = {"holds": jl.holds, "evidence": jl.evidence}
        if all(p["holds"] is None and p["evidence"].startswith("not run") for p in per.values()):
            continue
        out.append(
            {
                "claim": claim.name,
                "text": claim.text,
                "rule": claim.rule,
                "readings": per,
                "verdict": verdict({r: p["holds"] for r, p in per.items()}),
                "verdict_lenient": verdict(
                    {r: p["lenient"]["holds"] for r, p in per.items() if "lenient" in p}
                ),
                "quantity_rule": claim.quantity,
                "verdict_quantity": verdict(
                    {r: p["quantity"]["holds"] for r, p in per.items() if "quantity" in p}
                ),
            }
        )
    return out
