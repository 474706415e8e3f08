"""Whether each rendered stimulus shows the interaction it is labelled with.

A stimulus is labelled with its robots' social goals (the sidecar's ``scenario``). The model does not
always make them visible (docs/research/, issue 9), so a stimulus set is checked rather
than trusted: each social robot is judged by the signature rules of docs/SIGNATURES.md on the stimulus's
*own* trajectory, the discrete states its sidecar records (the discretised MuJoCo states the planner acted
on), against the discrete run of its neutral counterpart: the same layout, goals, levels, planner
settings, seed and number of steps, that robot's social goal set to neutral. The counterpart runs are
kept in the run store under ``<set>/signatures/runs``, so a second check of the same set runs nothing.

``socialmdp render --check-signatures`` and ``socialmdp demo`` call `check_stimuli` after rendering;
``socialmdp check DIR`` checks a set rendered before.
"""

from __future__ import annotations

import json
from collections import defaultdict
from collections.abc import Collection, Mapping, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from socialmdp.atomic import atomic_write, write_csv_atomic
from socialmdp.inference.experiments.signature_report import verdict_rows
from socialmdp.inference.experiments.signature_runs import run_all
from socialmdp.inference.experiments.signatures import (
    RunKey,
    Verdict,
    runs_needed,
    shared_trajectories,
    verdicts,
)
from socialmdp.inference.observers.observer import Episode
from socialmdp.settings import Settings
from socialmdp.stimuli.batch import load_manifest, sha256_file

#: Sub-folder of a stimulus set holding the check's counterpart runs and its report.
CHECK_DIR = "signatures"


@dataclass(frozen=True)
class StimulusCheck:
    """The verdicts of one stimulus's social robots.

    Attributes:
        stem: The video's stem (its manifest id).
        label: What the stimulus is labelled with, e.g. ``"yellow exchange, red exchange"``.
        verdicts: One `Verdict` per social robot of level >= 1 (none for two neutral robots).
        same_as: The stems of the set's other stimuli that show the same trajectory.
    """

    stem: str
    label: str
    verdicts: tuple[Verdict, ...]
    same_as: tuple[str, ...] = ()

    @property
    def shows(self) -> bool:
        """Every social robot's signature holds and it does its interaction's visible act (`Verdict.shown`;
        a stimulus without social robots shows its label)."""
        return all(v.shown for v in self.verdicts)

    def line(self) -> str:
        """One line for a terminal: the stem, each robot's verdict, the stimuli it is the same video as."""
        parts = [f"{v.robot} {v.social.value} {'shows' if v.shown else 'does NOT show'}{_why(v)}"
                 for v in self.verdicts]
        parts = parts or [f"{self.label}, no social robot to judge"]
        if self.same_as:
            parts.append(f"the same trajectory as {', '.join(self.same_as)}")
        return f"{self.stem}: {'; '.join(parts)}"


def _why(v: Verdict) -> str:
    """Why a robot's verdict does not show, where a few words say it ("" otherwise)."""
    if v.identical and not v.holds:
        return " (acts as when neutral)"
    if v.holds and not v.acts_visibly:
        return (" (its signature holds, but it never pushes an object of the other's goal toward the other's "
                "landmark)")
    return ""


def sidecar_episode(sidecar: Mapping[str, Any]) -> Episode:
    """The discrete episode a stimulus sidecar records: its steps' cells and actions, its final cells and
    the robots' true types and levels (`socialmdp.stimuli.stimulus` writes them).

    Raises:
        ValueError: naming the field the sidecar lacks.
    """
    scenario = sidecar.get("scenario")
    if not isinstance(scenario, Mapping) or "layout" not in scenario:
        raise ValueError("stimulus sidecar has no 'scenario' with a 'layout': not a socialmdp stimulus")
    return Episode.from_json({**sidecar, "schema_version": 1, "layout": scenario["layout"]})


def _label(episode: Episode) -> str:
    yellow, red = episode.truth
    return f"yellow {yellow.social.value}, red {red.social.value}"


def _read_set(out_dir: Path, stems: Collection[str] | None = None) -> list[tuple[str, Episode, Settings]]:
    """Every stimulus of a batch folder (or those of ``stems``) with its settings, each video and sidecar the
    one its manifest lists.

    Raises:
        ValueError: the manifest is unreadable, or some video or sidecar is missing, does not match its
            manifest sha256 (a file replaced or edited after rendering) or is not a stimulus sidecar; one line
            naming every such file.
    """
    entries = load_manifest(out_dir)
    if stems is not None:  # a stem the manifest lacks (its job failed) is not judged
        wanted = set(stems)
        entries = {stem: entry for stem, entry in entries.items() if stem in wanted}
    if not entries:
        raise ValueError(f"{out_dir} has no {out_dir / 'manifest.json'} with rendered stimuli")
    problems = [problem for entry in entries.values() if (problem := _entry_problem(out_dir, entry))]
    if problems:
        more = f" (and {len(problems) - 3} more)" if len(problems) > 3 else ""
        raise ValueError(f"{out_dir}: {len(problems)} of {len(entries)} stimuli cannot be checked: "
                         f"{'; '.join(problems[:3])}{more}; `socialmdp render` with the set's own flags "
                         "redoes exactly these")
    found = []
    for stem, entry in entries.items():
        sidecar_path = out_dir / entry["sidecar"]
        try:
            sidecar = json.loads(sidecar_path.read_text(encoding="utf-8"))
            episode = sidecar_episode(sidecar)
            settings = Settings.from_record(sidecar["settings"])
        except (ValueError, KeyError, TypeError) as err:
            raise ValueError(f"{sidecar_path}: not a socialmdp stimulus sidecar ({err})") from None
        if episode.truth is None or episode.levels is None:
            raise ValueError(f"{entry['sidecar']}: the sidecar does not say the robots' types and levels")
        found.append((stem, episode, settings))
    return found


def _entry_problem(out_dir: Path, entry: Mapping[str, Any]) -> str:
    """What keeps a manifest entry's files from being checked ("" when they are the files it lists)."""
    for kind, name_key, digest_key in (("video", "file", "sha256"), ("sidecar", "sidecar", "sidecar_sha256")):
        name = entry.get(name_key)
        if not isinstance(name, str) or not (out_dir / name).is_file():
            return f"{entry['id']}: its {kind} {name!r} is missing"
        if sha256_file(out_dir / name) != entry.get(digest_key):
            return (f"{entry['id']}: its {kind} {name} is not the one rendered (sha256 differs from the "
                    "manifest)")
    return ""


def check_stimuli(out_dir: str | Path, workers: int = 1, stems: Collection[str] | None = None
                  ) -> list[StimulusCheck]:
    """Judges every stimulus of a rendered set (see the module docstring) and writes the report.

    Args:
        out_dir: A batch folder (``manifest.json``, videos and sidecars).
        workers: Processes for the counterpart runs.
        stems: Judge only these stimuli (a command's own videos in a folder that holds others too).

    Returns:
        One `StimulusCheck` per stimulus, in manifest order. ``<out_dir>/signatures/stimuli.csv`` (a row per
        social robot) and ``stimuli.md`` (a line per stimulus) are written.
    """
    out_dir = Path(out_dir)
    stimuli = _read_set(out_dir, stems)
    # Counterparts are run per (planner, seed, steps): the settings a stimulus was made with.
    groups: dict[tuple, list[int]] = defaultdict(list)
    for i, (_, episode, settings) in enumerate(stimuli):
        groups[(settings.planner, settings.seed, episode.n_steps)].append(i)
    checks: dict[int, StimulusCheck] = {}
    for (planner, seed, steps), members in groups.items():
        cases = [(stimuli[i][0], _key(stimuli[i][1])) for i in members]
        counterparts = list(dict.fromkeys(k for _, case in cases for k in runs_needed([case])[1:]))
        episodes = run_all(counterparts, planner, seed, steps, out_dir / CHECK_DIR, workers)
        for i, (stem, case) in zip(members, cases, strict=True):
            found = verdicts([(stem, case)], {**episodes, case: stimuli[i][1]}, planner.params)
            checks[i] = StimulusCheck(stem, _label(stimuli[i][1]), tuple(found))
    shared = {stem: group for group in shared_trajectories((stem, ep) for stem, ep, _ in stimuli)
              for stem in group}
    result = [replace(c, same_as=tuple(s for s in shared.get(c.stem, ()) if s != c.stem))
              for c in (checks[i] for i in sorted(checks))]
    write_report(result, out_dir / CHECK_DIR)
    return result


def _key(episode: Episode) -> RunKey:
    return RunKey(episode.layout, *episode.truth, tuple(episode.levels))


def write_report(checks: Sequence[StimulusCheck], folder: Path) -> tuple[Path, Path]:
    """Writes ``stimuli.csv`` (a row per judged robot) and ``stimuli.md`` (a line per stimulus)."""
    folder.mkdir(parents=True, exist_ok=True)
    csv_path, md_path = folder / "stimuli.csv", folder / "stimuli.md"
    write_csv_atomic(csv_path, verdict_rows([v for c in checks for v in c.verdicts]))
    shown = sum(c.shows for c in checks)
    lines = ["# Do the stimuli show their labels?", "",
             f"{shown} of {len(checks)} stimuli show the interaction of every social robot "
             "(rules: docs/SIGNATURES.md; each robot against its neutral counterpart).", ""]
    lines += [f"- {c.line()}" for c in checks]
    atomic_write(md_path, lambda p: p.write_text("\n".join(lines) + "\n"))
    return csv_path, md_path


def print_checks(checks: Sequence[StimulusCheck], folder: Path) -> None:
    """The check's outcome on the terminal, a line per stimulus, and where the report is."""
    shown = sum(c.shows for c in checks)
    print(f"signatures: {shown} of {len(checks)} stimuli show the interaction of every social robot")
    for c in checks:
        print(f"  {c.line()}")
    print(f"  report: {folder / 'stimuli.md'}, {folder / 'stimuli.csv'}")
