"""Running the peers benchmark: its maps, one result file per run (reused when its key matches), the summary after every run."""

from __future__ import annotations

import hashlib
import importlib.util
import json
import re
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any, NamedTuple

from ...config import Config
from ...errors import ConfigError
from ...files import atomic_write
from ...maps import builtin_names, builtin_path, load_map
from .contenders import Contender, default_contenders
from .report import summarise_peers, summary_markdown
from .results import MapEntry, PeerRun, PeerSettings

FORMAT = 2
"""Version of the result files' layout; a file of another version is recomputed."""


def resolve_maps(specs: Sequence[str]) -> list[MapEntry]:
    """Load every map (a :class:`rbfnav.MapError` for a bad one) and give each a unique label."""
    entries = []
    for spec in specs:
        world = load_map(spec)
        path = builtin_path(spec) if spec in builtin_names() else Path(spec)
        label = spec if spec in builtin_names() else re.sub(r"[^A-Za-z0-9_.+-]", "_", path.stem)
        if any(e.label == label for e in entries):
            raise ConfigError(f"two maps would both be called {label!r}", source="--maps")
        entries.append(MapEntry(label, spec, hashlib.sha256(path.read_bytes()).hexdigest(), world))
    return entries


def _key(contender: Contender, entry: MapEntry, seed: int, settings: PeerSettings) -> dict:
    return {
        "format": FORMAT,
        "contender": contender.spec(),
        "map": entry.label,
        "map_sha256": entry.sha256,
        "seed": seed,
        **settings.key(),
    }


def run_path(out: Path, map_label: str, contender: str, seed: int) -> Path:
    """The result file of one run."""
    return Path(out) / "runs" / f"{map_label}__{contender}__seed{seed}.json"


def _with_defaults(key: dict) -> dict:
    """A stored key with the :class:`Config` fields it predates filled in at their defaults (a
    new option's default is the behaviour before it, as the identity tests hold), so that adding
    an option leaves the runs made before it standing."""
    contender = key.get("contender")
    if isinstance(contender, dict) and isinstance(contender.get("config"), dict):
        full = json.loads(json.dumps(Config().to_dict()))
        key = {**key, "contender": {**contender, "config": {**full, **contender["config"]}}}
    return key


def _cached(path: Path, key: dict) -> PeerRun | None:
    """The run stored at ``path`` if its key is ``key``; None when there is none, or it is torn,
    not a run, or of other settings (the run is then done again)."""
    try:
        data = json.loads(path.read_text())
        if not isinstance(data, dict) or not isinstance(data.get("key"), dict):
            return None
        if _with_defaults(data["key"]) != json.loads(json.dumps(key)):
            return None
        return PeerRun.from_dict(data)
    except (OSError, ValueError, TypeError):
        return None


def _write_json(path: Path, data: Any) -> None:
    text = json.dumps(data, indent=1) + "\n"
    atomic_write(path, lambda f: f.write(text.encode()))


def check_selection(contenders: Sequence[Contender], only: Sequence[str] | None) -> list[str]:
    """The names to run (all when ``only`` is None); a :class:`ConfigError` for unknown or doubled names."""
    names = [c.name for c in contenders]
    for name in names:
        if names.count(name) > 1:
            raise ConfigError(f"two contenders are called {name!r}")
    if only is None:
        return names
    for name in only:
        if name not in names:
            raise ConfigError(
                f"unknown contender {name!r}: choose from {', '.join(names)}", source="--only"
            )
    return [n for n in names if n in only]


class _Job(NamedTuple):
    """One run of the benchmark: a contender on a map with a seed, and its result file."""

    contender: Contender
    entry: MapEntry
    seed: int
    path: Path
    key: dict
    cached: PeerRun | None
    """The result in ``path`` if it matches ``key`` (and is not to be redone)."""


def _checked(
    contenders: Sequence[Contender], maps: Sequence[str], seeds: int, only: Sequence[str] | None
) -> tuple[set[str], list[MapEntry]]:
    """The names of the contenders to run and the maps; a :class:`ConfigError` for bad input."""
    if seeds < 1:
        raise ConfigError(f"must be >= 1, got {seeds}", source="--seeds")
    selected = set(check_selection(contenders, only))
    entries = resolve_maps(maps)
    if any(c.kind == "sb3" and c.name in selected for c in contenders) and (
        importlib.util.find_spec("stable_baselines3") is None
    ):
        raise ConfigError("the SB3 peers need Stable-Baselines3: pip install 'rbfnav[peers]'")
    return selected, entries


def _jobs(
    contenders: Sequence[Contender],
    entries: Sequence[MapEntry],
    seeds: int,
    out: Path,
    settings: PeerSettings,
    redo: set[str],
) -> list[_Job]:
    """Every (contender, map, seed), contender by contender; the cache is not read for ``redo``."""
    jobs = []
    for c in contenders:
        for entry in entries:
            for seed in range(seeds):
                key = _key(c, entry, seed, settings)
                path = run_path(out, entry.label, c.name, seed)
                cached = None if c.name in redo else _cached(path, key)
                jobs.append(_Job(c, entry, seed, path, key, cached))
    return jobs


def _run(job: _Job, settings: PeerSettings) -> PeerRun:
    """Run one job and write its result file (whole or not at all: the file is the journal)."""
    run = job.contender.run(job.entry.world, job.seed, settings)
    run.map, run.key = job.entry.label, job.key
    _write_json(job.path, run.to_dict())
    return run


def _outcome(job: _Job, run: PeerRun) -> str:
    """One line on a finished run."""
    steps = "not reached" if run.steps_to_criterion is None else f"{run.steps_to_criterion:,}"
    rate = "" if run.success_rate is None else f", success {run.success_rate:.2f}"
    return (
        f"{job.contender.name} on {job.entry.label}, seed {job.seed}: steps to criterion {steps}"
        f"{rate}, {run.seconds:.0f} s"
    )


#: The file of a benchmark's folder that keeps the options it was started with.
OPTIONS = "options.json"


def run_peers(
    maps: Sequence[str],
    seeds: int,
    out: str | Path,
    contenders: Sequence[Contender] | None = None,
    *,
    only: Sequence[str] | None = None,
    settings: PeerSettings | None = None,
    force: bool = False,
    on_update: Callable[[dict, list[dict]], None] | None = None,
    options: dict | None = None,
) -> dict:
    """Run the benchmark into ``out`` and return the summary (also written as summary.json and .md).

    A contender in ``only`` (all when None) is run for every map and seed
    unless ``out`` already holds its result with the same settings (or
    ``force``); the others are taken from ``out`` when there and left out
    otherwise. The summary is rewritten, and ``on_update(summary, runs)`` called
    (``runs``: every result as plain data, with its curve),
    after every finished run, so an interrupted benchmark keeps what it did. ``options`` (the
    command's) are kept in ``out/options.json``, from which ``rbfnav peers --resume`` reads them.
    """
    settings = settings or PeerSettings()
    contenders = list(contenders if contenders is not None else default_contenders())
    selected, entries = _checked(contenders, maps, seeds, only)
    out = Path(out)
    (out / "runs").mkdir(parents=True, exist_ok=True)
    if options is not None:
        _write_json(out / OPTIONS, options)
    jobs = _jobs(contenders, entries, seeds, out, settings, selected if force else set())
    # by job number: the runs are listed in the jobs' order however many were cached, so that a
    # resumed benchmark writes the summary of an uninterrupted one
    runs = {k: j.cached for k, j in enumerate(jobs) if j.cached is not None}
    todo = [k for k, j in enumerate(jobs) if j.cached is None and j.contender.name in selected]

    def update() -> dict:
        done = [runs[k] for k in sorted(runs)]
        summary = summarise_peers(done, contenders, entries, seeds, settings)
        _write_json(out / "summary.json", summary)
        text = summary_markdown(summary)
        atomic_write(out / "summary.md", lambda f: f.write(text.encode()))
        if on_update is not None:
            on_update(summary, [r.to_dict() for r in done])
        return summary

    summary = update()
    bar = settings.bar(total=len(todo), desc="peers", unit="run")
    try:
        for k in todo:
            job = jobs[k]
            bar.set_description(
                f"peers: {job.contender.name} on {job.entry.label}, seed {job.seed}"
            )
            run = runs[k] = _run(job, settings)
            summary = update()
            bar.update()
            bar.write(_outcome(job, run))
    finally:
        bar.close()
    return summary
