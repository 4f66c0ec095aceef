"""The tables of docs/reproduction.md, from a reproduction's summary.json.

    python benchmarks/reproduction_tables.py [docs/reproduction/summary.json]

Prints nine markdown tables, readings as columns: the claims' verdicts under criterion v2,
under the lenient criterion and by the paper's own quantities, those quantities with their 95%
bootstrap intervals, each claim's effect sizes with their 95% bootstrap intervals beside
the paper's figure, the median episodes to criterion (and the reached fraction) of every
experiment, and the full greedy evaluation where every run stopped (success / median /
90th-percentile path ratio, failures as inf; medians over seeds); then, under the first reading,
the untrained policy and the map-knowing planners from the same starts.
"""

from __future__ import annotations

import json
import sys

from rbfnav.experiments.effects import format_effect


def _f(v: float | None) -> str:
    return "inf" if v is None else f"{v:.2f}"


def _holds(v: bool | None) -> str:
    return {True: "yes", False: "no", None: "n/a"}[v]


def main() -> None:
    path = sys.argv[1] if len(sys.argv) > 1 else "docs/reproduction/summary.json"
    with open(path) as fh:
        d = json.load(fh)
    readings = list(d["readings"])
    by = {(e["reading"], e["figure"], e["variant"]): e for e in d["experiments"]}
    exps = [(e["figure"], e["variant"]) for e in d["experiments"] if e["reading"] == readings[0]]
    head = " | ".join(f"`{r}`" for r in readings)
    print(f"| claim | {head} | verdict |")
    print("|---|" + "---|" * len(readings) + "---|")
    for c in d["claims"]:
        cells = [_holds(c["readings"][r]["holds"]) for r in readings]
        print(f"| {c['claim']} | " + " | ".join(cells) + f" | {c['verdict']} |")
    print(f"\n| claim (lenient) | {head} | verdict |")
    print("|---|" + "---|" * len(readings) + "---|")
    for c in d["claims"]:
        cells = [_holds((c["readings"][r].get("lenient") or {}).get("holds")) for r in readings]
        print(f"| {c['claim']} | " + " | ".join(cells) + f" | {c.get('verdict_lenient', 'n/a')} |")
    print(f"\n| claim (the paper's quantity) | {head} | verdict |")
    print("|---|" + "---|" * len(readings) + "---|")
    for c in d["claims"]:
        if not any("quantity" in c["readings"][r] for r in readings):
            continue
        cells = [_holds((c["readings"][r].get("quantity") or {}).get("holds")) for r in readings]
        print(f"| {c['claim']} | " + " | ".join(cells) + f" | {c.get('verdict_quantity')} |")
    print(f"\n| claim | the paper's quantity | the paper | {head} |")
    print("|---|---|---|" + "---|" * len(readings))
    for c in d["claims"]:
        per = {r: (c["readings"][r].get("quantity") or {}).get("effects", []) for r in readings}
        names = dict.fromkeys((e["name"], e["paper_text"]) for r in readings for e in per[r])
        for name, paper in names:
            cells = []
            for r in readings:
                found = [e for e in per[r] if e["name"] == name]
                cells.append(format_effect(found[0]) if found else "n/a")
            print(f"| {c['claim']} | {name} | {paper} | " + " | ".join(cells) + " |")
    print(f"\n| claim | effect | the paper | {head} |")
    print("|---|---|---|" + "---|" * len(readings))
    for c in d["claims"]:
        names = dict.fromkeys(
            (e["name"], e["paper_text"]) for r in readings for e in c["readings"][r]["effects"]
        )
        for name, paper in names:
            cells = []
            for r in readings:
                found = [e for e in c["readings"][r]["effects"] if e["name"] == name]
                cells.append(format_effect(found[0]) if found else "n/a")
            print(f"| {c['claim']} | {name} | {paper} | " + " | ".join(cells) + " |")
    print(f"\n| figure | variant | {head} |")
    print("|---|---|" + "---|" * len(readings))
    for fig, var in exps:
        cells = []
        for r in readings:
            e = by[(r, fig, var)]
            m, fr = e["median_episodes"], e["reached_fraction"]
            cells.append(
                "-" if fr == 0 else (f"{m:g}" if m is not None else "n.r.") + f" ({fr:.2f})"
            )
        print(f"| {fig} | {var} | " + " | ".join(cells) + " |")
    print(f"\n| figure | variant | {head} |")
    print("|---|---|" + "---|" * len(readings))
    for fig, var in exps:
        cells = []
        for r in readings:
            fi = by[(r, fig, var)]["final"]
            cells.append(
                f"{fi['success_rate']:.2f} / {_f(fi['path_ratio_median'])} / "
                f"{_f(fi['path_ratio_p90'])}"
            )
        print(f"| {fig} | {var} | " + " | ".join(cells) + " |")
    _first_reading_tables(d, readings[0], exps, by)


def _first_reading_tables(d: dict, reading: str, exps: list, by: dict) -> None:
    """Under the first reading (``paper``): the untrained policy, and the map planners."""
    print(f"\n| figure | variant | success | median path ratio | p90 path ratio | met before "
          f"learning (`{reading}`) |")  # fmt: skip
    print("|---|---|---|---|---|---|")
    for fig, var in exps:
        e = by[(reading, fig, var)]
        u = e.get("untrained") or {}
        if not u:
            continue
        print(
            f"| {fig} | {var} | {u['success_rate']:.2f} | {_f(u['path_ratio_median'])} | "
            f"{_f(u['path_ratio_p90'])} | {e['met_before_learning']} of {e['seeds']} |"
        )
    print("\n| map | planner | success | median path ratio | p90 path ratio | contacts per "
          "rollout | median least clearance, body to obstacle (m) |")  # fmt: skip
    print("|---|---|---|---|---|---|---|")
    for p in d.get("planners", []):
        print(
            f"| {p['map']} | {p['planner']} | {p['success_rate']:.2f} | "
            f"{_f(p['path_ratio_median'])} | {_f(p['path_ratio_p90'])} | "
            f"{p['contacts_per_rollout']:.2f} | {p['clearance_median']:.3f} |"
        )


if __name__ == "__main__":
    main()
