"""StepVideo: recorded states become step-locked frames of the video and of its mirror and swap variants."""

import os
from types import SimpleNamespace

import numpy as np
import pytest

os.environ.setdefault("MUJOCO_GL", "egl")  # before anything imports mujoco

import mujoco  # noqa: E402

from socialmdp.stimuli.legibility import project  # noqa: E402
from socialmdp.stimuli.step_video import StepVideo  # noqa: E402
from socialmdp.video.mp4 import VideoWriter, iter_frames  # noqa: E402
from socialmdp.video.render import FrameRenderer  # noqa: E402
from socialmdp.video.timing import StepLockedTimeline, StepTiming  # noqa: E402

pytestmark = pytest.mark.render

XML = """
<mujoco>
  <visual><global offwidth="160" offheight="128"/></visual>
  <asset>
    <material name="yellow/paint" rgba="0.94 0.89 0.26 1"/>
    <material name="red/paint" rgba="0.84 0.37 0 1"/>
  </asset>
  <worldbody>
    <light pos="0 0 3" dir="0 0 -1"/>
    <geom type="plane" size="3 3 0.1" rgba="0.9 0.9 0.9 1"/>
    <camera name="top" pos="0 0 4"/>
    <body name="yellow" pos="-1.2 0 0.2"><joint name="yx" type="slide" axis="1 0 0"/>
      <geom type="box" size="0.3 0.3 0.2" material="yellow/paint"/></body>
    <body name="red" pos="1.2 0.6 0.2"><joint name="ry" type="slide" axis="0 1 0"/>
      <geom type="box" size="0.3 0.3 0.2" material="red/paint"/></body>
  </worldbody>
</mujoco>
"""
FPS = 30.0



def test_steps_are_locked_and_variants_follow(tmp_path):
    model = mujoco.MjModel.from_xml_string(XML)
    data = mujoco.MjData(model)
    timing = StepTiming(step_seconds=0.5, lead_seconds=0.2, tail_seconds=0.1)
    timeline = StepLockedTimeline(timing, FPS)
    paths = {"": tmp_path / "v.mp4", "mirror": tmp_path / "v_mirror.mp4", "swap": tmp_path / "v_swap.mp4"}
    timings = SimpleNamespace(rendering=0.0, encoding=0.0, after_frame=0.0)
    with FrameRenderer(model, width=160, height=128, camera="top", preset="fast") as renderer, \
            VideoWriter(paths[""], fps=FPS) as main, VideoWriter(paths["mirror"], fps=FPS) as mirror, \
            VideoWriter(paths["swap"], fps=FPS) as swap:
        video = StepVideo(model, renderer, timeline, {"": main, "mirror": mirror, "swap": swap},
                          poses=lambda d: {"yellow": [float(d.qpos[0])]}, timings=timings)
        for seconds in (2.0, 0.1, 1.0):  # simulated length of each step
            for _ in range(round(seconds * FPS)):
                mujoco.mj_step(model, data, nstep=5)
                data.qvel[:] = 0.3
                video.record(data.time, data)
            video.end_step()
        video.finish()
        records = list(main.records)
    assert len(records) == 6 + 3 * 15 + 3
    assert [r["frame"] for r in records if r["phase"] == "step" and r["step"] == 2][0] == 6 + 2 * 15
    assert [r["phase"] for r in records[:6]] == ["lead"] * 6 and records[-1]["phase"] == "tail"
    assert records[6]["poses"]["yellow"][0] < records[20]["poses"]["yellow"][0]  # it moves within step 0
    assert timings.rendering > 0 and timings.encoding > 0
    frames = {name: [f.astype(int) for f in iter_frames(p)] for name, p in paths.items()}
    assert {len(f) for f in frames.values()} == {len(records)}
    first, flipped, swapped = frames[""][0], frames["mirror"][0], frames["swap"][0]
    assert np.abs(flipped - first[:, ::-1]).mean() < 3  # the mirror is the frame flipped
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    (yu, yv), (ru, rv) = np.round(project(model, data, "top", 160, 128, data.xpos[1:3])).astype(int)

    def at(frame, u, v):
        return frame[v - 2:v + 3, u - 2:u + 3].reshape(-1, 3).mean(axis=0)

    def yellowish(rgb):
        return rgb[1] > 0.75 * rgb[0] and rgb[2] < 0.6 * rgb[1]

    assert yellowish(at(first, yu, yv)) and not yellowish(at(first, ru, rv))
    assert not yellowish(at(swapped, yu, yv)) and yellowish(at(swapped, ru, rv))  # paints exchanged


def test_swap_repaints_the_arms_on_the_tabletop():
    from socialmdp.env.robots import robot_kind
    from socialmdp.settings import PhysicsSettings, RobotSpec
    from socialmdp.video.variants import check_swappable, swapped_paint
    from socialmdp.world.layout import builtin_layout

    physics = PhysicsSettings(robot=RobotSpec(kind="arm"))
    model = robot_kind(physics.robot).build_scene(builtin_layout("default"), physics).model
    check_swappable(model, "arm")  # the arm model has a 'paint' material: no error
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    with FrameRenderer(model, width=320, height=240, camera="stage", preset="fast") as renderer:
        plain = renderer.render(data).astype(int)
        with swapped_paint(model):
            swapped = renderer.render(data).astype(int)
        again = renderer.render(data).astype(int)
    bases = [model.body(f"{agent}/base").id for agent in ("yellow", "red")]
    (yu, _), (ru, _) = project(model, data, "stage", 320, 240, data.xpos[bases])
    changed = np.any(plain != swapped, axis=2)
    columns = np.arange(320)[None, :].repeat(240, axis=0)
    on_yellow_side = np.abs(columns - yu) < np.abs(columns - ru)

    def mean(frame, where):
        return frame[where].mean(axis=0)

    def yellowish(rgb):
        return rgb[1] > 0.75 * rgb[0] and rgb[2] < 0.6 * rgb[1]

    def reddish(rgb):
        return rgb[0] > 1.5 * rgb[1]

    left, right = changed & on_yellow_side, changed & ~on_yellow_side  # the pixels of each arm's paint
    assert left.sum() > 30 and right.sum() > 30
    assert yellowish(mean(plain, left)) and reddish(mean(plain, right))
    assert reddish(mean(swapped, left)) and yellowish(mean(swapped, right))  # the paints exchanged
    np.testing.assert_array_equal(again, plain)  # restored afterwards


class CountingRenderer:
    """A FrameRenderer that counts its renders."""

    def __init__(self, renderer):
        self.renderer, self.calls = renderer, 0

    def render(self, data, **kwargs):
        self.calls += 1
        return self.renderer.render(data, **kwargs)


def test_a_scene_at_rest_is_rendered_once_and_its_frames_keep_their_own_times(tmp_path):
    from socialmdp.stimuli.step_video import STILL_QPOS

    model = mujoco.MjModel.from_xml_string(XML)
    data = mujoco.MjData(model)
    timeline = StepLockedTimeline(StepTiming(step_seconds=0.5), FPS)  # 15 frames a step
    hooked = []
    with FrameRenderer(model, width=160, height=128, camera="top", preset="fast") as renderer, \
            VideoWriter(tmp_path / "v.mp4", fps=FPS) as writer:
        counting = CountingRenderer(renderer)
        video = StepVideo(model, counting, timeline, {"": writer}, poses=lambda d: {"x": [float(d.qpos[0])]},
                          after_frame=lambda m, d, record: hooked.append(record["frame"]))
        renders = []
        for nudge in (0.01, 0.0, 0.5 * STILL_QPOS, 0.01):  # moving, at rest, jitter within the bound, moving
            for i in range(30):  # 1 s recorded, time-lapsed into 15 frames
                data.qpos[0] += nudge if nudge > STILL_QPOS else nudge * (-1) ** i
                data.time += 1 / FPS
                video.record(data.time, data)
            video.end_step()
            renders.append(counting.calls - sum(renders))
        records = list(writer.records)
    assert renders == [15, 0, 0, 15]  # the scene at rest (and its jitter) shows the last rendered image
    assert hooked == [*range(15), *range(45, 60)]  # only newly rendered frames are reported
    times = [r["time"] for r in records[15:45]]
    assert times == sorted(set(times))  # each repeated frame still has its own state's time
