"""Legibility at the sizes labs use: objects and robots big enough in the `stage` view at 640x480, headings
visible, and colours that stay apart after H.264 and for colour-blind viewers (models/README.md, Palette)."""

import itertools
import math
import os

import numpy as np
import pytest

os.environ.setdefault("MUJOCO_GL", "egl")  # before anything imports mujoco

import mujoco  # noqa: E402

from socialmdp.physical.scene import build_scene  # noqa: E402
from socialmdp.scenarios import arrangement  # noqa: E402
from socialmdp.stimuli import legibility  # noqa: E402
from socialmdp.video import mp4 as video  # noqa: E402
from socialmdp.world.layout import builtin_layout  # noqa: E402
from tests.physical.conftest import project as independent_projection  # noqa: E402

WIDTH, HEIGHT = 640, 480
#: Smallest short side of a projected box, pixels (the issue's figures).
OBJECT_PX, ROBOT_PX = 24, 32
LAYOUTS = ("default", "corridor6", "small5")


def start(layout_name: str):
    layout = arrangement(layout_name) if layout_name[:1] == "S" else builtin_layout(layout_name)
    scene = build_scene(layout)
    data = mujoco.MjData(scene.model)
    mujoco.mj_forward(scene.model, data)
    return scene, data


def test_projection_agrees_with_an_independent_one():
    scene, data = start("default")
    points = np.random.default_rng(0).uniform([-2.5, -2.5, 0], [2.5, 2.5, 1], size=(50, 3))
    for camera in ("top", "stage"):
        ours = legibility.project(scene.model, data, camera, WIDTH, HEIGHT, points)
        theirs = independent_projection(scene.model, data, camera, points, WIDTH, HEIGHT)
        assert np.allclose(ours, theirs, atol=1e-6)


@pytest.mark.parametrize("layout_name", LAYOUTS)
def test_every_object_and_robot_is_large_enough_in_the_stage_view(layout_name):
    scene, data = start(layout_name)
    small = {}
    for name in (*scene.layout.objects, *("yellow", "red")):
        box = legibility.entity_box(scene.model, data, scene.bodies[name], "stage", WIDTH, HEIGHT)
        assert 0 <= box.x0 and box.x1 <= WIDTH and 0 <= box.y0 and box.y1 <= HEIGHT, (name, box)  # in view
        needed = ROBOT_PX if name in ("yellow", "red") else OBJECT_PX
        if box.short_side < needed:
            small[name] = round(box.short_side, 1)
    assert small == {}


def test_the_stage_view_is_filled_by_the_arena():
    scene, data = start("default")
    hx = scene.layout.width * scene.cell_size / 2
    hy = scene.layout.height * scene.cell_size / 2
    corners = np.array([[sx * hx, sy * hy, 0.0] for sx in (-1, 1) for sy in (-1, 1)])
    xy = legibility.project(scene.model, data, "stage", WIDTH, HEIGHT, corners)
    assert (xy >= 0).all() and (xy[:, 0] <= WIDTH).all() and (xy[:, 1] <= HEIGHT).all()
    width_used = (xy[:, 0].max() - xy[:, 0].min()) / WIDTH
    height_used = (xy[:, 1].max() - xy[:, 1].min()) / HEIGHT
    assert width_used > 0.85 and height_used > 0.75, (width_used, height_used)


@pytest.mark.parametrize("yaw_deg", [0, 90, 180, 270])
def test_headings_are_visible_from_the_stage_camera(yaw_deg):
    scene, data = start("default")
    model = scene.model
    adr = model.joint("yellow/root").qposadr[0]
    yaw = math.radians(yaw_deg)
    data.qpos[adr + 3:adr + 7] = [math.cos(yaw / 2), 0, 0, math.sin(yaw / 2)]
    mujoco.mj_forward(model, data)
    base = data.body("yellow/base").xpos

    def centre(geom_names):
        ids = [model.geom(f"yellow/{g}").id for g in geom_names]
        corners = legibility.geom_corners(model, data, ids)
        xy = legibility.project(model, data, "stage", WIDTH, HEIGHT, corners)
        return xy.mean(axis=0), xy.max(axis=0) - xy.min(axis=0)

    tip, _ = centre(["heading_tip_left", "heading_tip_right"])
    tail, _ = centre(["heading_shaft"])
    _, extent = centre(["heading_shaft", "heading_tip_left", "heading_tip_right"])
    ahead = legibility.project(model, data, "stage", WIDTH, HEIGHT,
                               np.array([base + [0, 0, 0.28], base + [math.cos(yaw), math.sin(yaw), 0.28]]))
    direction = ahead[1] - ahead[0]
    pointing = tip - tail
    cosine = pointing @ direction / np.linalg.norm(pointing) / np.linalg.norm(direction)
    assert cosine > 0.9, (yaw_deg, pointing, direction)  # the arrow points where the robot faces
    assert extent.max() >= 10, extent  # and is big enough to see


def erode(mask: np.ndarray, radius: int) -> np.ndarray:
    inner = mask.copy()
    for dy, dx in itertools.product(range(-radius, radius + 1), repeat=2):
        inner &= np.roll(np.roll(mask, dy, axis=0), dx, axis=1)
    return inner


def key_pixels(segmentation: np.ndarray, entity_geoms: set[int], key_geoms: set[int]) -> np.ndarray:
    """Pixels of ``key_geoms`` (3x3 inside them) well inside their entity (5x5 inside it): no edges, since
    chroma is subsampled 2x2 in yuv420p and edges blend with the floor."""
    ids = np.where(segmentation[..., 1] == int(mujoco.mjtObj.mjOBJ_GEOM), segmentation[..., 0], -1)
    return erode(np.isin(ids, list(key_geoms)), 1) & erode(np.isin(ids, list(entity_geoms)), 2)


def _palette(tmp_path, layout_name):
    """Median colour of each entity's key material in a `stage` frame after `web` H.264 encoding."""
    scene, data = start(layout_name)
    model = scene.model
    # Each entity by its dominant material; the floor too, since everything is seen against it; in the
    # paper's world also a cone, which stands among them.
    key_materials = {"yellow": "yellow/paint", "red": "red/paint", "axe": "axe/head", "log": "log/bark",
                     "bucket": "bucket/pail", "floor": "floor"}
    bodies = dict(scene.bodies)
    for cone in list(scene.cones.values())[:1]:
        prefix = cone.removesuffix("base")
        key_materials["cone"], bodies["cone"] = f"{prefix}shell", cone
    with mujoco.Renderer(model, HEIGHT, WIDTH) as renderer:
        flags = renderer.scene.flags
        flags[mujoco.mjtRndFlag.mjRND_SHADOW] = flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = False
        renderer.update_scene(data, camera="stage")
        frame = renderer.render()
        renderer.enable_segmentation_rendering()
        renderer.update_scene(data, camera="stage")
        segmentation = renderer.render()
    path = tmp_path / "palette.mp4"
    with video.VideoWriter(path, encoding=video.WEB) as writer:
        for _ in range(3):
            writer.append(frame)
    decoded = next(video.iter_frames(path)).astype(float) / 255
    colours = {}
    for name, material in key_materials.items():
        key = set(np.flatnonzero(model.geom_matid == model.material(material).id).tolist())
        if name == "floor":
            entity = key
        else:
            entity = set(legibility.visible_geoms(model, bodies[name]).tolist())
        mask = key_pixels(segmentation, entity, key)
        assert mask.sum() >= 20, (name, mask.sum())
        colours[name] = np.median(decoded[mask], axis=0)
    return colours


@pytest.mark.render
@pytest.mark.parametrize("layout_name", [
    "default",
    pytest.param("S35", marks=pytest.mark.xfail(
        strict=True, reason="measured 2026-12-23: yellow robot against the floor 14.8 for tritanopes at "
                            "S35's start (23.4 at the default's); the cone passes "
                            "(test_a_cone_stays_apart_...)")),
])
def test_palette_stays_apart_after_h264_for_colour_blind_viewers(tmp_path, layout_name):
    colours = _palette(tmp_path, layout_name)
    worst = {}
    for kind in legibility.CVD_MATRICES:
        seen = {name: legibility.simulate_cvd(c, kind) for name, c in colours.items()}
        worst[kind] = min((float(legibility.delta_e(seen[a], seen[b])), a, b)
                          for a, b in itertools.combinations(seen, 2))
    assert all(value >= 20 for value, _, _ in worst.values()), worst


@pytest.mark.render
def test_a_cone_stays_apart_from_every_entity_after_h264_for_colour_blind_viewers(tmp_path):
    colours = _palette(tmp_path, "S35")
    assert "cone" in colours
    worst = {}
    for kind in legibility.CVD_MATRICES:
        seen = {name: legibility.simulate_cvd(c, kind) for name, c in colours.items()}
        worst[kind] = min((float(legibility.delta_e(seen["cone"], seen[b])), b) for b in seen if b != "cone")
    assert all(value >= 20 for value, _ in worst.values()), worst


def test_colour_blindness_simulation_has_known_answers():
    grey = np.array([0.5, 0.5, 0.5])
    for kind in legibility.CVD_MATRICES:  # greys are seen as greys by everyone
        assert np.allclose(legibility.simulate_cvd(grey, kind), grey, atol=0.01)
    red, green = np.array([1.0, 0, 0]), np.array([0, 0.6, 0])
    assert legibility.delta_e(red, green) > 80  # far apart for normal vision,
    cvd = legibility.simulate_cvd
    as_deutan = legibility.delta_e(cvd(red, "deutan"), cvd(green, "deutan"))
    assert as_deutan < legibility.delta_e(red, green) / 2  # much closer for a deuteranope
    assert np.allclose(legibility.srgb_to_lab(np.ones(3)), [100, 0, 0], atol=0.05)
