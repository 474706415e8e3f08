"""A study's data: the study file, one CSV per participant (checked line by line), and the ratings the
evaluation reads (`socialmdp.inference.experiments.evaluation.HumanRatings`).

A participant's CSV has one row per video, question and robot, columns `DATA_COLUMNS`:
``robot`` is the robot of the *original* video whose confidences the row holds, ``shown_as`` the colour it
had on screen (they differ in a swap variant, whose robots' colours are exchanged), ``step`` the number of
steps seen (1 after the first step, as `HumanRatings` counts), one column per social goal (``neutral`` is
"no interaction"), each a confidence on the study's scale (0-100), and ``goal`` the physical goal chosen.
With ``scenario``, ``step``, ``robot`` and the six confidences it is also a ratings CSV of the existing
format (`socialmdp.inference.experiments.evaluation.read_human_ratings`).
"""

from __future__ import annotations

import csv
import io
import json
import math
from collections import defaultdict
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from socialmdp.inference.experiments.evaluation import HumanRatings
from socialmdp.inference.observers.observer import SOCIAL_NAMES
from socialmdp.study.design import check_participant_id
from socialmdp.study.stimulus_set import ROBOTS, StudyVideo

STUDY_FILE = "study.json"
STUDY_KIND = "socialmdp.study"
STUDY_SCHEMA_VERSION = 1
DATA_DIR = "data"
DATA_COLUMNS: tuple[str, ...] = ("participant", "list", "trial", "video", "variant", "scenario",
                                 "yellow_level", "red_level", "step", "robot", "shown_as",
                                 *SOCIAL_NAMES, "goal", "rt_ms")
#: Largest submission the server and the reader accept (a 144-video, 30-step study is about 2 MB).
MAX_SUBMISSION_BYTES = 16 << 20


@dataclass(frozen=True)
class Study:
    """What ``study.json`` says: the videos, the lists and the rating scale.

    Attributes:
        folder: The study folder.
        videos: By id.
        lists: ``lists[s]`` the video ids of list ``s + 1``, in the order shown.
        scale: ``(lowest, highest)`` confidence.
    """

    folder: Path
    videos: dict[str, StudyVideo]
    lists: tuple[tuple[str, ...], ...]
    scale: tuple[float, float]

    @property
    def data_dir(self) -> Path:
        return self.folder / DATA_DIR


def load_study(folder: str | Path) -> Study:
    """Reads ``STUDY/study.json``.

    Raises:
        ValueError: no study file, or one of another kind or version.
    """
    folder = Path(folder)
    path = folder / STUDY_FILE
    if not path.is_file():
        raise ValueError(f"{str(folder)!r} is not a study folder (no {STUDY_FILE}; make one with "
                         f"`socialmdp study --stimuli DIR --out STUDY`)")
    data = json.loads(path.read_text(encoding="utf-8"))
    if data.get("kind") != STUDY_KIND or data.get("schema_version") != STUDY_SCHEMA_VERSION:
        raise ValueError(f"{path}: not a study file of version {STUDY_SCHEMA_VERSION}")
    videos = {v["id"]: StudyVideo.from_json(v) for v in data["videos"]}
    return Study(folder=folder, videos=videos, lists=tuple(tuple(x) for x in data["lists"]),
                 scale=(float(data["scale"]["min"]), float(data["scale"]["max"])))


@dataclass(frozen=True)
class Submission:
    """One participant's checked answers.

    Attributes:
        participant: The id.
        list: The list number (1-based).
        rows: One dict per CSV row, values typed (ints, floats, strings; ``scenario`` None for a scenario
            file), in the file's order.
    """

    participant: str
    list: int
    rows: tuple[dict[str, Any], ...]


def parse_submission(text: str, study: Study, name: str, participant: str | None = None) -> Submission:
    """Checks a participant's CSV against the study and returns it typed.

    Complete means: every video of the participant's list, each at every step for both robots, exactly once,
    and nothing else; every confidence a number on the scale; every goal one the video offers; the video's
    variant, scenario, levels and robot roles as the study has them.

    Args:
        text: The CSV.
        study: The study it belongs to.
        name: The submission's name in messages (its file, or the participant).
        participant: The id it must carry (the file name or the URL), or None.

    Raises:
        ValueError: one line naming the first problem and its line (the header is line 1).
    """
    reader, header = _submission_reader(text, name)
    rows: list[dict[str, Any]] = []
    seen: dict[str, set[tuple[int, str]]] = defaultdict(set)
    for line, raw in enumerate(reader, start=2):
        if None in raw or any(v is None for v in raw.values()):
            raise ValueError(f"submission {name} line {line}: {len(header)} fields expected")
        where = f"submission {name} line {line}"
        answer = _answer({k.strip(): v.strip() for k, v in raw.items()}, study, where, participant,
                         rows[0] if rows else None)
        key = (answer["step"], answer["shown_as"])
        if key in seen[answer["video"]]:
            raise ValueError(f"{where}: video {answer['video']} step {answer['step']} {answer['shown_as']} "
                             "answered twice")
        seen[answer["video"]].add(key)
        rows.append(answer)
    if not rows:
        raise ValueError(f"submission {name}: no answers")
    number = rows[0]["list"]
    _check_complete(study, name, number, seen)
    return Submission(participant=rows[0]["participant"], list=number, rows=tuple(rows))


def _submission_reader(text: str, name: str) -> tuple[csv.DictReader, list[str]]:
    """A reader of the CSV's rows and its header, once the size and the columns are known to be right."""
    if len(text.encode("utf-8")) > MAX_SUBMISSION_BYTES:
        raise ValueError(f"submission {name}: larger than {MAX_SUBMISSION_BYTES} bytes")
    reader = csv.DictReader(io.StringIO(text.lstrip("\ufeff")))
    header = [h.strip() for h in reader.fieldnames or []]
    missing = [c for c in DATA_COLUMNS if c not in header]
    if missing:
        raise ValueError(f"submission {name}: missing column {missing[0]!r} (a study CSV has "
                         f"{', '.join(DATA_COLUMNS)})")
    return reader, header


def _answer(row: dict[str, str], study: Study, where: str, participant: str | None,
            first: dict[str, Any] | None) -> dict[str, Any]:
    """One line of a submission, checked against the study and the submission's ``first`` answer, typed.

    Raises:
        ValueError: starting with ``where``, naming the field and its value.
    """
    who = row["participant"]
    try:
        check_participant_id(who)
    except ValueError as e:
        raise ValueError(f"{where}: {e}") from None
    if participant is not None and who != participant:
        raise ValueError(f"{where}: participant {who} in the submission of {participant}")
    if first is not None and who != first["participant"]:
        raise ValueError(f"{where}: a second participant {who!r} (one participant per submission)")
    video = study.videos.get(row["video"])
    if video is None:
        raise ValueError(f"{where}: unknown video {row['video']!r}")
    try:
        typed = {"participant": who, "list": int(row["list"]), "trial": int(row["trial"]),
                 "video": video.id, "step": int(row["step"]), "rt_ms": float(row["rt_ms"] or "nan")}
        for c in SOCIAL_NAMES:
            typed[c] = float(row[c])
    except ValueError:
        raise ValueError(f"{where}: list, trial, step, rt_ms and the confidences must be "
                         f"numbers") from None
    lo, hi = study.scale
    for c in SOCIAL_NAMES:
        if not (math.isfinite(typed[c]) and lo <= typed[c] <= hi):
            raise ValueError(f"{where}: confidence {c}={row[c]} is outside the scale {lo:g}-{hi:g}")
    shown = row["shown_as"]
    if shown not in ROBOTS:
        raise ValueError(f"{where}: shown_as {shown!r} is not a robot ({', '.join(ROBOTS)})")
    expect = {"variant": video.variant, "scenario": "" if video.scenario is None else str(video.scenario),
              "yellow_level": str(video.levels[0]), "red_level": str(video.levels[1]),
              "robot": video.role_of(shown)}
    for c, want in expect.items():
        if row[c] != want:
            raise ValueError(f"{where}: {c} {row[c]!r} is not video {video.id}'s ({want!r})")
    if row["goal"] not in video.goals:
        raise ValueError(f"{where}: goal {row['goal']!r} is not one of {', '.join(video.goals)}")
    if not 1 <= typed["step"] <= video.steps:
        raise ValueError(f"{where}: step {typed['step']} is outside video {video.id}'s 1-{video.steps}")
    if first is not None and typed["list"] != first["list"]:
        raise ValueError(f"{where}: list {typed['list']}, but line 2 says {first['list']}")
    return {**typed, "variant": video.variant, "scenario": video.scenario,
            "yellow_level": video.levels[0], "red_level": video.levels[1],
            "robot": video.role_of(shown), "shown_as": shown, "goal": row["goal"]}


def _check_complete(study: Study, name: str, number: int, seen: dict[str, set[tuple[int, str]]]) -> None:
    """That list ``number`` exists and the answers ``seen`` (video: (step, robot)) are exactly its videos,
    each at every step for both robots."""
    if not 1 <= number <= len(study.lists):
        raise ValueError(f"submission {name}: list {number} does not exist (1-{len(study.lists)})")
    wanted = study.lists[number - 1]
    extra = sorted(set(seen) - set(wanted))
    if extra:
        raise ValueError(f"submission {name}: video {extra[0]} is not in list {number}")
    for vid in wanted:
        video = study.videos[vid]
        answered = seen.get(vid, set())
        lacking = [(t, r) for t in range(1, video.steps + 1) for r in ROBOTS if (t, r) not in answered]
        if lacking:
            t, r = lacking[0]
            raise ValueError(f"submission {name}: missing steps: video {vid} has no answer for {r} at "
                             f"step {t} ({len(lacking)} of {2 * video.steps} missing)")


def read_submission(path: Path, study: Study) -> Submission:
    """`parse_submission` of a stored file, whose name (``<participant>.csv``) gives the participant."""
    try:
        text = path.read_bytes().decode("utf-8")
    except UnicodeDecodeError:
        raise ValueError(f"submission {path}: not UTF-8 text") from None
    return parse_submission(text, study, str(path), participant=path.stem)


def submissions(data_dir: Path, study: Study) -> list[Submission]:
    """Every stored submission of a data folder (``*.csv``, by name; hidden temporary files skipped)."""
    return [read_submission(p, study) for p in sorted(data_dir.glob("*.csv")) if not p.name.startswith(".")]


@dataclass(frozen=True)
class StudyRatings:
    """A study's data as the evaluation reads it.

    Attributes:
        ratings: The mean confidence over participants per scenario, step and robot (the original's).
        last: ``[P]`` answers at each video's last step, one per participant, video and robot, as arrays:
            ``scenario``, ``robot`` (0 yellow, 1 red), ``social`` ``[P, 6]`` and ``goal`` (strings).
        participants: The ids, in file order.
    """

    ratings: HumanRatings
    last: dict[str, np.ndarray]
    participants: tuple[str, ...]


def is_study_data(path: Path) -> bool:
    """Whether ``path`` is a study's data folder (a folder with ``study.json`` beside it)."""
    return path.is_dir() and (path.parent / STUDY_FILE).is_file()


def read_study_ratings(data_dir: str | Path, known: Iterable[int], yellow_level: int | None = None,
                       red_level: int | None = None) -> StudyRatings:
    """The ratings of ``STUDY/data`` for the evaluation: every submission checked, then averaged.

    Args:
        data_dir: The data folder (``study.json`` in the folder above it).
        known: The scenario numbers evaluated.
        yellow_level: Keep only videos whose original yellow robot has this level (None: any).
        red_level: The same for red.

    Raises:
        ValueError: one line: not a data folder, no submission, a bad submission, an unknown scenario, a
            video without a scenario number, or one scenario rated at two pairs of levels.
    """
    data_dir = Path(data_dir)
    if not is_study_data(data_dir):
        raise ValueError(f"--human-ratings {str(data_dir)!r}: a folder, but not a study's data folder "
                         f"(no {STUDY_FILE} beside it)")
    study = load_study(data_dir.parent)
    subs = submissions(data_dir, study)
    if not subs:
        raise ValueError(f"--human-ratings {str(data_dir)!r}: no submission (*.csv) yet")
    known = set(known)
    rows = [r for s in subs for r in s.rows
            if (yellow_level is None or r["yellow_level"] == yellow_level)
            and (red_level is None or r["red_level"] == red_level)]
    if not rows:
        raise ValueError(f"--human-ratings {str(data_dir)!r}: no video at yellow level {yellow_level}, "
                         f"red level {red_level}")
    levels: dict[int, set[tuple[int, int]]] = defaultdict(set)
    for r in rows:
        if r["scenario"] is None:
            raise ValueError(f"--human-ratings: video {r['video']} has no scenario number (a scenario file): "
                             f"the evaluation scores the paper's scenarios")
        if r["scenario"] not in known:
            raise ValueError(f"--human-ratings: video {r['video']} shows scenario {r['scenario']}, which is "
                             f"not evaluated (--scenarios)")
        levels[r["scenario"]].add((r["yellow_level"], r["red_level"]))
    for n, pairs in levels.items():
        if len(pairs) > 1:
            shown = ", ".join(f"yellow {y} red {r}" for y, r in sorted(pairs))
            raise ValueError(f"--human-ratings: scenario {n} was rated at several levels ({shown}): "
                             f"choose one with --yellow-level/--red-level")
    sums: dict[tuple[int, int, int], list[np.ndarray]] = defaultdict(list)
    for r in rows:
        sums[(r["scenario"], r["step"], ROBOTS.index(r["robot"]))].append([r[c] for c in SOCIAL_NAMES])
    keys = sorted(sums)
    ratings = HumanRatings(scenario=np.array([k[0] for k in keys]), step=np.array([k[1] for k in keys]),
                           robot=np.array([k[2] for k in keys]),
                           social=np.array([np.mean(sums[k], axis=0) for k in keys])
                           .reshape(-1, len(SOCIAL_NAMES)))
    final = [r for r in rows if r["step"] == study.videos[r["video"]].steps]
    last = {"scenario": np.array([r["scenario"] for r in final]),
            "robot": np.array([ROBOTS.index(r["robot"]) for r in final]),
            "social": np.array([[r[c] for c in SOCIAL_NAMES] for r in final]).reshape(-1, len(SOCIAL_NAMES)),
            "goal": np.array([r["goal"] for r in final])}
    return StudyRatings(ratings=ratings, last=last, participants=tuple(s.participant for s in subs))


def ratings_csv(ratings: HumanRatings) -> str:
    """The ratings in the existing CSV format
    (`socialmdp.inference.experiments.evaluation.RATING_COLUMNS`)."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["scenario", "step", "robot", *SOCIAL_NAMES])
    for n, t, k, s in zip(ratings.scenario, ratings.step, ratings.robot, ratings.social, strict=True):
        w.writerow([int(n), int(t), ROBOTS[int(k)], *(f"{v:.6g}" for v in s)])
    return buf.getvalue()


def check_study_steps(ratings: HumanRatings, lengths: dict[int, int], data_dir: Path) -> None:
    """Refuses ratings of a step beyond the evaluated episode (a study of 30-step videos scored with
    ``--steps 10``, say), naming the scenario and both lengths."""
    for n, t in zip(ratings.scenario, ratings.step, strict=True):
        if t > lengths[int(n)]:
            raise ValueError(f"--human-ratings {str(data_dir)!r}: scenario {int(n)} is rated at step "
                             f"{int(t)}, beyond its evaluated episode of {lengths[int(n)]} steps (--steps)")
