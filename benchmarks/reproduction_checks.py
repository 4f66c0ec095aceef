"""The three measurements that issue 31 made outside the repository, from a reproduction's
summary.json (for docs/reproduction.md, which confirms or refutes each with 20 seeds).

    python benchmarks/reproduction_checks.py [docs/reproduction/summary.json]
    python benchmarks/reproduction_checks.py JOURNAL.jsonl[.gz]

Given a reproduction's journal instead (a run still going on), it summarises the figures whose
runs are all in it, under every reading and seed, as the finished run will (the same
``summarise_runs``), and prints what it can of them.

Prints, medians over seeds with the range of the seeds beside:

1. fig3 under ``small-init`` (and ``paper``): the episodes until basic and negative know the
   obstacle, the mean reflexes of their first 10 training episodes, and their episodes to v2;
2. fig4 under ``small-init`` (and ``paper``): final success, the traps (share of rollouts and
   of failures) and how many seeds end with V at room A's and B's doors below the rooms'
   centres, for basic, negative and negative+stuck;
3. fig5 with and without the one-gamma bridge across a bypass (``bypass-bridge`` against
   ``paper``): the frozen evaluation's success and traps at episode 40, the traps at the end,
   the seeds that met v2 and the lenient criterion, and the final median path ratio.
"""

from __future__ import annotations

import gzip
import json
import sys

import numpy as np


def _stats(values: list) -> str:
    v = np.array([np.inf if x is None else float(x) for x in values], dtype=float)
    if v.size == 0:
        return "n/a"
    return f"{np.median(v):.3g} ({np.min(v):.3g} to {np.max(v):.3g})"


def _experiment(d: dict, reading: str, figure: str, variant: str) -> dict | None:
    for e in d["experiments"]:
        if (e["reading"], e["figure"], e["variant"]) == (reading, figure, variant):
            return e
    return None


def fig3(d: dict, reading: str) -> None:
    for variant in ("basic", "negative"):
        e = _experiment(d, reading, "fig3", variant)
        if e is None:
            continue
        q = [x for x in e["quantities"] if x]
        print(
            f"fig3 {reading:<14} {variant:<15} knows the obstacle after "
            f"{_stats([x['knows_obstacle'] for x in q])} episodes; reflexes in episodes 0-9 "
            f"{_stats([x['reflexes_first_10'] for x in q])}; episodes to v2 "
            f"{_stats(e['episodes_to_criterion'])}"
        )


def fig4(d: dict, reading: str) -> None:
    for variant in ("basic", "negative", "negative+stuck"):
        e = _experiment(d, reading, "fig4", variant)
        if e is None:
            continue
        q = [x for x in e["quantities"] if x]
        t = [x["traps"] for x in q]
        below = {room: sum(x["doors"][room][0] < x["doors"][room][1] for x in q) for room in "AB"}
        print(
            f"fig4 {reading:<14} {variant:<15} final success {_stats(e['final_success_rates'])}; "
            f"traps {_stats([x['traps'] / x['rollouts'] for x in t])} of rollouts, "
            f"{_stats([x['traps'] / x['failures'] for x in t if x['failures']])} of failures "
            f"(over the {sum(1 for x in t if x['failures'])} seeds with failures) "
            f"({sum(x['traps'] for x in t)} of {sum(x['failures'] for x in t)} failures in all); "
            f"door below centre: room A {below['A']}, room B {below['B']} of {len(q)} seeds"
        )


def fig5(d: dict) -> None:
    for reading in ("paper", "bypass-bridge"):
        for variant in ("bypass-random", "bypass-fixed"):
            e = _experiment(d, reading, "fig5", variant)
            if e is None:
                continue
            q = [x for x in e["quantities"] if x]
            at40 = [x["frozen"]["traps"] for x in q]
            end = [x["traps"] for x in q]
            lenient = (e.get("lenient") or {}).get("episodes_to_criterion") or []
            print(
                f"fig5 {reading:<14} {variant:<15} at episode 40: frozen success "
                f"{_stats([x['frozen']['success_rate'] for x in q])}, traps "
                f"{sum(x['traps'] for x in at40)} of {sum(x['failures'] for x in at40)} failures; "
                f"at the end: traps {sum(x['traps'] for x in end)} of "
                f"{sum(x['failures'] for x in end)} failures, median path ratio "
                f"{_stats([(e['final'] or {}).get('path_ratio_median')])}; v2 met by "
                f"{sum(v is not None for v in e['episodes_to_criterion'])}, lenient by "
                f"{sum(v is not None for v in lenient)} of {e['seeds']} seeds"
            )


def from_journal(path: str) -> dict:
    """The summary of the figures whose runs are all in the reproduction journal ``path``."""
    from rbfnav.experiments.protocol import CRITERIA, criterion_from
    from rbfnav.experiments.readings import reading_list
    from rbfnav.experiments.reproduce import FIGURES, body_clearance, summarise_runs

    opener = gzip.open if path.endswith(".gz") else open
    with opener(path, "rt") as fh:
        header = json.loads(next(fh))
        rows = [json.loads(line) for line in fh]
    options = header["options"]
    readings = reading_list(options["reading"])
    seeds = options["seeds"]
    runs = [body_clearance(r["result"]) for r in rows if r["job"]["kind"] == "run"]
    have: dict[str, int] = {}
    for r in runs:
        have[r["figure"]] = have.get(r["figure"], 0) + 1
    whole = [f for f, n in have.items() if n == len(readings) * len(FIGURES[f].variants) * seeds]
    print(f"complete in the journal: {', '.join(sorted(whole)) or 'no figure'}")
    crit = next(r["job"]["criterion"] for r in rows if r["job"]["kind"] == "run")
    criterion = criterion_from(crit) if crit else CRITERIA[options["criterion"]]
    return summarise_runs([r for r in runs if r["figure"] in whole], criterion, seeds, readings, [])


def main() -> None:
    path = sys.argv[1] if len(sys.argv) > 1 else "docs/reproduction/summary.json"
    if path.endswith((".jsonl", ".jsonl.gz")):
        d = from_journal(path)
    else:
        with open(path) as fh:
            d = json.load(fh)
    for reading in ("small-init", "paper"):
        fig3(d, reading)
    for reading in ("small-init", "paper"):
        fig4(d, reading)
    fig5(d)


if __name__ == "__main__":
    main()
