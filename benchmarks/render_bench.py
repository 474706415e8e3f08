"""Frames per second of FrameRenderer against bare mujoco.Renderer, per preset and size, side by side."""

from __future__ import annotations

import argparse
import tempfile
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

# ruff: noqa: I001  (gl must be imported before mujoco: it chooses MUJOCO_GL)
from socialmdp.video import gl

import mujoco

from socialmdp.video.render import PRESETS, FrameRenderer, RenderPreset
from socialmdp.video.mp4 import VideoWriter

#: Frame sizes measured, (width, height).
SIZES: tuple[tuple[int, int], ...] = ((640, 480), (1280, 720))

# The scene of the measurements in the project notes: a plane, two robot-sized bodies (a cylinder chassis and
# two wheels each), three boxes, a light casting shadows, a reflective floor; 1280x720 off-screen buffer.
SCENE_XML = """
<mujoco model="render_bench">
  <option gravity="0 0 0"/>
  <visual><global offwidth="1280" offheight="720"/></visual>
  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1=".55 .55 .5" rgb2=".45 .45 .4"
             width="256" height="256"/>
    <material name="floor" texture="grid" texrepeat="5 5" reflectance="0.2"/>
  </asset>
  <default>
    <geom contype="0" conaffinity="0"/>
  </default>
  <worldbody>
    <light name="sun" pos="1 -1 4" dir="-0.2 0.2 -1" castshadow="true"/>
    <geom name="floor" type="plane" size="3 3 0.1" material="floor"/>
    <camera name="stage" pos="0 -4.5 3.2" xyaxes="1 0 0 0 0.58 0.81"/>
    <camera name="top" pos="0 0 6" xyaxes="1 0 0 0 1 0"/>
    <body name="yellow" pos="-1 -0.5 0.12">
      <joint name="yellow_x" type="slide" axis="1 0 0"/>
      <geom name="yellow_chassis" type="cylinder" size="0.2 0.08" rgba="1 0.85 0 1"/>
      <geom name="yellow_wheel_l" type="cylinder" size="0.06 0.02" pos="0 0.22 -0.06" euler="90 0 0"/>
      <geom name="yellow_wheel_r" type="cylinder" size="0.06 0.02" pos="0 -0.22 -0.06" euler="90 0 0"/>
    </body>
    <body name="red" pos="1 0.5 0.12">
      <joint name="red_y" type="slide" axis="0 1 0"/>
      <geom name="red_chassis" type="cylinder" size="0.2 0.08" rgba="0.9 0.1 0.1 1"/>
      <geom name="red_wheel_l" type="cylinder" size="0.06 0.02" pos="0 0.22 -0.06" euler="90 0 0"/>
      <geom name="red_wheel_r" type="cylinder" size="0.06 0.02" pos="0 -0.22 -0.06" euler="90 0 0"/>
    </body>
    <geom name="axe" type="box" size="0.15 0.15 0.15" pos="0 1.2 0.15" rgba="0.6 0.4 0.2 1"/>
    <geom name="log" type="box" size="0.15 0.15 0.15" pos="-1.2 1.2 0.15" rgba="0.4 0.25 0.1 1"/>
    <geom name="bucket" type="box" size="0.15 0.15 0.15" pos="1.2 -1.2 0.15" rgba="0.2 0.4 0.9 1"/>
  </worldbody>
</mujoco>
"""


def _model_and_data() -> tuple[mujoco.MjModel, mujoco.MjData]:
    model = mujoco.MjModel.from_xml_string(SCENE_XML)
    data = mujoco.MjData(model)
    data.qvel[:] = (0.5, -0.5)
    mujoco.mj_forward(model, data)
    return model, data


def _bare_renderer(model: mujoco.MjModel, preset: RenderPreset, width: int, height: int) -> mujoco.Renderer:
    """A ``mujoco.Renderer`` set up by hand with the preset's settings, as a user would without our code."""
    model.vis.quality.shadowsize, model.vis.quality.offsamples = preset.shadowsize, preset.offsamples
    renderer = mujoco.Renderer(model, height, width)
    renderer.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = preset.shadows
    renderer.scene.flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = preset.reflections
    renderer.scene.flags[mujoco.mjtRndFlag.mjRND_SKYBOX] = preset.skybox
    return renderer


def side_by_side(preset: RenderPreset, width: int, height: int, frames: int,
                 scene: tuple[mujoco.MjModel, mujoco.MjData] | None = None) -> tuple[float, float, str]:
    """Frames per second of bare ``mujoco.Renderer`` and of ``FrameRenderer``, measured in turns.

    Both renderers live at once and take turns on the same states (the first one alternating), so that load
    from other processes on a shared machine hits both alike. Physics is stepped outside the clock.

    Args:
        scene: ``(model, data)`` with a camera "stage" to render; default the bench's own scene.
    """
    model, data = _model_and_data() if scene is None else scene
    spent = [0.0, 0.0]
    with _bare_renderer(model, preset, width, height) as bare:
        with FrameRenderer(model, width=width, height=height, camera="stage", preset=preset) as ours:

            def render_bare() -> Any:
                bare.update_scene(data, camera="stage")
                return bare.render()

            def render_ours() -> Any:
                return ours.render(data)

            contenders = (render_bare, render_ours)
            for _ in range(3):  # warm-up: the first frames pay for shader and texture uploads
                for render_one in contenders:
                    render_one()
            for i in range(frames):
                mujoco.mj_step(model, data, nstep=5)
                for k in (0, 1) if i % 2 == 0 else (1, 0):
                    start = time.perf_counter()
                    contenders[k]()
                    spent[k] += time.perf_counter() - start
            backend = ours.backend
    return frames / spent[0], frames / spent[1], backend


def _with_mp4_fps(preset: RenderPreset, width: int, height: int, frames: int) -> float:
    """FrameRenderer feeding a VideoWriter (libx264, crf 18, preset medium): what a batch job gets."""
    model, data = _model_and_data()
    with FrameRenderer(model, width=width, height=height, camera="stage", preset=preset) as renderer:
        with tempfile.TemporaryDirectory() as folder, VideoWriter(Path(folder) / "bench.mp4") as writer:
            start = time.perf_counter()
            for _ in range(frames):
                mujoco.mj_step(model, data, nstep=5)
                writer.append(renderer.render(data))
            writer.close()  # the encoder's tail (lookahead frames) counts too
            return frames / (time.perf_counter() - start)


def run(
    report: Callable[[dict[str, Any]], None] | None = None, frames: int | None = None
) -> list[dict[str, Any]]:
    """Measures both presets at both sizes: bare Renderer and FrameRenderer in turn, then with MP4 encoding.

    Args:
        report: called with each row as soon as it is measured (e.g. to print progress); optional.
        frames: timed frames per measurement; default 60 for "fast" and 30 for "stimulus".

    Returns:
        One row per (preset, size): ``benchmark``, ``preset``, ``size``, ``frames``, ``fps_bare``,
        ``fps_frame_renderer``, ``fps_with_mp4``, ``overhead_pct`` (FrameRenderer vs bare, positive = slower)
        and ``backend``.
    """
    rows = []
    for preset in (PRESETS["fast"], PRESETS["stimulus"]):
        for width, height in SIZES:
            n = frames or (60 if preset.name == "fast" else 30)
            bare, ours, backend = side_by_side(preset, width, height, n)
            with_mp4 = _with_mp4_fps(preset, width, height, n)
            row = {
                "benchmark": "render",
                "preset": preset.name,
                "size": f"{width}x{height}",
                "frames": n,
                "fps_bare": round(bare, 1),
                "fps_frame_renderer": round(ours, 1),
                "fps_with_mp4": round(with_mp4, 1),
                "overhead_pct": round(100.0 * (bare / ours - 1.0), 1),
                "backend": backend,
            }
            rows.append(row)
            if report is not None:
                report(row)
    return rows


def markdown_table(rows: Sequence[dict[str, Any]]) -> str:
    """Formats rows of :func:`run` as a Markdown table."""
    lines = [
        "| preset | size | bare mujoco.Renderer fps | FrameRenderer fps | + MP4 encoding fps | overhead |",
        "|---|---|---:|---:|---:|---:|",
    ]
    for r in rows:
        lines.append(
            f"| {r['preset']} | {r['size']} | {r['fps_bare']} | {r['fps_frame_renderer']} | "
            f"{r['fps_with_mp4']} | {r['overhead_pct']:+.1f} % |"
        )
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``python -m benchmarks.render_bench``: prints a Markdown table."""
    parser = argparse.ArgumentParser(prog="python -m benchmarks.render_bench", description=__doc__)
    parser.add_argument("--frames", type=int, default=None, help="timed frames per measurement")
    args = parser.parse_args(argv)
    description = gl.exit_unless_backend_works()
    print(f"backend: {description}", flush=True)
    rows = run(lambda row: print(f"  measured {row['preset']} {row['size']}", flush=True), frames=args.frames)
    print(markdown_table(rows))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
