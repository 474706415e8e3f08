"""Tests of the frame renderer and its presets, and of a short render written to an MP4 with its sidecar."""

import dataclasses
import os

import numpy as np
import pytest

os.environ.setdefault("MUJOCO_GL", "egl")  # before anything imports mujoco

import mujoco  # noqa: E402

from socialmdp.video import mp4, render  # noqa: E402
from socialmdp.video.render import FAST, STIMULUS, FrameRenderer  # noqa: E402

pytestmark = pytest.mark.render

# A plane, two coloured boxes on slide joints (no gravity, no contact: they glide at their initial speed), a
# light that casts shadows, a reflective floor, and the two cameras every scene has.
SCENE_XML = """
<mujoco model="render_test">
  <option gravity="0 0 0" timestep="0.01"/>
  <visual><global offwidth="1280" offheight="720"/></visual>
  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1=".55 .55 .5" rgb2=".45 .45 .4"
             width="64" height="64"/>
    <material name="floor" texture="grid" texrepeat="4 4" reflectance="0.4"/>
  </asset>
  <worldbody>
    <light name="sun" pos="1 -1 3" dir="-0.3 0.3 -1" castshadow="true" diffuse=".8 .8 .8"/>
    <geom name="floor" type="plane" size="2 2 0.1" material="floor"/>
    <camera name="top" pos="0 0 4" xyaxes="1 0 0 0 1 0"/>
    <camera name="stage" pos="0 -3 2" xyaxes="1 0 0 0 0.55 0.83"/>
    <body name="yellow" pos="-0.8 0 0.2">
      <joint name="yellow_x" type="slide" axis="1 0 0"/>
      <geom name="yellow_box" type="box" size="0.2 0.2 0.2" rgba="1 0.85 0 1" contype="0" conaffinity="0"/>
    </body>
    <body name="red" pos="0.8 -0.5 0.2">
      <joint name="red_y" type="slide" axis="0 1 0"/>
      <geom name="red_box" type="box" size="0.2 0.2 0.2" rgba="0.9 0.1 0.1 1" contype="0" conaffinity="0"/>
    </body>
  </worldbody>
</mujoco>
"""
WIDTH, HEIGHT = 320, 240


@pytest.fixture(scope="module")
def model():
    return mujoco.MjModel.from_xml_string(SCENE_XML)


def moving_data(model):
    data = mujoco.MjData(model)
    data.joint("yellow_x").qvel[:] = 1.0
    data.joint("red_y").qvel[:] = 0.8
    mujoco.mj_forward(model, data)
    return data


def frame_with(model, preset, camera="stage", data=None):
    with FrameRenderer(model, width=WIDTH, height=HEIGHT, camera=camera, preset=preset) as frames:
        return frames.render(moving_data(model) if data is None else data)


def test_frame_shape_and_dtype(model):
    frame = frame_with(model, FAST)
    assert frame.shape == (HEIGHT, WIDTH, 3) and frame.dtype == np.uint8
    assert frame.std() > 5  # a picture, not a flat colour


def test_cameras_are_reached_by_name(model):
    assert np.abs(frame_with(model, FAST, "top").astype(int) - frame_with(model, FAST, "stage")).mean() > 5


def test_unknown_camera_lists_the_cameras(model):
    with pytest.raises(ValueError, match=r"'side'.*\['top', 'stage'\]"):
        FrameRenderer(model, width=WIDTH, height=HEIGHT, camera="side")


@pytest.mark.parametrize(("width", "height"), [(1281, 720), (1280, 721), (0, 480)])
def test_size_beyond_the_offscreen_buffer_is_refused(model, width, height):
    with pytest.raises(ValueError, match=f"{width}x{height}"):
        FrameRenderer(model, width=width, height=height, camera="top")


def test_size_error_names_the_limit(model):
    with pytest.raises(ValueError, match="1280x720"):
        FrameRenderer(model, width=1920, height=1080)


def test_largest_size_renders(model):
    with FrameRenderer(model, width=1280, height=720, camera="top", preset=FAST) as frames:
        assert frames.render(moving_data(model)).shape == (720, 1280, 3)


def test_unknown_preset_is_refused(model):
    with pytest.raises(ValueError, match="known presets: fast, stimulus"):
        FrameRenderer(model, width=WIDTH, height=HEIGHT, preset="cinematic")


def test_first_frame_of_fresh_data_is_not_black(model):
    fresh = mujoco.MjData(model)  # never forwarded: poses all zero
    first = frame_with(model, FAST, data=fresh)
    forwarded = mujoco.MjData(model)
    mujoco.mj_forward(model, forwarded)
    assert first.mean() > 20
    np.testing.assert_array_equal(first, frame_with(model, FAST, data=forwarded))


def test_presets_differ(model):
    fast, stimulus = frame_with(model, FAST), frame_with(model, STIMULUS)
    assert np.abs(fast.astype(int) - stimulus).mean() > 2


def test_antialiasing_softens_edges_only(model):
    aliased = frame_with(model, FAST)
    smooth = frame_with(model, dataclasses.replace(FAST, name="fast_msaa", offsamples=4))
    changed = np.abs(aliased.astype(int) - smooth).max(axis=2) > 8
    assert 0.002 < changed.mean() < 0.2  # edge pixels change, flat areas do not


def test_shadows_darken_the_floor(model):
    lit = frame_with(model, FAST, "top")
    with_shadows = dataclasses.replace(FAST, name="fast_shadows", shadows=True, shadowsize=1024)
    shadowed = frame_with(model, with_shadows, "top")
    darker = lit.astype(int).sum(axis=2) - shadowed.astype(int).sum(axis=2) > 30
    assert darker.mean() > 0.005


def test_renderer_leaves_the_model_settings_alone(model):
    before = (model.vis.quality.shadowsize, model.vis.quality.offsamples)
    frame_with(model, STIMULUS)
    frame_with(model, FAST)
    assert (model.vis.quality.shadowsize, model.vis.quality.offsamples) == before


def test_backend_is_reported(model):
    with FrameRenderer(model, width=WIDTH, height=HEIGHT, preset=FAST) as frames:
        assert frames.backend.split()[0] in ("egl", "osmesa", "glfw")


def test_caption_is_burnt_into_the_top_left_only(model):
    data = moving_data(model)
    with FrameRenderer(model, width=WIDTH, height=HEIGHT, camera="top", preset=FAST) as frames:
        plain = frames.render(data)
        captioned = frames.render(data, caption="scenario 12 step 3")
    rows, cols = np.nonzero(np.abs(plain.astype(int) - captioned).max(axis=2))
    assert rows.size > 0
    assert rows.max() < HEIGHT // 10 and cols.max() < WIDTH * 3 // 4
    assert (captioned == 255).all(axis=2).sum() > 50  # white ink


def test_caption_glyphs_differ():
    assert render.caption_mask("0", 1).shape == (5, 3)
    assert render.caption_mask("ab", 2).shape == (10, 14)
    assert not np.array_equal(render.caption_mask("8", 1), render.caption_mask("0", 1))
    np.testing.assert_array_equal(render.caption_mask("step", 1), render.caption_mask("STEP", 1))


def test_short_render_makes_a_readable_video_and_matching_sidecar(model, tmp_path):
    path, sidecar = tmp_path / "clip.mp4", tmp_path / "clip.json"
    data = moving_data(model)
    n = 12
    with FrameRenderer(model, width=WIDTH, height=HEIGHT, camera="top", preset=FAST) as frames:
        with mp4.VideoWriter(path) as writer:
            for step in range(n):
                writer.append(frames.render(data), {"time": data.time, "step": step})
                mujoco.mj_step(model, data, nstep=5)  # 5 cm a frame
    mp4.write_sidecar(sidecar, {"scenario": "test", "fps": writer.fps, "frames": writer.records})

    info = mp4.read_video_info(path)
    assert (info.frames, info.width, info.height, info.codec) == (n, WIDTH, HEIGHT, "h264")
    assert info.pix_fmt.startswith("yuv420p")
    decoded = list(mp4.iter_frames(path))
    pairs = zip(decoded[:-1], decoded[1:], strict=True)
    moved = [(np.abs(a.astype(int) - b).max(axis=2) > 40).sum() for a, b in pairs]
    assert min(moved) > 100, moved  # every frame shows the boxes somewhere else

    meta = mp4.read_sidecar(sidecar)
    assert [record["frame"] for record in meta["frames"]] == list(range(info.frames))
    assert [record["step"] for record in meta["frames"]] == list(range(n))


def arena_and_moved_data():
    """The project's default arena with every free body moved and turned off its start."""
    from socialmdp.physical.scene import build_scene
    from socialmdp.world.layout import builtin_layout

    model = build_scene(builtin_layout("default"), 0.5).model
    data = mujoco.MjData(model)
    rng = np.random.default_rng(3)
    for joint in range(model.njnt):
        if model.jnt_type[joint] == mujoco.mjtJoint.mjJNT_FREE:
            adr = model.jnt_qposadr[joint]
            data.qpos[adr:adr + 2] += rng.uniform(-0.4, 0.4, 2)
            yaw = rng.uniform(-np.pi, np.pi)
            data.qpos[adr + 3:adr + 7] = [np.cos(yaw / 2), 0, 0, np.sin(yaw / 2)]
    mujoco.mj_forward(model, data)
    return model, data


@pytest.mark.parametrize("camera", ["stage", "top"])
def test_composited_frames_are_the_full_render(camera):
    model, data = arena_and_moved_data()
    size = {"width": WIDTH, "height": HEIGHT, "camera": camera, "preset": FAST}
    with FrameRenderer(model, **size) as fast, FrameRenderer(model, **size, composite=False) as full:
        assert fast.composite_disabled is None and full.composite_disabled == "composite=False"
        for _ in range(3):  # the background is reused: later frames must match too
            np.testing.assert_array_equal(fast.render(data), full.render(data))
            mujoco.mj_step(model, data, nstep=50)
        assert fast.composite_disabled is None


def test_background_is_redrawn_when_a_static_colour_changes():
    model, data = arena_and_moved_data()
    wall = model.geom("boundary_north").id
    with FrameRenderer(model, width=WIDTH, height=HEIGHT, preset=FAST) as fast, \
            FrameRenderer(model, width=WIDTH, height=HEIGHT, preset=FAST, composite=False) as full:
        before = fast.render(data, camera="stage")
        model.geom_matid[wall], model.geom_rgba[wall] = -1, (1.0, 0.0, 1.0, 1.0)
        after = fast.render(data, camera="stage")
        assert np.any(after != before)
        np.testing.assert_array_equal(after, full.render(data, camera="stage"))


def test_what_stops_compositing_is_named(model):
    assert render.composite_obstacle(model, FAST) is None
    assert "shadows" in render.composite_obstacle(model, STIMULUS)
    glassy = mujoco.MjModel.from_xml_string(SCENE_XML.replace('rgba="1 0.85 0 1"', 'rgba="1 0.85 0 0.5"'))
    assert "transparent" in render.composite_obstacle(glassy, FAST)
    with FrameRenderer(glassy, width=WIDTH, height=HEIGHT, camera="top", preset=FAST) as frames:
        assert "transparent" in frames.composite_disabled
        assert frames.render(moving_data(glassy)).std() > 5


def test_renderer_leaves_the_buffer_size_alone(model):
    before = (model.vis.global_.offwidth, model.vis.global_.offheight)
    frame_with(model, FAST)
    assert (model.vis.global_.offwidth, model.vis.global_.offheight) == before


@pytest.mark.parametrize("camera", ["stage", "top"])
def test_the_moving_bodies_rectangles_hold_every_pixel_they_draw(camera):
    model, data = arena_and_moved_data()
    with FrameRenderer(model, width=WIDTH, height=HEIGHT, camera=camera, preset=FAST) as frames:
        cam = frames._camera_id
        covered = 0
        for _ in range(6):
            frames._render(data, cam, FrameRenderer._moving_categories, skybox=False)
            _, z = frames._read(frames._rect, depth=True)
            drawn = z != frames._far_depth
            rects = render.moving_rects(model, data, frames._scene.camera[0], WIDTH, HEIGHT)
            assert rects and not frames._decorated(), "the arena's robots and objects are in view, bare"
            inside = np.zeros_like(drawn)
            for left, bottom, w, h in rects:
                inside[bottom:bottom + h, left:left + w] = True
            assert drawn.any() and not (drawn & ~inside).any()
            covered = max(covered, inside.mean())
            mujoco.mj_step(model, data, nstep=50)
        assert covered < render.RECT_SHARE  # and they are worth reading one by one


def test_moving_rects_give_up_where_they_cannot_bound():
    model, data = arena_and_moved_data()
    with FrameRenderer(model, width=WIDTH, height=HEIGHT, camera="stage", preset=FAST) as frames:
        frames._update(data, frames._camera_id, FrameRenderer._moving_categories)
        camera = frames._scene.camera[0]
        assert render.moving_rects(model, data, camera, WIDTH, HEIGHT)
        camera.pos = data.geom_xpos[model.geom("yellow/chassis").id]    # a robot at the lens
        assert render.moving_rects(model, data, camera, WIDTH, HEIGHT) is None
        model.geom_rbound[model.geom("yellow/chassis").id] = 0.0
        assert render.moving_rects(model, data, frames._scene.camera[0], WIDTH, HEIGHT) is None


def test_decorations_are_read_in_full():
    """Decorations drawn with the moving geoms (here the bodies' centres of mass) are not bounded by their
    rectangles: the whole frame is read, as without rectangles."""
    model, data = arena_and_moved_data()
    with FrameRenderer(model, width=WIDTH, height=HEIGHT, camera="stage", preset=FAST) as frames:
        frames._option.flags[mujoco.mjtVisFlag.mjVIS_COM] = True
        frames.render(data)
        background = frames._background(data, frames._camera_id)
        with_rects = frames._composite(data, frames._camera_id, *background, rects=True)
        assert frames._decorated()
        np.testing.assert_array_equal(with_rects, frames._composite(data, frames._camera_id, *background,
                                                                    rects=False))
