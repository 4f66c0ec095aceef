"""The compiled core of two revisions, measured in one process, turn about: a fair speed ratio.

Two ``rbfnav bench`` runs in separate processes, one after the other, differ
by 20 % or more on these shared machines even for the same code (where a
process lands matters as much as the code). This script instead loads the
package of another git revision beside the working tree's, under another
name, and runs each revision's own ``rbfnav bench`` measurements
(``bench.sim_rate`` and ``bench.learning_step_seconds``) in turn, alternating
which goes first, and reports the medians and their ratios.

    python benchmarks/compare_revisions.py 49f6054 --rounds 8

With ``--processes`` each measurement runs in a fresh process of its own instead (the two
revisions still turn about): the figures to quote when code that numba compiles differently in
one process than in another, or two copies of the core loaded side by side, could bias the
in-process rounds (check with ``HEAD --rounds 4``: identical code must measure near 1).

With ``--identity`` it instead runs the seeded snapshot of ``tests/fixtures/identity.py`` with
both revisions, in this one process, and compares them bit for bit (the SHA-256 of the weights
included): the check that a refactoring changed no result, on one machine and one set of library
versions (across machines only the tolerant comparison of ``tests/test_identity.py`` holds).
It exits 1 when an entry differs, and names the fields of each entry that differ
(``evaluation.clearance`` when an evaluation's rollouts differ in their clearance alone).

    python benchmarks/compare_revisions.py HEAD~1 --identity
"""

from __future__ import annotations

import argparse
import importlib
import json
import subprocess
import sys
import tarfile
import tempfile
from io import BytesIO
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent


def load_revision(rev: str, where: Path):
    """Import ``src/rbfnav`` of git revision ``rev`` as the package ``rbfnav_<rev>``."""
    blob = subprocess.run(
        ["git", "archive", rev, "src/rbfnav"], cwd=ROOT, capture_output=True, check=True
    ).stdout
    with tarfile.open(fileobj=BytesIO(blob)) as tar:
        tar.extractall(where, filter="data")
    name = f"rbfnav_{rev.replace('~', '_').replace('^', '_')}"
    (where / "src" / "rbfnav").rename(where / name)
    sys.path.insert(0, str(where))
    return importlib.import_module(name)


def measure(pkg, steps: int, learning_steps: int) -> dict:
    """One round of the bench's core figures for one revision's package."""
    world = pkg.load_map("paper-fig3")
    b = importlib.import_module(f"{pkg.__name__}.bench")
    return {
        "sim_steps_per_s": b.sim_rate(world, pkg.Config(), steps, 1)[0],
        "learning_step_seconds_21x21": b.learning_step_seconds(world, 21, learning_steps, 1)[0],
        "learning_step_seconds_401x401": b.learning_step_seconds(world, 401, learning_steps, 1)[0],
    }


def measure_in_process(path: Path, name: str, steps: int, learning_steps: int) -> dict:
    """:func:`measure` of the package ``name`` found in ``path``, in a fresh Python process."""
    code = (
        "import importlib, json, sys; "
        f"sys.path.insert(0, {str(path)!r}); sys.path.insert(0, {str(ROOT)!r}); "
        "from benchmarks.compare_revisions import measure; "
        f"print(json.dumps(measure(importlib.import_module({name!r}), {steps}, {learning_steps})))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def identical(old, new, rev: str) -> int:
    """Both revisions' seeded snapshots, bit for bit: 0 when every entry is the same."""
    sys.path.insert(0, str(ROOT))
    from tests.fixtures import identity

    ref = identity.snapshot(exact=True, pkg=old)
    cur = identity.snapshot(exact=True, pkg=new)
    differ = [name for name in identity.NAMES if ref[name] != cur[name]]
    fields = {name: _fields(ref[name], cur[name]) for name in differ}
    print(
        json.dumps(
            {
                "reference": rev,
                "entries": len(ref),
                "identical": not differ,
                "differ": differ,
                "fields": fields,
            }
        )
    )
    return 1 if differ else 0


def _fields(ref: dict, cur: dict) -> list[str]:
    """The fields of an entry that differ; an evaluation whose rollouts differ only in their
    clearance (the fourth figure of each) is named ``evaluation.clearance``."""
    out = []
    for key in sorted(set(ref) | set(cur)):
        a, b = ref.get(key), cur.get(key)
        if a == b:
            continue
        if key == "evaluation" and a and b and len(a) == len(b):
            if all(x[:3] == y[:3] for x, y in zip(a, b, strict=True)):
                out.append("evaluation.clearance")
                continue
        out.append(key)
    return out


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("rev", help="the reference revision (a commit, tag or HEAD~1)")
    p.add_argument("--rounds", type=int, default=8, help="rounds of both (default: 8)")
    p.add_argument("--steps", type=int, default=300_000, help="simulation steps per round")
    p.add_argument("--learning-steps", type=int, default=20_000, help="learning steps per round")
    p.add_argument(
        "--identity", action="store_true", help="compare seeded results bit for bit instead"
    )
    p.add_argument(
        "--processes", action="store_true", help="each measurement in a fresh process of its own"
    )
    args = p.parse_args()
    sys.path.insert(0, str(ROOT / "src"))
    import rbfnav

    with tempfile.TemporaryDirectory(prefix="rbfnav-rev-") as tmp:
        old = load_revision(args.rev, Path(tmp))
        if args.identity:
            sys.exit(identical(old, rbfnav, args.rev))
        if args.processes:
            where = {"reference": (Path(tmp), old.__name__), "current": (ROOT / "src", "rbfnav")}

            def one(label: str, steps: int, learning_steps: int) -> dict:
                return measure_in_process(*where[label], steps, learning_steps)
        else:
            pkgs = {"reference": old, "current": rbfnav}

            def one(label: str, steps: int, learning_steps: int) -> dict:
                return measure(pkgs[label], steps, learning_steps)

        one("reference", 20_000, 500)  # compile or load both before timing
        one("current", 20_000, 500)
        runs = {"reference": [], "current": []}
        for k in range(args.rounds):
            order = ["reference", "current"]
            for label in order if k % 2 == 0 else order[::-1]:
                runs[label].append(one(label, args.steps, args.learning_steps))
                print(f"round {k + 1} {label:<9} {runs[label][-1]}", file=sys.stderr, flush=True)
    med = {
        label: {key: float(np.median([r[key] for r in rs])) for key in rs[0]}
        for label, rs in runs.items()
    }
    cur, ref = med["current"], med["reference"]
    result = {
        "reference": args.rev,
        "rounds": args.rounds,
        "median": med,
        "sim_steps_per_s_current_over_reference": cur["sim_steps_per_s"] / ref["sim_steps_per_s"],
        "per_round_sim_ratio": [
            c["sim_steps_per_s"] / r["sim_steps_per_s"]
            for c, r in zip(runs["current"], runs["reference"], strict=True)
        ],
        "step_cost_ratio_401_over_21": {
            label: m["learning_step_seconds_401x401"] / m["learning_step_seconds_21x21"]
            for label, m in med.items()
        },
    }
    print(json.dumps(result, indent=1))


if __name__ == "__main__":
    main()
