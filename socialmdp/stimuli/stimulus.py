"""Stimulus videos: one scenario run in MuJoCo, rendered frame by frame into an MP4 and its JSON sidecar."""

from __future__ import annotations

import contextlib
import importlib.metadata
import os
import platform
import subprocess
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path
from typing import Any

# ruff: noqa: I001  (gl must be imported before mujoco: it chooses MUJOCO_GL)
from socialmdp.stimuli import gl  # noqa: F401

import imageio.v2
import imageio_ffmpeg
import mujoco
import numpy as np

from socialmdp.stimuli.batch import Job
from socialmdp.physical.episode import DEFAULT_PLANNER_CONFIG, PhysicalTrajectory, run_physical
from socialmdp.stimuli.render import FrameRenderer, preset_by_name
from socialmdp.physical.scene import DEFAULT_CELL_SIZE, ROOT_BODY
from socialmdp.stimuli.video import (ARCHIVE, DEFAULT_FPS, Encoding, VideoWriter, encoding_by_name,
                                     write_sidecar)
from socialmdp.planning.nested import PlannerConfig
from socialmdp.scenarios import Scenario, paper_scenario
from socialmdp.world.layout import AGENTS

#: Cameras every scene has (``socialmdp.physical.scene``): orthographic from above, perspective from front.
CAMERAS: tuple[str, ...] = ("top", "stage")
#: What a sidecar's ``kind`` field says, so that tools can tell a stimulus sidecar from other JSON.
SIDECAR_KIND = "socialmdp.stimulus"
#: Decimals kept for positions (metres), angles (radians) and times (seconds) in the sidecar, as the
#: episode's own records (``socialmdp.physical.episode.POSE_DECIMALS``).
SIDECAR_DECIMALS = 6


@dataclass(frozen=True)
class RenderSettings:
    """How a stimulus video looks and is encoded.

    Attributes:
        camera: scene camera, one of :data:`CAMERAS`.
        width: frame width in pixels (a multiple of 16, at most the scene's off-screen buffer, 1920).
        height: frame height in pixels (a multiple of 16, at most 1080).
        preset: render preset name (``socialmdp.stimuli.render.PRESETS``: "fast" or "stimulus").
        caption: burn scenario, levels, step and simulated time into each frame's top-left corner. A debugging
            aid: leave it off for videos shown to participants.
        fps: frames per second, of the video and of simulated time (one frame every ``1 / fps`` simulated
            seconds, so the video plays in real time).
        crf: x264 constant rate factor (18: visually lossless).
        encoder_preset: x264 speed preset; "medium" by default, "veryfast" trades file size for speed.
        encoding: "archive" (``crf`` and ``encoder_preset`` above) or "web" (``socialmdp.stimuli.video.WEB``:
            H.264 High, a bit-rate cap, at most 1280x720; its own crf and speed preset).
    """

    camera: str = "stage"
    width: int = 640
    height: int = 480
    preset: str = "stimulus"
    caption: bool = False
    fps: float = DEFAULT_FPS
    crf: int = 18
    encoder_preset: str = "medium"
    encoding: str = "archive"

    def __post_init__(self) -> None:
        encoding_by_name(self.encoding).check_size(self.width, self.height)  # raises naming the problem
        if self.camera not in CAMERAS:
            raise ValueError(f"camera {self.camera!r} is not one of {', '.join(CAMERAS)}")
        preset_by_name(self.preset)  # raises with the known names
        if self.width <= 0 or self.height <= 0 or self.width % 16 or self.height % 16:
            raise ValueError(
                f"size {self.width}x{self.height}: both sides must be positive multiples of 16 "
                "(H.264 macroblocks; e.g. 320x240, 640x480, 1280x720)"
            )
        if not self.fps > 0:
            raise ValueError(f"fps={self.fps} must be positive")

    @property
    def video_encoding(self) -> Encoding:
        """The x264 settings: the named encoding, with ``crf`` and ``encoder_preset`` for "archive"."""
        chosen = encoding_by_name(self.encoding)
        if chosen is not ARCHIVE:
            return chosen
        return replace(chosen, crf=self.crf, encoder_preset=self.encoder_preset)

    @property
    def size(self) -> str:
        """The size as "WIDTHxHEIGHT"."""
        return f"{self.width}x{self.height}"


#: ``after_frame(model, data, record)``: see :func:`render_stimulus`.
FrameHook = Callable[[mujoco.MjModel, mujoco.MjData, Mapping[str, Any]], None]

#: Settings when none are given (frozen, so one shared instance is safe).
DEFAULT_SETTINGS = RenderSettings()


@dataclass
class StimulusTimings:
    """Wall-clock seconds of one stimulus video, by stage.

    Attributes:
        planning: the robots' decisions (state graphs and nested policies), from the trajectory's records.
        simulating: the episode loop less planning and frame work: building the scene, MuJoCo stepping and
            the controllers.
        rendering: ``FrameRenderer.render`` (OpenGL, read-back and caption), setup of the renderer included.
        encoding: handing frames to ffmpeg (time blocked on its pipe) and finishing the file. ffmpeg encodes
            in its own process, so much of its work overlaps the other stages and is not counted here.
        after_frame: the caller's ``after_frame`` hook (not counted in any stage above).
        total: the whole call, sidecar and hook included.
    """

    planning: float = 0.0
    simulating: float = 0.0
    rendering: float = 0.0
    encoding: float = 0.0
    after_frame: float = 0.0
    total: float = 0.0


@dataclass(frozen=True)
class StimulusResult:
    """What :func:`render_stimulus` made.

    Attributes:
        video: the MP4.
        sidecar: its JSON sidecar.
        frames: frames in the video (one record each in the sidecar).
        sim_time: simulated seconds the episode lasted.
        trajectory: the physical episode.
        timings: where the time went.
    """

    video: Path
    sidecar: Path
    frames: int
    sim_time: float
    trajectory: PhysicalTrajectory
    timings: StimulusTimings = field(default_factory=StimulusTimings)


def stimulus_stem(number: int, levels: Sequence[int], camera: str) -> str:
    """Names a paper scenario's video: ``stimulus_stem(35, (2, 1), "top") == "s35_y2_r1_top"``."""
    return f"s{number:02d}_y{levels[0]}_r{levels[1]}_{camera}"


def _round(value: float) -> float:
    return round(float(value), SIDECAR_DECIMALS)


class _PoseReader:
    """Reads ``[x, y, yaw]`` of named top-level bodies (``<entity>/base``) from MuJoCo data, by id."""

    def __init__(self, model: mujoco.MjModel, entities: Sequence[str]) -> None:
        self.entities = tuple(entities)
        self.ids = np.array([model.body(f"{name}/{ROOT_BODY}").id for name in self.entities])

    def read(self, data: mujoco.MjData) -> dict[str, list[float]]:
        xy = data.xpos[self.ids, :2]
        w, x, y, z = data.xquat[self.ids].T
        yaw = np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
        return {
            name: [_round(px), _round(py), _round(a)]
            for name, (px, py), a in zip(self.entities, xy, yaw, strict=True)
        }


def software_versions(backend: str) -> dict[str, str | None]:
    """Versions of what made a video, for its sidecar.

    Args:
        backend: the OpenGL backend's description (``FrameRenderer.backend``).

    Returns:
        ``socialmdp`` (package version), ``socialmdp_git`` (commit of the source tree, or None outside a
        git checkout), ``mujoco``, ``numpy``, ``imageio``, ``ffmpeg``, ``python``, ``platform`` and
        ``gl_backend``.
    """
    try:
        ours = importlib.metadata.version("socialmdp")
    except importlib.metadata.PackageNotFoundError:
        ours = None
    return {
        "socialmdp": ours,
        "socialmdp_git": _git_commit(),
        "mujoco": mujoco.__version__,
        "numpy": np.__version__,
        "imageio": imageio.__version__,
        "ffmpeg": imageio_ffmpeg.get_ffmpeg_version(),
        "python": platform.python_version(),
        "platform": platform.platform(),
        "gl_backend": backend,
    }


_GIT_COMMIT: list[str | None] = []


def _git_commit() -> str | None:
    if not _GIT_COMMIT:
        source = Path(__file__).resolve().parent
        commit = None
        with contextlib.suppress(OSError, subprocess.SubprocessError):
            done = subprocess.run(["git", "-C", str(source), "rev-parse", "HEAD"], capture_output=True,
                                  text=True, timeout=10)
            if done.returncode == 0:
                commit = done.stdout.strip() or None
        _GIT_COMMIT.append(commit)
    return _GIT_COMMIT[0]


def _caption(scenario: Scenario, step: int, steps: int, sim_time: float) -> str:
    label = f"S{scenario.number:02d}" if scenario.number else scenario.name
    return (f"{label} Y{scenario.levels[0]} R{scenario.levels[1]}  step {min(step + 1, steps)}/{steps}  "
            f"t={sim_time:.2f}s")


def _step_frames(frames: Sequence[Mapping[str, Any]], n_steps: int) -> list[dict[str, Any]]:
    """First and last frame of each discrete step (None when a step got no frame)."""
    spans: list[dict[str, Any]] = [{"first_frame": None, "last_frame": None} for _ in range(n_steps)]
    for record in frames:
        step = record["step"]
        if 0 <= step < n_steps:
            span = spans[step]
            if span["first_frame"] is None:
                span["first_frame"] = record["frame"]
                span["start_time"] = record["time"]
            span["last_frame"] = record["frame"]
    return spans


def render_stimulus(
    scenario: Scenario,
    video_path: str | os.PathLike[str],
    sidecar_path: str | os.PathLike[str] | None = None,
    *,
    settings: RenderSettings = DEFAULT_SETTINGS,
    config: PlannerConfig = DEFAULT_PLANNER_CONFIG,
    seed: int = 0,
    steps: int | None = None,
    cell_size: float = DEFAULT_CELL_SIZE,
    episode_options: Mapping[str, Any] | None = None,
    after_frame: FrameHook | None = None,
) -> StimulusResult:
    """Runs ``scenario`` in MuJoCo and records it as a video with a sidecar.

    Frames come from ``run_physical``'s ``on_frame`` hook, one every ``1 / settings.fps`` simulated seconds
    from t = 0; planning pauses the simulation, so the video shows only motion, in real time. Frame ``i`` of
    the MP4 is shown at ``i / fps`` seconds into the video and is the scene at simulated time
    ``sidecar["frames"][i]["time"]``, during discrete step ``sidecar["frames"][i]["step"]``.

    Both files appear only when complete (see ``VideoWriter``); on an error or Ctrl-C nothing is left.

    Args:
        scenario: what to run (its levels and length included).
        video_path: the MP4 to write.
        sidecar_path: the JSON sidecar; default the video's name with ``.json``.
        settings: camera, size, preset, caption, fps and encoder.
        config: planner settings.
        seed: seeds both robots.
        steps: episode length in discrete steps; default the scenario's.
        cell_size: edge of a grid cell in metres.
        episode_options: more keyword arguments of ``socialmdp.physical.episode.run_physical``
            (``step_time_limit``, ``control_hz``, ``infeasible``, ...). Its ``compare_discrete`` is off by
            default here: the extra discrete run would double the planning time, for a report that a
            stimulus does not need; pass ``{"compare_discrete": True}`` to have it in the sidecar.
        after_frame: called as ``after_frame(model, data, record)`` after each frame is encoded, with the
            frame's sidecar record (``frame``, ``time``, ``step``, ``poses``); for live previews or extra
            per-frame measurements. It must not change ``data``; its time is kept apart in the timings.

    Returns:
        The files, frame count, trajectory and timings.

    Raises:
        ValueError: bad settings or frame size for the scene.
        gl.RenderBackendError: no off-screen OpenGL backend works.
    """
    video_path = Path(video_path)
    sidecar_path = video_path.with_suffix(".json") if sidecar_path is None else Path(sidecar_path)
    options = {"compare_discrete": False, **(episode_options or {})}
    n_steps = scenario.steps if steps is None else int(steps)
    if n_steps < 1:
        raise ValueError(f"steps={n_steps} must be >= 1")
    layout = scenario.layout
    movable = tuple(layout.entity_names)
    timings = StimulusTimings()
    start = time.perf_counter()
    with contextlib.ExitStack() as stack:
        writer = stack.enter_context(VideoWriter(video_path, fps=settings.fps,
                                                 encoding=settings.video_encoding))
        state: dict[str, Any] = {}

        def on_frame(model: mujoco.MjModel, data: mujoco.MjData, sim_time: float, step_index: int) -> None:
            t0 = time.perf_counter()
            if "renderer" not in state:
                state["renderer"] = stack.enter_context(FrameRenderer(
                    model, width=settings.width, height=settings.height, camera=settings.camera,
                    preset=settings.preset))
                state["poses"] = _PoseReader(model, movable)
                state["static"] = _PoseReader(model, layout.landmarks).read(data)
            caption = _caption(scenario, step_index, n_steps, sim_time) if settings.caption else None
            frame = state["renderer"].render(data, caption=caption)
            t1 = time.perf_counter()
            writer.append(frame, {"time": _round(sim_time), "step": int(step_index),
                                  "poses": state["poses"].read(data)})
            t2 = time.perf_counter()
            timings.rendering += t1 - t0
            timings.encoding += t2 - t1
            if after_frame is not None:
                after_frame(model, data, writer.records[-1])
                timings.after_frame += time.perf_counter() - t2

        episode_start = time.perf_counter()
        trajectory = run_physical(scenario, config, seed=seed, steps=n_steps, cell_size=cell_size,
                                  frame_fps=settings.fps, on_frame=on_frame, **options)
        episode_seconds = time.perf_counter() - episode_start
        planning = sum(sum(s.seconds) + s.graph_seconds for s in trajectory.steps)
        timings.planning = planning
        timings.simulating = max(0.0, episode_seconds - planning - timings.rendering - timings.encoding
                                 - timings.after_frame)
        if writer.frame_count == 0:
            raise RuntimeError("the episode produced no frame (run_physical never called on_frame)")
        backend = state["renderer"].backend
        frames = list(writer.records)
        sim_time = frames[-1]["time"]
        t0 = time.perf_counter()
        writer.close()
        timings.encoding += time.perf_counter() - t0
    payload = _sidecar(scenario, trajectory, settings, seed, backend, video_path, frames, state["static"])
    write_sidecar(sidecar_path, payload)
    timings.total = time.perf_counter() - start
    return StimulusResult(video_path, sidecar_path, len(frames), sim_time, trajectory, timings)


def _sidecar(
    scenario: Scenario,
    trajectory: PhysicalTrajectory,
    settings: RenderSettings,
    seed: int,
    backend: str,
    video_path: Path,
    frames: list[dict[str, Any]],
    landmarks: Mapping[str, list[float]],
) -> dict[str, Any]:
    """The sidecar's content (see :func:`render_stimulus` and the ``alignment`` text for how to read it)."""
    discrete = trajectory.to_dict(timings=False)  # no wall-clock seconds: reruns give identical sidecars
    steps = discrete["steps"]  # actions, beliefs, cells and, under "physical", what MuJoCo made of them
    for record, span in zip(steps, _step_frames(frames, len(steps)), strict=True):
        record.update(span)
    preset = preset_by_name(settings.preset)
    return {
        "kind": SIDECAR_KIND,
        "video": {
            "file": video_path.name,
            "codec": "h264",
            "pix_fmt": "yuv420p",
            "fps": settings.fps,
            "width": settings.width,
            "height": settings.height,
            "frames": len(frames),
            "duration": _round(len(frames) / settings.fps),
            "crf": settings.video_encoding.crf,
            "encoder_preset": settings.video_encoding.encoder_preset,
            "encoding": asdict(settings.video_encoding),
        },
        "alignment": (
            "frames[i] describes video frame i (0-based), shown from i/fps seconds into the video; 'time' is "
            "the simulated time when it was captured and 'step' the discrete step under way (steps[k] lists "
            "its first and last frame). Planning pauses the simulation, so simulated time and video time run "
            "together. Poses are [x, y, yaw] in metres and radians, world frame (x right, y up in the 'top' "
            "view), of each body's origin."
        ),
        "scenario": {
            **discrete["scenario"],
            "layout": discrete["layout"],
            "same_goal": scenario.same_goal,
        },
        "agents": {
            name: {"goal": kind.goal.label, "social": kind.social.value, "level": level}
            for name, kind, level in zip(AGENTS, (scenario.yellow, scenario.red), scenario.levels,
                                         strict=True)
        },
        "seed": seed,
        "episode": {"steps": len(steps), "ended": trajectory.ended, "sim_time": discrete["physical"].get(
            "sim_time")},
        "planner": discrete["config"],
        "render": {
            "camera": settings.camera,
            "preset": asdict(preset),
            "caption": settings.caption,
            "resolution": [settings.width, settings.height],
        },
        "physics": discrete["physical"],
        "software": software_versions(backend),
        "entities": discrete["entities"],
        "hypotheses": discrete["hypotheses"],
        "landmarks": dict(landmarks),
        "steps": steps,
        "final_cells": discrete["final_cells"],
        "physical_report": discrete["physical_report"],
        "frames": frames,
    }


def render_paper_job(
    video_path: Path,
    sidecar_path: Path,
    *,
    scenario: int,
    yellow_level: int,
    red_level: int,
    camera: str = "stage",
    width: int = 640,
    height: int = 480,
    preset: str = "stimulus",
    caption: bool = False,
    seed: int = 0,
    steps: int | None = None,
    horizon: int = PlannerConfig.horizon,
    encoding: str = "archive",
) -> int:
    """A batch job (``socialmdp.stimuli.batch.Job.fn``): one paper scenario's video and sidecar.

    Args:
        video_path: the MP4 to write.
        sidecar_path: its sidecar.
        scenario: paper scenario number, 1-72.
        yellow_level: yellow's level.
        red_level: red's level.
        camera: see :class:`RenderSettings`.
        width: see :class:`RenderSettings`.
        height: see :class:`RenderSettings`.
        preset: see :class:`RenderSettings`.
        caption: see :class:`RenderSettings`.
        seed: seeds both robots.
        steps: episode length; default the scenario's (30).
        horizon: the fast planner's search depth.
        encoding: see :class:`RenderSettings`.

    Returns:
        Frames written.
    """
    chosen = paper_scenario(scenario).with_levels(yellow_level, red_level)
    settings = RenderSettings(camera=camera, width=width, height=height, preset=preset, caption=caption,
                              encoding=encoding)
    config = replace(PlannerConfig(), horizon=horizon)
    result = render_stimulus(chosen, video_path, sidecar_path, settings=settings, config=config, seed=seed,
                             steps=steps)
    return result.frames


def paper_jobs(
    numbers: Sequence[int],
    yellow_levels: Sequence[int],
    *,
    red_level: int = 1,
    settings: RenderSettings = DEFAULT_SETTINGS,
    seed: int = 0,
    steps: int | None = None,
    horizon: int = PlannerConfig.horizon,
    stem_prefix: str = "",
) -> list[Job]:
    """Batch jobs for paper scenarios at each of yellow's levels, stems like ``s35_y2_r1_top``.

    Args:
        numbers: scenario numbers, 1-72.
        yellow_levels: yellow's levels; one video per scenario and level.
        red_level: red's level in every video.
        settings: camera, size, preset and caption (fps, crf and encoder stay at their defaults).
        seed: seeds both robots.
        steps: episode length; default the scenario's.
        horizon: the fast planner's search depth.
        stem_prefix: put before each stem (e.g. "demo_exchange_").

    Returns:
        One job per (level, scenario), levels outermost.

    Raises:
        ValueError: a scenario number outside 1-72 or a negative level.
    """
    jobs = []
    for level in yellow_levels:
        for number in numbers:
            paper_scenario(number).with_levels(level, red_level)  # validates number and levels now
            params = {"scenario": int(number), "yellow_level": int(level), "red_level": int(red_level),
                      "camera": settings.camera, "width": settings.width, "height": settings.height,
                      "preset": settings.preset, "caption": settings.caption, "seed": int(seed),
                      "steps": steps, "horizon": int(horizon)}
            if settings.encoding != ARCHIVE.name:  # absent by default: finished videos keep their fingerprint
                params["encoding"] = settings.encoding
            stem = stem_prefix + stimulus_stem(number, (level, red_level), settings.camera)
            jobs.append(Job(stem, render_paper_job, params))
    return jobs


#: The demo's scenario for each social interaction: in each, both robots have that social goal (different
#: physical goals, so that the interaction, not a shared goal, drives what they do). Numbers of the paper's
#: 72 (``data/scenarios_72.csv``): the diagonal of its first half.
DEMO_SCENARIOS: Mapping[str, int] = {
    "neutral": 6,
    "cooperation": 7,
    "conflict": 14,
    "competition": 21,
    "coercion": 28,
    "exchange": 35,
}
#: Demo videos: quick to make, seen from the front.
DEMO_SETTINGS = RenderSettings(camera="stage", width=640, height=480, preset="fast")
#: The demo planner's search depth: the planner's default (6). With the state budget and hypothesis
#: pruning a level-2 decision costs about 0.3 s, no longer worth a shallower search.
DEMO_HORIZON = 6
#: Discrete steps of each demo video, instead of the paper's 30. Rendering is the cost: a whole episode
#: lasts about 170 simulated seconds (5000 frames at 30 fps). Ten steps (about 1,900 frames a video) show
#: each interaction under way, the exchange's swap included; the six videos took 56 s at 6 steps and
#: horizon 4, see the README for the measured time of this setting.
DEMO_STEPS = 10


def demo_jobs(
    *,
    settings: RenderSettings = DEMO_SETTINGS,
    steps: int | None = DEMO_STEPS,
    horizon: int = DEMO_HORIZON,
    seed: int = 0,
) -> list[Job]:
    """Batch jobs of the demo: one video per social interaction (:data:`DEMO_SCENARIOS`), yellow at level 2.

    Args:
        settings: camera, size, preset and caption.
        steps: discrete steps per video; None for the scenario's 30.
        horizon: the planner's search depth.
        seed: seeds both robots.

    Stems are ``demo_<interaction>_`` followed by the usual stem, e.g. ``demo_exchange_s35_y2_r1_stage``.
    """
    jobs = []
    for interaction, number in DEMO_SCENARIOS.items():
        jobs += paper_jobs([number], [2], settings=settings, steps=steps, horizon=horizon, seed=seed,
                           stem_prefix=f"demo_{interaction}_")
    return jobs


def render_stills(
    out_dir: str | os.PathLike[str],
    *,
    layout: str = "default",
    width: int = 640,
    height: int = 480,
    preset: str = "stimulus",
    cell_size: float = DEFAULT_CELL_SIZE,
) -> list[Path]:
    """Writes a PNG of a built-in layout's start from each camera: ``still_<layout>_<camera>.png``.

    Args:
        out_dir: folder to write to (created if needed).
        layout: built-in layout name.
        width: image width in pixels.
        height: image height in pixels.
        preset: render preset name.
        cell_size: edge of a grid cell in metres.

    Returns:
        The PNG paths, one per camera of :data:`CAMERAS`.
    """
    from socialmdp.physical.scene import build_scene
    from socialmdp.atomic import atomic_write
    from socialmdp.stimuli.video import partial_path
    from socialmdp.world.layout import builtin_layout

    scene = build_scene(builtin_layout(layout), cell_size)
    data = mujoco.MjData(scene.model)
    mujoco.mj_forward(scene.model, data)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    with FrameRenderer(scene.model, width=width, height=height, preset=preset) as renderer:
        for camera in CAMERAS:
            path = out / f"still_{layout}_{camera}.png"
            frame = renderer.render(data, camera=camera)
            atomic_write(path, lambda p, frame=frame: imageio.v2.imwrite(p, frame), tmp=partial_path(path))
            paths.append(path)
    return paths
