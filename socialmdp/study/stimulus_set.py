"""A rendered stimulus set as a study sees it: each video's question times, robots and goals, checked against
its ``manifest.json``.

Only the set's own files are read (the manifest, the sidecars, the videos), never the scenarios: a study can
be built from any set ``socialmdp render --encoding web`` made, on any map.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from socialmdp.stimuli.batch import sha256_file

#: The robots, in the order every table of the study lists them (`socialmdp.world.layout.AGENTS`).
ROBOTS: tuple[str, str] = ("yellow", "red")
#: The manifest a render writes beside its videos (`socialmdp.stimuli.batch.MANIFEST_NAME`).
MANIFEST_NAME = "manifest.json"
MANIFEST_SCHEMA_VERSION = 1
#: The only encoding a browser study accepts (H.264 High, yuv420p, +faststart).
WEB_ENCODING = "web"
#: The name of a video that is no variant.
ORIGINAL = "original"


@dataclass(frozen=True)
class StudyVideo:
    """One video of the set, with what the study needs to play it and ask about it.

    Attributes:
        id: The manifest id (the file stem), e.g. ``s35_y2_r2_stage_swap``.
        file: The MP4's file name.
        poster: The poster's file name, or None.
        original: The id of the video this one is a variant of (its own id for an original).
        variant: ``original``, ``mirror``, ``swap``, ``top`` or ``stage``.
        scenario: The paper scenario number, or None for a scenario file.
        levels: ``(yellow, red)`` levels of the original's robots.
        roles: ``roles[i]`` is the original's robot shown in colour ``ROBOTS[i]``: ``("red", "yellow")`` in a
            swap variant (its robots' colours are exchanged), else ``("yellow", "red")``.
        fps: Frames per second.
        pauses: ``[S]`` video seconds at which the question is asked: ``pauses[k]`` shows the middle of step
            k's last frame, after which the participant has seen steps ``0..k`` (a rating at step ``k + 1``,
            as `socialmdp.inference.experiments.evaluation.HumanRatings` counts).
        goals: The physical goals a robot may have, e.g. ``tree`` (from the sidecar's hypotheses).
        sha256: The video's hash, as the manifest lists it.
    """

    id: str
    file: str
    poster: str | None
    original: str
    variant: str
    scenario: int | None
    levels: tuple[int, int]
    roles: tuple[str, str]
    fps: float
    pauses: tuple[float, ...]
    goals: tuple[str, ...]
    sha256: str

    @property
    def steps(self) -> int:
        """Number of questions: one after every step."""
        return len(self.pauses)

    def role_of(self, robot: str) -> str:
        """The original's robot that the robot shown as ``robot`` plays."""
        return self.roles[ROBOTS.index(robot)]

    def to_json(self) -> dict[str, Any]:
        """The video as the page and the study file describe it."""
        return {"id": self.id, "file": self.file, "poster": self.poster, "original": self.original,
                "variant": self.variant, "scenario": self.scenario, "levels": list(self.levels),
                "roles": list(self.roles), "fps": self.fps, "pauses": list(self.pauses),
                "goals": list(self.goals), "sha256": self.sha256}

    @classmethod
    def from_json(cls, data: dict[str, Any]) -> StudyVideo:
        """The inverse of `to_json`."""
        return cls(id=data["id"], file=data["file"], poster=data.get("poster"), original=data["original"],
                   variant=data["variant"], scenario=data["scenario"], levels=tuple(data["levels"]),
                   roles=tuple(data["roles"]), fps=float(data["fps"]), pauses=tuple(data["pauses"]),
                   goals=tuple(data["goals"]), sha256=data["sha256"])


def read_manifest(folder: Path) -> list[dict[str, Any]]:
    """The entries of a set's manifest, in its order.

    Raises:
        ValueError: no folder, no manifest, a manifest that is not one (schema, JSON), or one without videos.
    """
    if not folder.is_dir():
        raise ValueError(f"--stimuli {str(folder)!r} is not a folder")
    path = folder / MANIFEST_NAME
    if not path.is_file():
        raise ValueError(f"--stimuli {str(folder)!r} has no {MANIFEST_NAME}: not a rendered stimulus set "
                         f"(make one with `socialmdp render --encoding web --out {folder}`)")
    try:
        payload = json.loads(path.read_text(encoding="utf-8"))
        if payload.get("schema_version") != MANIFEST_SCHEMA_VERSION:
            raise ValueError(f"schema_version {payload.get('schema_version')!r}, "
                             f"expected {MANIFEST_SCHEMA_VERSION}")
        jobs = payload["jobs"]
        if not all(isinstance(j, dict) and {"id", "file", "sidecar", "sha256", "sidecar_sha256"} <= set(j)
                   for j in jobs):
            raise ValueError("an entry lacks id, file, sidecar or a sha256")
    except (ValueError, KeyError, TypeError, AttributeError) as e:
        raise ValueError(f"{path}: not a stimulus manifest ({e})") from None
    if not jobs:
        raise ValueError(f"{path} lists no video")
    return jobs


def read_stimulus_set(folder: str | Path) -> list[StudyVideo]:
    """Every video of a rendered set, each checked against its manifest entry.

    Args:
        folder: What ``socialmdp render --encoding web --out`` wrote.

    Returns:
        The videos in manifest order.

    Raises:
        ValueError: one line naming the first problem: no manifest, a missing video or sidecar, a file whose
            sha256 is not the manifest's, a video that is not web-encoded, a sidecar without step onsets.
    """
    folder = Path(folder)
    return [_video(folder, entry) for entry in read_manifest(folder)]


def _video(folder: Path, entry: dict[str, Any]) -> StudyVideo:
    video, sidecar = folder / entry["file"], folder / entry["sidecar"]
    for path, what in ((video, "video"), (sidecar, "sidecar")):
        if not path.is_file():
            raise ValueError(f"{folder / MANIFEST_NAME} lists {what} {path.name!r}, which is missing")
    if sha256_file(sidecar) != entry["sidecar_sha256"]:
        raise ValueError(f"sidecar {sidecar} does not match its sha256 in {MANIFEST_NAME} "
                         f"(edited or re-rendered by hand? render the set again)")
    if sha256_file(video) != entry["sha256"]:
        raise ValueError(f"video {video} does not match its sha256 in {MANIFEST_NAME} "
                         f"(edited or re-rendered by hand? render the set again)")
    try:
        side = json.loads(sidecar.read_text(encoding="utf-8"))
        return _from_sidecar(entry, side, folder)
    except (KeyError, TypeError, IndexError, json.JSONDecodeError) as e:
        raise ValueError(f"sidecar {sidecar} is not a stimulus sidecar (no {e})") from None


def _from_sidecar(entry: dict[str, Any], side: dict[str, Any], folder: Path) -> StudyVideo:
    name = f"sidecar {folder / entry['sidecar']}"
    if side.get("kind") != "socialmdp.stimulus":
        raise ValueError(f"{name} is not a stimulus sidecar (kind {side.get('kind')!r})")
    encoding = (side["video"].get("encoding") or {}).get("name")
    if encoding != WEB_ENCODING:
        raise ValueError(f"video {folder / entry['file']} is encoded {encoding!r}, not for the web: render "
                         f"the set with --encoding web")
    fps = float(side["video"]["fps"])
    steps = side["steps"]
    if not steps or any("last_frame" not in s or "onset" not in s for s in steps):
        raise ValueError(f"{name} has no step onsets (steps[k].onset): render it again with this version")
    variant = (side.get("variant") or {}).get("name", ORIGINAL)
    roles = ("red", "yellow") if variant == "swap" else ROBOTS
    agents = side["agents"]
    level = {roles[i]: int(agents[robot]["level"]) for i, robot in enumerate(ROBOTS)}
    goals = list(dict.fromkeys(h.split("|")[0] for h in side.get("hypotheses", ())))
    if not goals:
        raise ValueError(f"{name} lists no hypotheses: the physical goals to ask about are unknown")
    number = side.get("scenario", {}).get("number")
    return StudyVideo(id=entry["id"], file=entry["file"], poster=entry.get("poster"),
                      original=entry.get("variant_of") or entry["id"], variant=variant,
                      scenario=None if number is None else int(number),
                      levels=(level["yellow"], level["red"]), roles=roles, fps=fps,
                      pauses=tuple(round((int(s["last_frame"]) + 0.5) / fps, 6) for s in steps),
                      goals=tuple(goals), sha256=entry["sha256"])
