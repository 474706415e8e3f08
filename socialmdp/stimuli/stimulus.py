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
from socialmdp.video import gl  # noqa: F401

import imageio.v2
import imageio_ffmpeg
import mujoco
import numpy as np

from socialmdp.env.episode import EpisodeStart, Recorder
from socialmdp.env.mujoco_world import run_physical
from socialmdp.physical.assets import physical_inputs_digest
from socialmdp.physical.defaults import DEFAULT_CELL_SIZE
from socialmdp.physical.episode import Frame, PhysicalTrajectory
from socialmdp.physical.scene import ROOT_BODY
from socialmdp.scenarios import DEMO_KNOWN_TYPES, DEMO_SCENARIOS, DEMO_STEPS, Scenario
from socialmdp.planning.nested import PlannerConfig
from socialmdp.settings import (
    CAMERAS,
    PhysicsSettings,
    RenderSettings,
    ScenarioChoice,
    Settings,
)
from socialmdp.stimuli.batch import Job
from socialmdp.video.render import FrameRenderer, preset_by_name
from socialmdp.stimuli.step_video import StepVideo
from socialmdp.video.timing import StepLockedTimeline
from socialmdp.video.variants import check_swappable, variant_stem, with_variant
from socialmdp.video.mp4 import VideoWriter, write_sidecar
from socialmdp.world.layout import AGENTS, Layout

__all__ = ["CAMERAS", "RenderSettings", "render_stimulus", "VideoRecorder", "paper_jobs", "demo_jobs",
           "render_stills", "stimulus_settings"]

#: What a sidecar's ``kind`` field says, so that tools can tell a stimulus sidecar from other JSON.
SIDECAR_KIND = "socialmdp.stimulus"
#: Decimals kept for positions (metres), angles (radians) and times (seconds) in the sidecar, as the
#: episode's own records (``socialmdp.physical.episode.POSE_DECIMALS``).
SIDECAR_DECIMALS = 6

#: ``after_frame(model, data, record)``: see :func:`render_stimulus`.
FrameHook = Callable[[mujoco.MjModel, mujoco.MjData, Mapping[str, Any]], None]


def stimulus_settings(render: RenderSettings = RenderSettings(), **fields: Any) -> Settings:
    """Settings of a stimulus video: ``render``, the other fields of `Settings` as given, and no discrete
    comparison run unless ``physics`` asks for one (a stimulus does not need the report's discrete column,
    and it would double the planning time)."""
    fields.setdefault("physics", PhysicsSettings(compare_discrete=False))
    return Settings(render=render, **fields)


#: The paper's scenario whose arrangement `render_stills` shows when given no layout (exchange, the
#: paper's own example: both robots, three objects, both landmarks and both cones on its 11 x 11 floor).
STILLS_SCENARIO = 35

#: Settings when none are given (frozen, so one shared instance is safe).
DEFAULT_SETTINGS = stimulus_settings()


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
        variants: stem -> MP4 of each variant written beside the video (its sidecar has the same stem).
        openings: the video's image at frame 0 and at each step's first frame, by frame index
            (`socialmdp.stimuli.step_video.StepVideo.openings`): the previews' pictures.
    """

    video: Path
    sidecar: Path
    frames: int
    sim_time: float
    trajectory: PhysicalTrajectory
    timings: StimulusTimings = field(default_factory=StimulusTimings)
    variants: Mapping[str, Path] = field(default_factory=dict)
    openings: Mapping[int, np.ndarray] = field(default_factory=dict)


def stimulus_stem(number: int, levels: Sequence[int], camera: str) -> str:
    """Names a paper scenario's video: ``stimulus_stem(35, (2, 2), "top") == "s35_y2_r2_top"``."""
    return f"s{number:02d}_y{levels[0]}_r{levels[1]}_{camera}"


def _round(value: float) -> float:
    return round(float(value), SIDECAR_DECIMALS)


class _PoseReader:
    """Reads ``[x, y, yaw]`` of the entities' bodies from MuJoCo data, by id.

    An entity's body is the scene's (``Scene.bodies``: an arm's is its paddle, ``<agent>/pusher``), else its
    top-level body ``<entity>/base``.
    """

    def __init__(self, model: mujoco.MjModel, entities: Sequence[str],
                 bodies: Mapping[str, str] | None = None) -> None:
        self.entities = tuple(entities)
        names = [(bodies or {}).get(name, f"{name}/{ROOT_BODY}") for name in self.entities]
        self.ids = np.array([model.body(name).id for name in names])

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


class VideoRecorder(Recorder):
    """The episode loop's video recorder: step-locked frames of a MuJoCo world into a video and its variants.

    Each simulated frame (`on_frame`, a `socialmdp.physical.episode.Frame`) is recorded as a ``qpos`` copy;
    after each discrete step (`on_step`) the step's video frames are chosen by a
    `socialmdp.video.timing.StepLockedTimeline` and rendered (`socialmdp.stimuli.step_video.StepVideo`),
    each with its sidecar record (``time``, ``step``, ``phase``, ``poses``); `finish` adds the tail. The
    renderer is made at the first frame (it needs the model) and entered into ``stack``.

    Args:
        writers: ``{"": the video, "mirror": ..., "swap": ...}``, open.
        render: Camera, size, preset, caption and timing.
        stack: Where the renderer's context goes.
        after_frame: ``after_frame(model, data, record)`` after each newly rendered frame is encoded.
        timings: Where rendering, encoding and hook seconds are added.
    """

    def __init__(self, writers: Mapping[str, VideoWriter], render: RenderSettings,
                 stack: contextlib.ExitStack, after_frame: FrameHook | None = None,
                 timings: StimulusTimings | None = None) -> None:
        self.writers = dict(writers)
        self.render = render
        self.stack = stack
        self.after_frame = after_frame
        self.timings = StimulusTimings() if timings is None else timings
        self.timeline = StepLockedTimeline(render.timing, render.fps)
        self.renderer: FrameRenderer | None = None
        self.video: StepVideo | None = None
        self.landmarks: dict[str, list[float]] = {}
        self._scenario: Scenario | None = None
        self._steps = 0
        self._bodies: Mapping[str, str] = {}

    def start(self, episode: EpisodeStart) -> None:
        self._scenario = episode.scenario
        self._steps = episode.steps
        scene = getattr(episode.world, "scene", None)
        self._bodies = getattr(scene, "bodies", {})
        if "swap" in self.writers and scene is not None:  # before anything is planned or simulated
            check_swappable(scene.model, episode.world.settings.physics.robot.kind)

    def _caption(self, step: int | None, sim_time: float) -> str | None:
        shown = self._steps if step is None else step
        return _caption(self._scenario, shown, self._steps, sim_time)

    def on_frame(self, frame: Frame) -> None:
        if self.video is None:
            r, layout = self.render, self._scenario.layout
            self.renderer = self.stack.enter_context(FrameRenderer(
                frame.model, width=r.width, height=r.height, camera=r.camera, preset=r.preset))
            self.landmarks = _PoseReader(frame.model, layout.landmarks).read(frame.data)
            self.video = StepVideo(frame.model, self.renderer, self.timeline, self.writers,
                                   _PoseReader(frame.model, layout.entity_names, self._bodies).read,
                                   caption=self._caption if r.caption else None, timings=self.timings,
                                   after_frame=self.after_frame)
        self.video.record(frame.time, frame.data)

    def on_step(self, record: Any) -> None:
        if self.video is not None:
            self.video.end_step()

    def finish(self, end: Any) -> None:
        if self.video is not None:
            self.video.finish()


def render_stimulus(
    scenario: Scenario,
    video_path: str | os.PathLike[str],
    sidecar_path: str | os.PathLike[str] | None = None,
    *,
    settings: Settings = DEFAULT_SETTINGS,
    after_frame: FrameHook | None = None,
    agents: Sequence[Any] | None = None,
) -> StimulusResult:
    """Runs ``scenario`` in MuJoCo and records it as a step-locked video with a sidecar (and variants).

    The episode loop records a state every ``1 / settings.render.fps`` simulated seconds; each discrete
    step then gets ``render.step_seconds`` of video (`socialmdp.video.timing`): step ``k`` starts at
    frame ``lead_seconds * fps + k * step_seconds * fps``, its physics time-lapsed or held to fit, never
    cut (``step_seconds=None``: every recorded frame, real time). Frame ``i`` of the MP4 is shown at
    ``i / fps`` seconds and is the scene at simulated time ``sidecar["frames"][i]["time"]``;
    ``sidecar["steps"][k]`` gives the step's first and last frame and onset. Each of ``render.variants``
    is written beside the video as ``<stem>_<variant>.mp4`` with its own sidecar, from the same episode.

    All files appear only when complete (see ``VideoWriter``); on an error or Ctrl-C nothing is left.

    Args:
        scenario: what to run (its levels and length included).
        video_path: the MP4 to write.
        sidecar_path: the JSON sidecar; default the video's name with ``.json``.
        settings: planner, physics, render (camera, size, preset, caption, fps, encoder, timing, variants),
            seed and steps. `stimulus_settings` makes them with the discrete comparison off (the default).
        after_frame: called as ``after_frame(model, data, record)`` after each newly rendered frame is
            encoded, with the frame's sidecar record (``frame``, ``time``, ``step``, ``phase``, ``poses``);
            frames that repeat an image (held, or a scene at rest: `socialmdp.stimuli.step_video`) are not
            reported. It must not change ``data``; its time is kept apart in the timings.
        agents: ``(yellow, red)`` policies (`socialmdp.env.Policy` or `SocialAgent`) instead of the
            scenario's Social MDP robots.

    Returns:
        The files, frame count, trajectory and timings.

    Raises:
        ValueError: bad settings or frame size for the scene.
        gl.RenderBackendError: no off-screen OpenGL backend works.
    """
    if not settings.physics.frames:
        raise ValueError("physics frames=False takes no frame: a video needs frames")
    video_path = Path(video_path)
    sidecar_path = video_path.with_suffix(".json") if sidecar_path is None else Path(sidecar_path)
    render = settings.render
    paths = {"": video_path, **{v: video_path.with_name(f"{variant_stem(video_path.stem, v)}.mp4")
                                for v in render.variants}}
    timings = StimulusTimings()
    start = time.perf_counter()
    with contextlib.ExitStack() as stack:
        encoding = render.video_encoding
        writers = {name: stack.enter_context(VideoWriter(path, fps=render.fps, encoding=encoding))
                   for name, path in paths.items()}
        video = VideoRecorder(writers, render, stack, after_frame, timings)
        episode_start = time.perf_counter()
        trajectory = run_physical(scenario, settings, agents=agents, recorders=(video,))
        episode_seconds = time.perf_counter() - episode_start
        planning = sum(sum(s.seconds) + s.graph_seconds for s in trajectory.steps)
        timings.planning = planning
        timings.simulating = max(0.0, episode_seconds - planning - timings.rendering - timings.encoding
                                 - timings.after_frame)
        if writers[""].frame_count == 0:
            raise RuntimeError("the episode produced no frame (the video recorder never got one)")
        backend = video.renderer.backend
        frames = list(writers[""].records)
        sim_time = max(r["time"] for r in frames)
        t0 = time.perf_counter()
        for writer in writers.values():
            writer.close()
        timings.encoding += time.perf_counter() - t0
    payload = _sidecar(scenario, trajectory, settings, backend, video_path, frames, video.landmarks,
                       video.timeline)
    write_sidecar(sidecar_path, payload)
    for name, path in paths.items():
        if name:
            write_sidecar(path.with_suffix(".json"), with_variant(payload, name, video_path.stem, path.name))
    timings.total = time.perf_counter() - start
    return StimulusResult(video_path, sidecar_path, len(frames), sim_time, trajectory, timings,
                          {path.stem: path for name, path in paths.items() if name}, video.video.openings)


def _sidecar(
    scenario: Scenario,
    trajectory: PhysicalTrajectory,
    full: Settings,
    backend: str,
    video_path: Path,
    frames: list[dict[str, Any]],
    landmarks: Mapping[str, list[float]],
    timeline: StepLockedTimeline,
) -> dict[str, Any]:
    """The sidecar's content (see :func:`render_stimulus` and the ``alignment`` text for how to read it)."""
    discrete = trajectory.to_dict(timings=False)  # no wall-clock seconds: reruns give identical sidecars
    steps = discrete["steps"]  # actions, beliefs, cells and, under "physical", what MuJoCo made of them
    for record, span in zip(steps, timeline.spans, strict=False):
        record.update(span)
    settings = full.render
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
            "the simulated time of the state it shows, 'step' the discrete step under way (null during the "
            "lead, tail and padding holds, see 'phase'). steps[k] gives step k's first_frame, last_frame and "
            "onset (video seconds) and its simulated span; 'timing' says how steps map to frames. Poses are "
            "[x, y, yaw] in metres and radians, world frame (x right, y up in the 'top' view), of each "
            "body's origin."
        ),
        "timing": timeline.describe(),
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
        "seed": full.seed,
        "settings": full.record(),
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


def render_job(video_path: Path, sidecar_path: Path, *, choice: Mapping[str, Any],
               settings: Mapping[str, Any], physical_inputs: str = "") -> dict[str, Any]:
    """A batch job (``socialmdp.stimuli.batch.Job.fn``): one scenario's video and sidecar.

    Args:
        video_path: the MP4 to write.
        sidecar_path: its sidecar.
        choice: the fields of a `socialmdp.settings.ScenarioChoice` (scenario number or file, layout,
            levels).
        settings: `Settings.record` of the settings (JSON-like, so that the batch's fingerprint changes with
            every setting).
        physical_inputs: `socialmdp.physical.assets.physical_inputs_digest` when the job was made: not used
            here, it puts the models and gains into the batch's fingerprint.

    Returns:
        ``frames`` written, ``timings`` (seconds by stage, for the manifest), ``variants`` (stem ->
        frames of each variant video, which has as many frames as the original) and ``openings`` (the
        previews' pictures, `StimulusResult.openings`).
    """
    scenario = ScenarioChoice(**choice).load()
    result = render_stimulus(scenario, video_path, sidecar_path, settings=Settings.from_record(settings))
    return {"frames": result.frames, "timings": asdict(result.timings),
            "variants": {stem: result.frames for stem in result.variants}, "openings": result.openings}


def choice_stem(choice: ScenarioChoice, levels: Sequence[int], camera: str) -> str:
    """The stem of a video: `stimulus_stem` for a paper scenario (with the map's name when it runs on
    another layout, and ``_margin1`` with its objects kept a cell off the edge), the file's stem for a
    scenario file (``room_y2_r2_top``)."""
    if choice.file is not None:
        return f"{Path(choice.file).stem}_y{levels[0]}_r{levels[1]}_{camera}"
    stem = stimulus_stem(choice.number, levels, camera)
    if choice.object_margin:
        stem = f"{stem}_margin{choice.object_margin}"
    return stem if choice.layout is None else f"{Path(choice.layout).stem}_{stem}"


def scenario_jobs(
    choices: Sequence[ScenarioChoice],
    settings: Settings = DEFAULT_SETTINGS,
    *,
    stem_prefix: str = "",
) -> list[Job]:
    """Batch jobs, one per chosen scenario, every one with ``settings``.

    Each choice is loaded now, so that a bad number, file or level fails before anything renders.

    Args:
        choices: the scenarios and levels.
        settings: planner, physics, render, seed and steps of every video.
        stem_prefix: put before each stem (e.g. "demo_exchange_").

    Returns:
        One job per choice, in order.
    """
    jobs = []
    for choice in choices:
        scenario = choice.load()
        settings.render.timing.check_steps(settings.episode_steps(scenario.steps))
        stem = stem_prefix + choice_stem(choice, scenario.levels, settings.render.camera)
        jobs.append(Job(stem, render_job, {"choice": choice.record(), "settings": settings.record(),
                                           "physical_inputs": physical_inputs_digest()},
                        variants=settings.render.variants))
    return jobs


def paper_jobs(
    numbers: Sequence[int],
    yellow_levels: Sequence[int],
    *,
    red_level: int | None = None,
    settings: Settings = DEFAULT_SETTINGS,
    stem_prefix: str = "",
) -> list[Job]:
    """Batch jobs for paper scenarios at each of yellow's levels, stems like ``s35_y2_r2_top``.

    Args:
        numbers: scenario numbers, 1-72.
        yellow_levels: yellow's levels; one video per scenario and level.
        red_level: red's level in every video (None: each scenario's, from the scenario table).
        settings: every other setting (planner, physics, render, seed, steps).
        stem_prefix: put before each stem (e.g. "demo_exchange_").

    Returns:
        One job per (level, scenario), levels outermost.

    Raises:
        ValueError: a scenario number outside 1-72 or a level out of range.
    """
    choices = [ScenarioChoice(number=int(n), yellow_level=int(level),
                              red_level=None if red_level is None else int(red_level))
               for level in yellow_levels for n in numbers]
    return scenario_jobs(choices, settings, stem_prefix=stem_prefix)


#: The demo's scenarios (one per interaction) and its steps are `socialmdp.scenarios.DEMO_SCENARIOS` and
#: `DEMO_STEPS`: data the MuJoCo-free tests judge the signatures of.
#: Demo videos: quick to make, seen from the front.
DEMO_SETTINGS = RenderSettings(camera="stage", width=640, height=480, preset="fast")
#: The demo planner's search depth: the planner's default (6). With the state budget and hypothesis
#: pruning a level-2 decision costs about 0.3 s, no longer worth a shallower search.
DEMO_HORIZON = 6


def demo_settings(steps: int | None = DEMO_STEPS, seed: int = 0) -> Settings:
    """The demo's settings: :data:`DEMO_SETTINGS` look, :data:`DEMO_HORIZON`, ``steps`` per video."""
    return stimulus_settings(DEMO_SETTINGS, planner=PlannerConfig(horizon=DEMO_HORIZON), seed=seed,
                             steps=steps)


def demo_jobs(settings: Settings | None = None) -> list[Job]:
    """Batch jobs of the demo: one video per social interaction (:data:`DEMO_SCENARIOS`), yellow at level 2;
    the labels of :data:`DEMO_KNOWN_TYPES` with the robots told each other's type.

    Args:
        settings: the settings of every video (default `demo_settings`).

    Stems are ``demo_<interaction>_`` (``demo_<interaction>_known_types_`` for those labels) followed by the
    usual stem, e.g. ``demo_cooperation_s07_y2_r2_stage``, ``demo_exchange_known_types_s35_y2_r2_stage``.
    """
    settings = demo_settings() if settings is None else settings
    jobs = []
    for interaction, number in DEMO_SCENARIOS.items():
        prefix, these = f"demo_{interaction}_", settings
        if interaction in DEMO_KNOWN_TYPES:
            prefix += "known_types_"
            these = replace(settings, planner=replace(settings.planner, known_types=True))
        jobs += paper_jobs([number], [2], settings=these, stem_prefix=prefix)
    return jobs


def render_stills(
    out_dir: str | os.PathLike[str],
    *,
    layout: Layout | None = None,
    width: int = 640,
    height: int = 480,
    preset: str = "stimulus",
    cell_size: float = DEFAULT_CELL_SIZE,
) -> list[Path]:
    """Writes a PNG of a layout's start from each camera: ``still_<layout name>_<camera>.png``.

    Args:
        out_dir: folder to write to (created if needed).
        layout: the layout; None for the paper's world, scenario `STILLS_SCENARIO`'s arrangement (``S35``).
        width: image width in pixels.
        height: image height in pixels.
        preset: render preset name.
        cell_size: edge of a grid cell in metres.

    Returns:
        The PNG paths, one per camera of :data:`CAMERAS`.
    """
    from socialmdp.atomic import atomic_write
    from socialmdp.physical.scene import build_scene
    from socialmdp.scenarios import paper_scenario
    from socialmdp.video.mp4 import partial_path

    if layout is None:
        layout = paper_scenario(STILLS_SCENARIO).layout
    scene = build_scene(layout, cell_size)
    data = mujoco.MjData(scene.model)
    mujoco.mj_forward(scene.model, data)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    with FrameRenderer(scene.model, width=width, height=height, preset=preset) as renderer:
        for camera in CAMERAS:
            path = out / f"still_{layout.name}_{camera}.png"
            frame = renderer.render(data, camera=camera)
            atomic_write(path, lambda p, frame=frame: imageio.v2.imwrite(p, frame), tmp=partial_path(path))
            paths.append(path)
    return paths
