"""The one store of discrete runs: each run's trajectory kept as JSON in a folder, named by its key's digest.

A run is the discrete episode (`socialmdp.simulate.run_discrete`) of a scenario under `Settings`. Its key is
`run_record`: the scenario, every field of it that the episode or its trajectory depends on (number, name,
the whole layout, both robots' types and levels, the length, whether it ends when the work is over), and
`Settings.record()`; so a change to any setting or any of those fields names another run. An entry is
``<folder>/<record_digest(key)>.json`` and holds ``{"schema": 1, "run": key, "trajectory": document}``, the
document being `socialmdp.trajectory.Trajectory.to_dict` without timings. Entries are written atomically
(`socialmdp.atomic`) as their runs finish, so an interrupted set keeps every finished run and none
half-written. An entry that is not JSON (cut short), lacks its trajectory, or holds another key (stale, or a
foreign file under its name) is run again and replaced, never trusted.

The batch manifest of rendered videos fingerprints its jobs, whose parameters hold `Settings.record()`, with
the same `record_digest` (`socialmdp.stimuli.batch.Job.fingerprint`).
"""

from __future__ import annotations

import hashlib
import json
import time
from collections.abc import Callable, Mapping, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import asdict
from multiprocessing import get_context
from pathlib import Path
from typing import Any

from socialmdp.atomic import write_json_atomic
from socialmdp.env.grid_world import run_discrete
from socialmdp.planning.shared import sharing
from socialmdp.scenarios import Scenario
from socialmdp.settings import Settings

SCHEMA = 1
"""Version of an entry's layout; an entry of another version is run again."""

Request = tuple[Scenario, Settings]
"""One run asked of the store: what to run, and with which settings."""


def record_digest(record: Any) -> str:
    """16 hex digits of the SHA-256 of ``record`` as canonical JSON (sorted keys; a value JSON cannot hold is
    written as its ``repr``)."""
    text = json.dumps(record, sort_keys=True, default=repr)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def _agent(scenario: Scenario, k: int) -> dict[str, Any]:
    kind = (scenario.yellow, scenario.red)[k]
    return {"goal": kind.goal.label, "social": kind.social.value, "level": scenario.levels[k]}


def run_record(scenario: Scenario, settings: Settings) -> dict[str, Any]:
    """The key of a run as JSON data (tuples as lists, as an entry read back holds it)."""
    record = {"scenario": {"number": scenario.number, "name": scenario.name,
                           "layout": asdict(scenario.layout), "yellow": _agent(scenario, 0),
                           "red": _agent(scenario, 1), "steps": scenario.steps,
                           "until_done": scenario.until_done},
              "settings": settings.record()}
    return json.loads(json.dumps(record))


def _trajectory(scenario: Scenario, settings: Settings) -> dict[str, Any]:
    """Worker: the run's trajectory document (no timings: they differ from run to run)."""
    return run_discrete(scenario, settings).to_dict(timings=False)


def _trajectories(requests: Sequence[Request]) -> list[dict[str, Any]]:
    """Worker: `_trajectory` of each request in turn, all taking their planners from one store."""
    with sharing():
        return [_trajectory(scenario, settings) for scenario, settings in requests]


class RunStore:
    """The runs kept in one folder (created when the first run is written).

    Args:
        folder: Where the entries are.
        progress: Called with a line on what is stored, what is run, and each finished run.
    """

    def __init__(self, folder: str | Path, progress: Callable[[str], None] | None = None) -> None:
        self.folder = Path(folder)
        self.progress = progress

    def path(self, scenario: Scenario, settings: Settings) -> Path:
        """The entry of the run."""
        return self.folder / f"{record_digest(run_record(scenario, settings))}.json"

    def load(self, scenario: Scenario, settings: Settings) -> dict[str, Any] | None:
        """The stored trajectory document of the run; None when there is none, or the entry is cut short,
        damaged, of another schema, or holds another run's key."""
        try:
            entry = json.loads(self.path(scenario, settings).read_text(encoding="utf-8"))
        except (OSError, ValueError):
            return None
        if (not isinstance(entry, dict) or entry.get("schema") != SCHEMA
                or entry.get("run") != run_record(scenario, settings)
                or not isinstance(entry.get("trajectory"), dict)):
            return None
        return entry["trajectory"]

    def save(self, scenario: Scenario, settings: Settings, trajectory: Mapping[str, Any]) -> dict[str, Any]:
        """Writes the run's entry atomically; returns the document as `load` will return it."""
        path = write_json_atomic(self.path(scenario, settings),
                                 {"schema": SCHEMA, "run": run_record(scenario, settings),
                                  "trajectory": trajectory})
        return json.loads(path.read_text(encoding="utf-8"))["trajectory"]

    def run(self, scenario: Scenario, settings: Settings) -> dict[str, Any]:
        """The run's trajectory document: the stored one, or run now and stored."""
        return self.runs([(scenario, settings)])[0]

    def runs(self, requests: Sequence[Request], workers: int = 1) -> list[dict[str, Any]]:
        """Every request's trajectory document, in order: the stored ones read, the others run (each once,
        in ``workers`` processes) and stored as they finish."""
        found = [self.load(*r) for r in requests]
        todo = list({self.path(*r): r for r, doc in zip(requests, found) if doc is None}.values())
        self._say(f"{len(requests)} runs, {len(requests) - len(todo)} stored, {len(todo)} to run on "
                  f"{workers} worker(s)")
        done: dict[Path, dict[str, Any]] = {}
        t0 = time.perf_counter()
        for scenario, settings, doc in self._compute(todo, workers):
            done[self.path(scenario, settings)] = self.save(scenario, settings, doc)
            self._say(f"{len(done)}/{len(todo)} runs: {scenario.name or scenario.number} at levels "
                      f"{scenario.levels}, {len(doc['steps'])} steps ({time.perf_counter() - t0:.0f} s)")
        return [doc if doc is not None else done[self.path(*r)] for r, doc in zip(requests, found)]

    @staticmethod
    def _compute(todo: Sequence[Request], workers: int):
        """Yields ``(scenario, settings, document)`` of each request as it finishes. Requests of one layout
        and pair of goals (a scenario's runs at each level and their neutral counterparts) run one after the
        other in one process, sharing their planners (`socialmdp.planning.shared`: the same trajectories,
        fewer solves)."""
        groups: dict[tuple, list[Request]] = {}
        for scenario, settings in todo:
            key = (scenario.layout, scenario.yellow.goal, scenario.red.goal)
            groups.setdefault(key, []).append((scenario, settings))
        jobs = list(groups.values())
        if workers > 1 and len(jobs) < workers:                   # too few groups to keep the workers busy
            jobs = [[r] for r in todo]
        if workers <= 1 or len(jobs) <= 1:
            for job in jobs:
                for (scenario, settings), doc in zip(job, _trajectories(job), strict=True):
                    yield scenario, settings, doc
            return
        with ProcessPoolExecutor(workers, mp_context=get_context("spawn")) as pool:
            futures = {pool.submit(_trajectories, job): job for job in jobs}
            for future in as_completed(futures):
                for (scenario, settings), doc in zip(futures[future], future.result(), strict=True):
                    yield scenario, settings, doc

    def _say(self, message: str) -> None:
        if self.progress is not None:
            self.progress(message)
