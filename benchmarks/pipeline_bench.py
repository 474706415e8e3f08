"""Frames per second of the stimulus pipeline against bare mujoco.Renderer; the 144-video batch estimate."""

from __future__ import annotations

import argparse
import json
import os
import tempfile
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import asdict
from pathlib import Path
from typing import Any

# ruff: noqa: I001  (gl must be imported before mujoco: it chooses MUJOCO_GL)
from socialmdp.stimuli import gl

import mujoco

from socialmdp.stimuli.batch import Job, run_batch
from socialmdp.env.mujoco_world import run_physical
from socialmdp.stimuli.render import PRESETS, RenderPreset
from socialmdp.settings import PhysicsSettings, RenderSettings, Settings
from socialmdp.stimuli.stimulus import render_stimulus, stimulus_settings
from socialmdp.stimuli.video import DEFAULT_FPS
from socialmdp.planning.nested import PlannerConfig
from socialmdp.scenarios import paper_scenario

#: Frame sizes measured, (width, height).
SIZES: tuple[tuple[int, int], ...] = ((640, 480), (1280, 720))
#: The fps comparison's episode: paper scenario 35 (both exchange), its first discrete step (150 frames).
FPS_SCENARIO = 35
FPS_STEPS = 1
#: Planner of the fps comparison: planning is timed apart and left out of the pipeline's frame rate.
FPS_PLANNER = PlannerConfig(horizon=4)
#: The measured subset of the 144-video estimate: (scenario, yellow level), run as ``render --all`` would
#: (default planner, fast preset, 640x480, stage camera) but for `ESTIMATE_STEPS` steps instead of 30.
ESTIMATE_SUBSET: tuple[tuple[int, int], ...] = ((7, 1), (35, 2))
ESTIMATE_STEPS = 4
#: Planner of the physics-only runs that measure how long whole episodes last.
LENGTH_PLANNER = PlannerConfig(horizon=4)
#: Frames per simulated second of every video.
VIDEO_FPS = DEFAULT_FPS
#: Discrete steps of a full paper episode and the number of paper videos (72 scenarios x levels 1 and 2).
FULL_STEPS = 30
PAPER_VIDEOS = 144


def _bare_renderer(model: mujoco.MjModel, preset: RenderPreset, width: int, height: int) -> mujoco.Renderer:
    """A ``mujoco.Renderer`` set up by hand with the preset's settings, as a user would without our code."""
    quality = model.vis.quality
    saved = (int(quality.shadowsize), int(quality.offsamples))
    quality.shadowsize, quality.offsamples = preset.shadowsize, preset.offsamples
    try:
        renderer = mujoco.Renderer(model, height, width)
    finally:
        quality.shadowsize, quality.offsamples = saved
    renderer.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = preset.shadows
    renderer.scene.flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = preset.reflections
    renderer.scene.flags[mujoco.mjtRndFlag.mjRND_SKYBOX] = preset.skybox
    return renderer


def fps_rows(report: Callable[[dict[str, Any]], None] | None = None,
             steps: int = FPS_STEPS) -> list[dict[str, Any]]:
    """Pipeline against bare Renderer, both presets at both sizes, in one run.

    The pipeline is `render_stimulus` end to end (scene, episode physics and controllers, FrameRenderer,
    MP4 encoding, sidecar); its frame rate is frames / (wall time - planning - the bare renders). The bare
    rate comes from a hand-made ``mujoco.Renderer`` with the preset's settings on the same model, size and
    camera, rendering the very same state right after each pipeline frame (through ``after_frame``), so
    that load from other processes on a shared machine hits both alike. Both sides pay for making their
    OpenGL context and their first frames (shader and texture uploads), as a one-off video does.

    Args:
        report: called with each row as soon as it is measured; optional.
        steps: discrete steps of the episode (scenario `FPS_SCENARIO`).

    Returns:
        One row per (preset, size): ``fps_pipeline``, ``fps_bare``, ``ratio`` (pipeline / bare), the
        seconds by stage and ``planning_s`` (excluded from the rate).
    """
    rows = []
    scenario = paper_scenario(FPS_SCENARIO)
    with tempfile.TemporaryDirectory() as tmp:
        for preset in (PRESETS["fast"], PRESETS["stimulus"]):
            for width, height in SIZES:
                settings = RenderSettings(camera="stage", width=width, height=height, preset=preset.name)
                bare: dict[str, Any] = {"seconds": 0.0, "frames": 0}

                def render_bare(model: mujoco.MjModel, data: mujoco.MjData, record: Mapping[str, Any],
                                preset: RenderPreset = preset, width: int = width, height: int = height,
                                bare: dict[str, Any] = bare) -> None:
                    start = time.perf_counter()
                    if "renderer" not in bare:  # made on the first frame, and timed, as the pipeline's is
                        bare["renderer"] = _bare_renderer(model, preset, width, height)
                    bare["renderer"].update_scene(data, camera="stage")
                    bare["renderer"].render()
                    bare["seconds"] += time.perf_counter() - start
                    bare["frames"] += 1

                try:
                    result = render_stimulus(scenario, Path(tmp) / f"{preset.name}_{width}x{height}.mp4",
                                             settings=stimulus_settings(settings, planner=FPS_PLANNER,
                                                                        steps=steps),
                                             after_frame=render_bare)
                finally:
                    if "renderer" in bare:
                        bare["renderer"].close()
                t = result.timings
                work = t.total - t.planning - t.after_frame
                fps_pipeline = result.frames / work
                fps_bare = bare["frames"] / bare["seconds"]
                row = {
                    "benchmark": "pipeline_fps",
                    "preset": preset.name,
                    "size": f"{width}x{height}",
                    "frames": result.frames,
                    "fps_pipeline": round(fps_pipeline, 1),
                    "fps_bare": round(fps_bare, 1),
                    "ratio": round(fps_pipeline / fps_bare, 2),
                    "simulating_s": round(t.simulating, 2),
                    "rendering_s": round(t.rendering, 2),
                    "encoding_s": round(t.encoding, 2),
                    "other_s": round(work - t.simulating - t.rendering - t.encoding, 2),
                    "planning_s": round(t.planning, 2),
                    "load_avg_1min": round(os.getloadavg()[0], 2),
                }
                rows.append(row)
                if report is not None:
                    report(row)
    return rows


def timed_paper_job(video_path: Path, sidecar_path: Path, *, scenario: int, yellow_level: int,
                    steps: int) -> int:
    """A batch job like ``render --all``'s (default planner, fast 640x480, stage) that also writes its
    timings to ``<stem>.timings.json``, for the estimate's time shares."""
    chosen = paper_scenario(scenario).with_levels(yellow_level, 1)
    settings = RenderSettings(camera="stage", width=640, height=480, preset="fast")
    result = render_stimulus(chosen, video_path, sidecar_path,
                             settings=stimulus_settings(settings, steps=steps))
    timings = {**asdict(result.timings), "frames": result.frames, "sim_time": result.sim_time}
    Path(video_path).with_suffix(".timings.json").write_text(json.dumps(timings))
    return result.frames


def _full_episode_sim_time(number: int, yellow_level: int) -> float:
    """Simulated seconds of a whole 30-step episode, physics only (no frames) and a cheap planner."""
    chosen = paper_scenario(number).with_levels(yellow_level, 1)
    settings = Settings(planner=LENGTH_PLANNER, physics=PhysicsSettings(frames=False, compare_discrete=False))
    trajectory = run_physical(chosen, settings)
    return float(trajectory.physical["sim_time"])


def estimate_row(workers: int = 2, steps: int = ESTIMATE_STEPS) -> dict[str, Any]:
    """Estimates the 144 paper videos (fast preset, 640x480, ``workers`` workers) from measured parts.

    Measured: `ESTIMATE_SUBSET` through ``run_batch`` with ``workers`` workers, `ESTIMATE_STEPS` steps each
    with the default planner (planning seconds per step, seconds per frame of simulating, rendering and
    encoding, and how well the workers share the machine: job seconds / (workers x wall seconds)); and the
    length of whole 30-step episodes of the same scenarios, physics only with a horizon-4 planner (first
    steps are mostly moves, later ones pushes, which take longer: a short run's frames per step would
    underestimate). Extrapolated: per video, 30 x planning per step + frames of a whole episode x seconds
    per frame; times 144, divided by the workers and their efficiency.

    Returns:
        The measured parts, ``estimate_144_min``, and the share of the estimated time spent planning,
        simulating, rendering and encoding.
    """
    jobs = [Job(f"s{n:02d}_y{lv}_r1_stage", timed_paper_job, {"scenario": n, "yellow_level": lv,
                                                              "steps": steps})
            for n, lv in ESTIMATE_SUBSET]
    with tempfile.TemporaryDirectory() as tmp:
        summary = run_batch(jobs, tmp, workers=workers, progress=False, check_backend=False)
        if not summary.ok:
            raise RuntimeError(f"estimate jobs failed: {dict(summary.failed)}")
        timings = [json.loads((Path(tmp) / f"{job.stem}.timings.json").read_text()) for job in jobs]
    frames = sum(t["frames"] for t in timings)
    frame_stages = ("simulating", "rendering", "encoding")
    per_frame = {s: sum(t[s] for t in timings) / frames for s in frame_stages}
    per_frame["other"] = sum(t["total"] - t["planning"] - sum(t[s] for s in frame_stages)
                             for t in timings) / frames
    planning_per_step = sum(t["planning"] for t in timings) / (len(jobs) * steps)
    efficiency = sum(t["total"] for t in timings) / (workers * summary.seconds)
    full_sim = [_full_episode_sim_time(n, lv) for n, lv in ESTIMATE_SUBSET]
    full_frames = sum(s * VIDEO_FPS + 1 for s in full_sim) / len(full_sim)
    spent = {"planning": PAPER_VIDEOS * FULL_STEPS * planning_per_step,
             **{s: PAPER_VIDEOS * full_frames * c for s, c in per_frame.items()}}
    machine_seconds = sum(spent.values())
    minutes = machine_seconds / (workers * efficiency) / 60
    return {
        "benchmark": "batch_144_estimate",
        "method": f"extrapolated: {len(jobs)} videos x {steps} steps measured through run_batch with "
                  f"{workers} workers ({', '.join(f's{n:02d} y{lv}' for n, lv in ESTIMATE_SUBSET)}, fast "
                  f"640x480 stage, default planner horizon {PlannerConfig().horizon}); whole-episode length "
                  f"from physics-only 30-step runs of the same scenarios (horizon {LENGTH_PLANNER.horizon})",
        "subset_wall_s": round(summary.seconds, 1),
        "subset_frames": frames,
        "worker_efficiency": round(efficiency, 2),
        "planning_s_per_step": round(planning_per_step, 2),
        "ms_per_frame": {s: round(1000 * c, 1) for s, c in per_frame.items()},
        "full_episode_sim_s": [round(s, 1) for s in full_sim],
        "full_episode_frames": round(full_frames),
        "estimate_144_min": round(minutes, 1),
        "share": {s: round(v / machine_seconds, 3) for s, v in spent.items()},
        "load_avg_1min": round(os.getloadavg()[0], 2),
    }


def run(report: Callable[[dict[str, Any]], None] | None = None, *, estimate: bool = True) -> list[dict]:
    """All measurements: the fps rows, then the 144-video estimate.

    Args:
        report: called with each row as soon as it is measured; optional.
        estimate: also measure the batch subset for the 144-video estimate.

    Returns:
        The rows of :func:`fps_rows`, then the row of :func:`estimate_row`; each names its ``backend`` and
        the machine's 1-minute load average when it was measured (the machine may be shared).
    """
    backend = gl.require_backend()

    def tag(row: dict[str, Any]) -> dict[str, Any]:
        return {**row, "backend": backend}

    rows = []

    def keep(row: dict[str, Any]) -> None:
        rows.append(tag(row))
        if report is not None:
            report(rows[-1])

    fps_rows(keep)
    if estimate:
        keep(estimate_row())
    return rows


def markdown_table(rows: Sequence[Mapping[str, Any]]) -> str:
    """Formats rows of :func:`run` as Markdown."""
    lines = ["| preset | size | frames | pipeline fps | bare Renderer fps | ratio | sim s | render s | "
             "encode s | planning s (excluded) |", "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for r in rows:
        if r["benchmark"] == "pipeline_fps":
            lines.append(f"| {r['preset']} | {r['size']} | {r['frames']} | {r['fps_pipeline']} | "
                         f"{r['fps_bare']} | {r['ratio']} | {r['simulating_s']} | {r['rendering_s']} | "
                         f"{r['encoding_s']} | {r['planning_s']} |")
    for r in rows:
        if r["benchmark"] == "batch_144_estimate":
            share = ", ".join(f"{k} {100 * v:.0f} %" for k, v in r["share"].items())
            lines += ["", f"144 videos: about {r['estimate_144_min']} min ({r['method']}; "
                          f"{r['full_episode_frames']} frames per whole episode, "
                          f"{r['planning_s_per_step']} s planning per step, ms per frame "
                          f"{r['ms_per_frame']}). Time: {share}."]
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``python -m benchmarks.pipeline_bench``: prints rows as JSON lines, then Markdown."""
    parser = argparse.ArgumentParser(prog="python -m benchmarks.pipeline_bench", description=__doc__)
    parser.add_argument("--no-estimate", action="store_true", help="skip the 144-video estimate")
    parser.add_argument("--json", type=Path, help="also write the rows here")
    args = parser.parse_args(argv)
    print(f"backend: {gl.exit_unless_backend_works()}", flush=True)
    rows = run(lambda row: print(json.dumps(row), flush=True), estimate=not args.no_estimate)
    print(markdown_table(rows))
    if args.json:
        args.json.write_text(json.dumps(rows, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

