"""Fixtures of the study tests: a small stimulus set made without MuJoCo (real H.264 web MP4s, sidecars in the
render's format, a manifest with sha256), and a study built from it."""

from __future__ import annotations

import hashlib
import json
import threading
from pathlib import Path

import imageio.v2 as imageio
import numpy as np
import pytest

from socialmdp.study.build import StudyOptions, build_study, library_versions, node_modules
from socialmdp.study.server import make_server

GOALS = ("construction_site", "tree")   # the paper's landmark goals, as a render's hypotheses name them
SOCIAL = ("neutral", "cooperation", "conflict", "competition", "coercion", "exchange")
FPS = 30
FRAMES_PER_STEP = 6  # 0.2 s per step: the browser test stays short


def _sha(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def write_video(path: Path, steps: int, shade: int) -> int:
    """A web-encoded MP4 (H.264, yuv420p, +faststart), one grey level per step; returns its frames."""
    frames = steps * FRAMES_PER_STEP
    writer = imageio.get_writer(path, format="FFMPEG", fps=FPS, codec="libx264", pixelformat="yuv420p",
                                macro_block_size=16, ffmpeg_log_level="error",
                                output_params=["-profile:v", "high", "-movflags", "+faststart"])
    for i in range(frames):
        writer.append_data(np.full((96, 128, 3), (shade + 40 * (i // FRAMES_PER_STEP)) % 256, np.uint8))
    writer.close()
    return frames


def sidecar(stem: str, scenario: int, steps: int, variant: str | None, levels=(2, 2)) -> dict:
    """A sidecar with the fields a study reads, laid out as `socialmdp.stimuli.stimulus` writes them."""
    agents = {"yellow": {"goal": "tree", "social": "neutral", "level": levels[0]},
              "red": {"goal": "construction_site", "social": "cooperation", "level": levels[1]}}
    if variant == "swap":
        agents = {"yellow": agents["red"], "red": agents["yellow"]}
    side = {
        "schema_version": 1, "kind": "socialmdp.stimulus",
        "video": {"file": f"{stem}.mp4", "codec": "h264", "pix_fmt": "yuv420p", "fps": float(FPS),
                  "frames": steps * FRAMES_PER_STEP, "encoding": {"name": "web"}},
        "timing": {"frames_per_step": FRAMES_PER_STEP, "lead_frames": 0},
        "scenario": {"number": scenario, "name": f"scenario {scenario:02d}"},
        "agents": agents,
        "hypotheses": [f"{g}|{s}" for g in GOALS for s in SOCIAL],
        "steps": [{"t": k, "first_frame": k * FRAMES_PER_STEP, "last_frame": (k + 1) * FRAMES_PER_STEP - 1,
                   "onset": k * FRAMES_PER_STEP / FPS} for k in range(steps)],
    }
    if variant is not None:
        side["variant"] = {"name": variant, "of": stem.rsplit("_", 1)[0]}
    return side


def write_set(folder: Path, scenarios=(1, 2), steps: int = 2, variants=("mirror", "swap")) -> Path:
    """A rendered set as `socialmdp render --encoding web --variants ...` lays it out."""
    folder.mkdir(parents=True, exist_ok=True)
    jobs = []
    for n in scenarios:
        base = f"s{n:02d}_y2_r2_stage"
        for variant in (None, *variants):
            stem = base if variant is None else f"{base}_{variant}"
            frames = write_video(folder / f"{stem}.mp4", steps, 30 * n + len(jobs))
            (folder / f"{stem}.json").write_text(json.dumps(sidecar(stem, n, steps, variant)))
            entry = {"id": stem, "file": f"{stem}.mp4", "sidecar": f"{stem}.json", "frames": frames,
                     "sha256": _sha(folder / f"{stem}.mp4"), "sidecar_sha256": _sha(folder / f"{stem}.json")}
            if variant is not None:
                entry["variant_of"] = base
            jobs.append(entry)
    (folder / "manifest.json").write_text(json.dumps({"schema_version": 1, "jobs": jobs}, indent=1))
    return folder


def jspsych_installed() -> bool:
    try:
        library_versions(node_modules())
    except ValueError:
        return False
    return True


NO_JSPSYCH = "jsPsych is not installed (make setup runs npm ci in socialmdp/study/web)"
needs_jspsych = pytest.mark.skipif(not jspsych_installed(), reason=NO_JSPSYCH)


@pytest.fixture(scope="session")
def stimulus_set(tmp_path_factory) -> Path:
    return write_set(tmp_path_factory.mktemp("stimuli") / "set")


@pytest.fixture
def study(stimulus_set, tmp_path) -> Path:
    if not jspsych_installed():
        pytest.skip(NO_JSPSYCH)
    return build_study(stimulus_set, tmp_path / "study", StudyOptions(lists=3))


def scripted(video: dict, step: int, shown: str) -> dict:
    """A scripted participant's answer: confidences that name the video, step and robot (so that they can be
    found again downstream), cooperation always on top, and the first goal the video offers."""
    base = 3 * step + (0 if shown == "yellow" else 1)
    values = {s: base + i for i, s in enumerate(SOCIAL)}
    values["cooperation"] = 90 + step
    values["goal"] = video["goals"][0]
    return values


def answers_csv(study: Path, participant: str, number: int, answer=scripted, drop: int = 0) -> str:
    """The CSV the page would save for ``participant`` on list ``number`` (its last ``drop`` rows left
    out)."""
    meta = json.loads((study / "study.json").read_text())
    videos = {v["id"]: v for v in meta["videos"]}
    rows = [",".join(meta["columns"])]
    for trial, vid in enumerate(meta["lists"][number - 1], start=1):
        v = videos[vid]
        for step in range(1, len(v["pauses"]) + 1):
            for shown in ("yellow", "red"):
                a = answer(v, step, shown)
                role = v["roles"][0 if shown == "yellow" else 1]
                row = {"participant": participant, "list": number, "trial": trial, "video": vid,
                       "variant": v["variant"], "scenario": v["scenario"], "yellow_level": v["levels"][0],
                       "red_level": v["levels"][1], "step": step, "robot": role, "shown_as": shown,
                       "rt_ms": 1000, **a}
                rows.append(",".join(str(row[c]) for c in meta["columns"]))
    if drop:
        rows = rows[:-drop]
    return "\n".join(rows) + "\n"


@pytest.fixture
def served(study):
    """The study's pilot server on a free local port, in a thread; its base URL."""
    srv = make_server(study, port=0, quiet=True)
    thread = threading.Thread(target=srv.serve_forever, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{srv.server_address[1]}"
    srv.shutdown()
    srv.server_close()
    thread.join(5)
