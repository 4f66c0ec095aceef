"""The peers benchmark's summary: medians per map and contender, the ratios of steps, and its markdown tables."""

from __future__ import annotations

from typing import TYPE_CHECKING

from .results import FIRST_TRIP, PeerRun, PeerSettings

if TYPE_CHECKING:
    from .contenders import Contender
    from .runner import MapEntry

from collections.abc import Sequence
from typing import Any

from ..protocol import (
    finite_median,
    median_none_as_inf,
    summarise,
)


def _map_info(m: MapEntry | str) -> dict[str, str]:
    if isinstance(m, str):
        return {"label": m}
    return {"label": m.label, "spec": m.spec, "sha256": m.sha256}


def _trip_ratio(run: PeerRun) -> float | None:
    """A run's first trip: metres over the start's geodesic, None when it did not reach."""
    if run.first_trip is None or not run.first_trip[0] or run.first_trip[2] <= 0:
        return None
    return run.first_trip[1] / run.first_trip[2]


def _curve_points(runs: Sequence[PeerRun], episodes: Sequence[int]) -> dict[str, dict]:
    """Per checkpoint (episodes as a string, for JSON): the medians over the runs of the success
    rate and of the median path ratio (failures as +inf, None when the median is infinite), and
    how many runs got there. A contender that does not learn has one point, at 0 episodes, which
    stands for every checkpoint."""
    out = {}
    for e in episodes:
        points = []
        for r in runs:
            at = [p for p in r.checkpoints if p[0] == e or (p[0] == 0 and len(r.checkpoints) == 1)]
            if at:
                points.append(at[0])
        out[str(e)] = {
            "runs": len(points),
            "success": finite_median([p[2] for p in points]),
            "path_ratio": median_none_as_inf([p[3] for p in points]) if points else None,
        }
    return out


def _ratio(peer: dict, ours: dict | None) -> dict[str, Any]:
    """A peer's median steps over ``ours``'s: the ratio, or a lower bound when the peer did not reach."""
    entry: dict[str, Any] = {"ours": None, "ratio": None, "at_least": None}
    if ours is None:
        return entry
    entry["ours"] = ours["contender"]
    if ours["median_steps"] is None or ours["median_steps"] <= 0:
        if ours["median_steps"] == 0:
            entry["before_learning"] = True  # no ratio to a contender that needed no steps
        return entry
    if peer["median_steps"] is not None:
        entry["ratio"] = peer["median_steps"] / ours["median_steps"]
    else:
        entry["at_least"] = peer["budget"] / ours["median_steps"]
    return entry


def summarise_peers(
    runs: Sequence[PeerRun],
    contenders: Sequence[Contender],
    maps: Sequence[MapEntry] | Sequence[str],
    seeds: int,
    settings: PeerSettings | None = None,
    reference: str = "basic",
) -> dict:
    """Per map and contender: seeds reached, median steps, wall times, last evaluation; and the ratios.

    The median steps to criterion counts runs that did not reach as larger
    than any that did (:func:`protocol.summarise`), so it is None when the
    median falls among them. Per map, *ours* is the contender of our
    learner with the smallest median; each SB3 peer's median is divided by
    it, and a peer without a median gets the lower bound budget / ours.
    The same against ``reference`` (the paper's learner as specified) when
    it is among the contenders.
    """
    settings = settings or PeerSettings()
    labels = [m if isinstance(m, str) else m.label for m in maps]
    rows, ratios, ratios_ref, best = [], {}, {}, {}
    for label in labels:
        for c in contenders:
            mine = sorted(
                (r for r in runs if r.map == label and r.contender == c.name), key=lambda r: r.seed
            )
            if not mine:
                continue
            to_crit = [r.steps_to_criterion for r in mine]
            stats = summarise(to_crit)
            rows.append(
                {
                    "map": label,
                    "contender": c.name,
                    "kind": c.kind,
                    "budget": c.budget,
                    "seeds": len(mine),
                    "reached": sum(r.reached for r in mine),
                    "steps_to_criterion": to_crit,
                    "median_steps": stats["median"],
                    "q1_steps": stats["q1"],
                    "q3_steps": stats["q3"],
                    "median_sim_steps": summarise(
                        [r.sim_steps if r.reached else None for r in mine]
                    )["median"],
                    "median_seconds": finite_median([r.seconds for r in mine]),
                    "median_train_seconds": finite_median([r.train_seconds for r in mine]),
                    "final_success": finite_median([r.success_rate for r in mine]),
                    "final_path_ratio": finite_median([r.path_ratio_median for r in mine]),
                    "final_complete": all(r.complete for r in mine),
                    "median_episodes": summarise([r.episodes_to_criterion for r in mine])["median"],
                    "median_metres": summarise([r.metres if r.reached else None for r in mine])[
                        "median"
                    ],
                    "first_trips": [_trip_ratio(r) for r in mine],
                    "first_trip": median_none_as_inf([_trip_ratio(r) for r in mine]),
                    "median_decision_ms": finite_median(
                        [
                            None if r.decision_seconds is None else 1e3 * r.decision_seconds
                            for r in mine
                        ]
                    ),
                    "checkpoints": _curve_points(mine, settings.checkpoints),
                }
            )
        ours = [
            r
            for r in rows
            if r["map"] == label and r["kind"] == "ours" and r["median_steps"] is not None
        ]
        top = min(ours, key=lambda r: r["median_steps"]) if ours else None
        best[label] = top["contender"] if top else None
        ref = next(
            (
                r
                for r in rows
                if r["map"] == label and r["kind"] == "ours" and r["contender"] == reference
            ),
            None,
        )
        ratios[label], ratios_ref[label] = {}, {}
        for r in rows:
            if r["map"] == label and r["kind"] == "sb3":
                ratios[label][r["contender"]] = r["vs_ours"] = _ratio(r, top)
                if ref is not None:
                    ratios_ref[label][r["contender"]] = r["vs_reference"] = _ratio(r, ref)
    return {
        "criterion": settings.criterion.to_dict(),
        "sb3_eval_every": settings.sb3_eval_every,
        "checkpoints": list(settings.checkpoints),
        "first_trip": FIRST_TRIP,
        "maps": [_map_info(m) for m in maps],
        "seeds": seeds,
        "contenders": [c.spec() for c in contenders],
        "rows": rows,
        "best_ours": best,
        "ratios": ratios,
        "reference": reference,
        "ratios_vs_reference": ratios_ref,
        # every run's figures; the curves are in the run files
        "runs": [{k: v for k, v in r.to_dict().items() if k not in ("key", "curve")} for r in runs],
    }


def _steps(v: float | None, budget: int) -> str:
    return f"not reached in {budget:,}" if v is None else f"{v:,.0f}"


def _num(v: float | None, fmt: str) -> str:
    return "" if v is None else format(v, fmt)


def _secs(v: float | None) -> str:
    return "" if v is None else format(v, ".1f" if v < 10 else ",.0f")


def _ratio_text(vs: dict | None) -> str:
    if vs is None:
        return ""
    if vs["ratio"] is not None:
        return format(vs["ratio"], ".1f" if vs["ratio"] < 100 else ",.0f")
    if vs["at_least"] is not None:
        return "> " + format(vs["at_least"], ".1f" if vs["at_least"] < 100 else ",.0f")
    if vs.get("before_learning"):
        return f"n/a ({vs['ours']} met it before learning)"
    return "n/a (ours did not reach)" if vs["ours"] is None else f"n/a ({vs['ours']} did not reach)"


def _ms(v: float | None) -> str:
    return "" if v is None else format(v, ".3g" if v < 100 else ",.0f")


def _cell_ratio(v: float | None, runs: int = 1) -> str:
    return "" if not runs else ("inf" if v is None else f"{v:.2f}")


def summary_markdown(summary: dict) -> str:
    """The summary as two markdown tables per map: to the criterion, and the learning curve."""
    c = summary["criterion"]
    episodes = summary.get("checkpoints", [])
    p90 = c.get("path_ratio_p90")
    lines = [
        "# Peers benchmark",
        "",
        f"Criterion {c.get('name', '')}: success rate >= {c['success_rate']}, median path ratio <= "
        f"{c['path_ratio_median']}"
        + ("" if p90 is None else f" and 90th percentile <= {p90}")
        + f" over {c['eval_starts']} seeded {c.get('starts', 'uniform')} starts (seed "
        f"{c['eval_seed']}), failures counting as infinitely long; our learner judged every "
        f"{c['eval_every']} episodes unless its contender says otherwise, the SB3 agents every "
        f"{summary['sb3_eval_every']:,} environment steps. Steps are environment steps "
        "(= learning steps of our learner, decisions of a planner). Medians over seeds; a run "
        "that did not reach the criterion counts as slower than any that did. *First trip*: "
        "metres driven in the first training episode (from the same blocked start per seed for "
        "every contender) over its geodesic, a failure as inf.",
    ]
    for m in summary["maps"]:
        label = m["label"]
        rows = [r for r in summary["rows"] if r["map"] == label]
        if not rows:
            continue
        lines += [
            "",
            f"## {label}",
            "",
            "| contender | reached / seeds | episodes to criterion | steps to criterion "
            "| metres to criterion | first trip | ms per decision | median wall s (learning / all) | last success "
            f"| steps vs ours | steps vs {summary['reference']} |",
            "|---|---|---|---|---|---|---|---|---|---|---|",
        ]
        for r in rows:
            learns = r["budget"] > 0
            if not learns:
                reached = "met" if r["reached"] else "not met"
                to_crit = "0" if r["reached"] else "never (no learning)"
                steps, metres = "0 (no learning)", "0"
                wall = _secs(r["median_seconds"])
            else:
                reached = f"{r['reached']} / {r['seeds']}"
                steps = _steps(r["median_steps"], r["budget"])
                to_crit = (
                    "not reached" if r["median_episodes"] is None else f"{r['median_episodes']:g}"
                )
                metres = (
                    "not reached" if r["median_metres"] is None else f"{r['median_metres']:,.0f}"
                )
                wall = f"{_secs(r['median_train_seconds'])} / {_secs(r['median_seconds'])}"
            vs, vs_ref = _ratio_text(r.get("vs_ours")), _ratio_text(r.get("vs_reference"))
            ms = r.get("median_decision_ms")
            lines.append(
                f"| {r['contender']} | {reached} | {to_crit} | {steps} | {metres} "
                f"| {_cell_ratio(r.get('first_trip'))} | {_ms(ms)} | {wall} "
                f"| {_num(r['final_success'], '.2f')} | {vs} | {vs_ref} |"
            )
        if episodes:
            head = " | ".join(f"success after {e}" for e in episodes)
            head2 = " | ".join(f"path ratio after {e}" for e in episodes)
            lines += [
                "",
                f"Greedy policy after 1 to {episodes[-1]} training episodes (full evaluations; a "
                "contender that does not learn is the same after any number):",
                "",
                f"| contender | {head} | {head2} |",
                "|---|" + "---|" * (2 * len(episodes)),
            ]
            for r in rows:
                pts = [r["checkpoints"].get(str(e), {"runs": 0}) for e in episodes]
                succ = " | ".join(_num(p.get("success"), ".2f") for p in pts)
                ratio = " | ".join(_cell_ratio(p.get("path_ratio"), p["runs"]) for p in pts)
                lines.append(f"| {r['contender']} | {succ} | {ratio} |")
        best = summary["best_ours"].get(label)
        lines += [
            "",
            f"*ours* = {best}, the fastest of our learner's contenders that reached"
            if best
            else "*ours*: none of our learner's contenders reached the criterion",
        ]
    return "\n".join(lines) + "\n"
