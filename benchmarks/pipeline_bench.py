"""Frames per second of the stimulus pipeline against bare mujoco.Renderer (the 144: stimulus_set_bench)."""

from __future__ import annotations

import argparse
import json
import os
import tempfile
import time
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

# ruff: noqa: I001  (gl must be imported before mujoco: it chooses MUJOCO_GL)
from socialmdp.video import gl

import mujoco

from socialmdp.video.render import PRESETS, RenderPreset
from socialmdp.settings import RenderSettings
from socialmdp.stimuli.stimulus import render_stimulus, stimulus_settings
from socialmdp.planning.nested import PlannerConfig
from socialmdp.scenarios import paper_scenario

#: Frame sizes measured, (width, height).
SIZES: tuple[tuple[int, int], ...] = ((640, 480), (1280, 720))
#: The fps comparison's episode: paper scenario 35 (both exchange), its first discrete step (150 frames).
FPS_SCENARIO = 35
FPS_STEPS = 1
#: Planner of the fps comparison: planning is timed apart and left out of the pipeline's frame rate.
FPS_PLANNER = PlannerConfig(horizon=4)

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
                # Physical timing: every simulated frame rendered once, so that both sides render the same.
                settings = RenderSettings(camera="stage", width=width, height=height, preset=preset.name,
                                          step_seconds=None)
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


def run(report: Callable[[dict[str, Any]], None] | None = None) -> list[dict]:
    """The fps rows (the whole stimulus set end to end is `benchmarks.stimulus_set_bench`).

    Args:
        report: called with each row as soon as it is measured; optional.

    Returns:
        The rows of :func:`fps_rows`; each names its ``backend`` and the machine's 1-minute load average
        when it was measured (the machine may be shared).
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
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``python -m benchmarks.pipeline_bench``: prints rows as JSON lines, then Markdown."""
    parser = argparse.ArgumentParser(prog="python -m benchmarks.pipeline_bench", description=__doc__)
    parser.add_argument("--json", type=Path, help="also write the rows here")
    args = parser.parse_args(argv)
    print(f"backend: {gl.exit_unless_backend_works()}", flush=True)
    rows = run(lambda row: print(json.dumps(row), flush=True))
    print(markdown_table(rows))
    if args.json:
        args.json.write_text(json.dumps(rows, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

