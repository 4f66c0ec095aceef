"""The peers benchmark's summary: medians per map and contender, the ratios of steps, and its markdown tables."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from operator import attrgetter
from typing import TYPE_CHECKING, Any

from ..protocol import finite_median, median_none_as_inf, summarise
from ..report import (
    MISSING,
    episodes,
    fixed,
    or_inf,
    seconds,
    significant,
    table,
    whole,
)
from .results import FIRST_TRIP, MapEntry, PeerRun, PeerSettings

if TYPE_CHECKING:
    from .contenders import Contender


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


def _median_reached(runs: Sequence[PeerRun], value: Callable[[PeerRun], float]) -> float | None:
    """The median of ``value`` over the runs, a run that did not reach the criterion counting as
    larger than any that did (None when the median falls among them)."""
    return summarise([value(r) if r.reached else None for r in runs])["median"]


def _ms(decision_seconds: float | None) -> float | None:
    return None if decision_seconds is None else 1e3 * decision_seconds


def _row(label: str, c: Contender, mine: Sequence[PeerRun], settings: PeerSettings) -> dict:
    """One contender's runs on one map (sorted by seed) as a row of the summary."""
    to_crit = [r.steps_to_criterion for r in mine]
    stats = summarise(to_crit)
    trips = [_trip_ratio(r) for r in mine]
    return {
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
        "median_sim_steps": _median_reached(mine, lambda r: r.sim_steps),
        "median_seconds": finite_median([r.seconds for r in mine]),
        "median_train_seconds": finite_median([r.train_seconds for r in mine]),
        "final_success": finite_median([r.success_rate for r in mine]),
        "final_path_ratio": finite_median([r.path_ratio_median for r in mine]),
        "final_complete": all(r.complete for r in mine),
        "median_episodes": summarise([r.episodes_to_criterion for r in mine])["median"],
        "median_metres": _median_reached(mine, lambda r: r.metres),
        "first_trips": trips,
        "first_trip": median_none_as_inf(trips),
        "median_decision_ms": finite_median([_ms(r.decision_seconds) for r in mine]),
        "checkpoints": _curve_points(mine, settings.checkpoints),
    }


def _map_rows(
    label: str, runs: Sequence[PeerRun], contenders: Sequence[Contender], settings: PeerSettings
) -> list[dict]:
    """The rows of one map: one per contender with runs there, in the contenders' order."""
    rows = []
    for c in contenders:
        mine = sorted(
            (r for r in runs if r.map == label and r.contender == c.name), key=attrgetter("seed")
        )
        if mine:
            rows.append(_row(label, c, mine, settings))
    return rows


def _compare(rows: Sequence[dict], reference: str) -> tuple[str | None, dict, dict]:
    """One map's *ours* (the contender of our learner with the smallest median steps, None when
    none has one) and each SB3 peer's ratios to it and to ``reference``; the ratios are also set
    in the peers' rows (``vs_ours``, ``vs_reference``)."""
    ours = [r for r in rows if r["kind"] == "ours" and r["median_steps"] is not None]
    top = min(ours, key=lambda r: r["median_steps"]) if ours else None
    ref = next((r for r in rows if r["kind"] == "ours" and r["contender"] == reference), None)
    ratios: dict[str, dict] = {}
    ratios_ref: dict[str, dict] = {}
    for r in rows:
        if r["kind"] == "sb3":
            ratios[r["contender"]] = r["vs_ours"] = _ratio(r, top)
            if ref is not None:
                ratios_ref[r["contender"]] = r["vs_reference"] = _ratio(r, ref)
    return (top["contender"] if top else None), ratios, ratios_ref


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
    rows: list[dict] = []
    best, ratios, ratios_ref = {}, {}, {}
    for label in (m if isinstance(m, str) else m.label for m in maps):
        here = _map_rows(label, runs, contenders, settings)
        best[label], ratios[label], ratios_ref[label] = _compare(here, reference)
        rows += here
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


def _to_criterion(v: float | None, budget: int | None = None) -> str:
    """Steps or metres to the criterion, whole; None: not reached (in ``budget`` steps, if given)."""
    if v is not None:
        return whole(v)
    return "not reached" if budget is None else f"not reached in {whole(budget)}"


def _ratio_text(vs: dict | None) -> str:
    """A peer's steps over ours (see :func:`_ratio`); missing for a contender that is not a peer."""
    if vs is None:
        return MISSING
    if vs["ratio"] is not None:
        return format(vs["ratio"], ".1f" if vs["ratio"] < 100 else ",.0f")
    if vs["at_least"] is not None:
        return "> " + format(vs["at_least"], ".1f" if vs["at_least"] < 100 else ",.0f")
    if vs.get("before_learning"):
        return f"{MISSING} ({vs['ours']} met it before learning)"
    who = "ours" if vs["ours"] is None else vs["ours"]
    return f"{MISSING} ({who} did not reach)"


def _intro(summary: dict) -> list[str]:
    """The title and the paragraph that states the criterion and how the tables count."""
    c = summary["criterion"]
    p90 = c.get("path_ratio_p90")
    return [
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


def _criterion_cells(r: dict) -> list[str]:
    """A row's cells of the table to the criterion."""
    if r["budget"] > 0:
        reached = f"{r['reached']} / {r['seeds']}"
        to_crit = episodes(r["median_episodes"])
        steps = _to_criterion(r["median_steps"], r["budget"])
        metres = _to_criterion(r["median_metres"])
        wall = f"{seconds(r['median_train_seconds'])} / {seconds(r['median_seconds'])}"
    else:  # does not learn
        reached = "met" if r["reached"] else "not met"
        to_crit = "0" if r["reached"] else "never (no learning)"
        steps, metres = "0 (no learning)", "0"
        wall = seconds(r["median_seconds"])
    return [
        r["contender"],
        reached,
        to_crit,
        steps,
        metres,
        or_inf(r.get("first_trip")),
        significant(r.get("median_decision_ms")),
        wall,
        fixed(r["final_success"]),
        _ratio_text(r.get("vs_ours")),
        _ratio_text(r.get("vs_reference")),
    ]


def _curve_table(rows: Sequence[dict], episodes_at: Sequence[int]) -> list[str]:
    """The learning curve: success and median path ratio after each checkpoint's episodes."""
    head = ["contender"] + [f"success after {e}" for e in episodes_at]
    head += [f"path ratio after {e}" for e in episodes_at]
    cells = []
    for r in rows:
        pts = [r["checkpoints"].get(str(e), {"runs": 0}) for e in episodes_at]
        succ = [fixed(p.get("success")) for p in pts]
        ratio = [or_inf(p.get("path_ratio")) if p["runs"] else MISSING for p in pts]
        cells.append([r["contender"], *succ, *ratio])
    return [
        "",
        f"Greedy policy after 1 to {episodes_at[-1]} training episodes (full evaluations; a "
        "contender that does not learn is the same after any number):",
        "",
        *table(head, cells),
    ]


def _map_section(summary: dict, label: str, rows: Sequence[dict]) -> list[str]:
    """One map's tables and its *ours*."""
    head = [
        "contender",
        "reached / seeds",
        "episodes to criterion",
        "steps to criterion",
        "metres to criterion",
        "first trip",
        "ms per decision",
        "median wall s (learning / all)",
        "last success",
        "steps vs ours",
        f"steps vs {summary['reference']}",
    ]
    lines = ["", f"## {label}", "", *table(head, [_criterion_cells(r) for r in rows])]
    if summary.get("checkpoints"):
        lines += _curve_table(rows, summary["checkpoints"])
    best = summary["best_ours"].get(label)
    lines += [
        "",
        f"*ours* = {best}, the fastest of our learner's contenders that reached"
        if best
        else "*ours*: none of our learner's contenders reached the criterion",
    ]
    if uninformative(summary, label):
        lines += [
            "",
            f"**{label} tells the contenders apart by nothing:** every run of every contender met "
            "the criterion at its first evaluation, before any learning, so every count above is "
            "0 and every figure the untrained policy's. Compare the contenders on a map whose "
            "untrained policy fails the criterion (`rbfnav maps` says it for the library's default learner).",
        ]
    return lines


def uninformative(summary: dict, label: str) -> bool:
    """Whether every run on map ``label`` met the criterion at step 0 (before any learning)."""
    runs = [r for r in summary.get("runs", []) if r["map"] == label]
    return bool(runs) and all(r["steps_to_criterion"] == 0 for r in runs)


def summary_markdown(summary: dict) -> str:
    """The summary as two markdown tables per map: to the criterion, and the learning curve."""
    lines = _intro(summary)
    for m in summary["maps"]:
        rows = [r for r in summary["rows"] if r["map"] == m["label"]]
        if rows:
            lines += _map_section(summary, m["label"], rows)
    return "\n".join(lines) + "\n"
