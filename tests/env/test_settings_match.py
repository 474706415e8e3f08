"""What the MuJoCo-free settings name, held against what the MuJoCo side is: the model files, the compiled
scenes and a simulated step, never against the very constants settings imports from their owners."""

import os

os.environ.setdefault("MUJOCO_GL", "egl")  # before anything imports mujoco

import xml.etree.ElementTree as ET  # noqa: E402
from pathlib import Path  # noqa: E402

import pytest  # noqa: E402

from socialmdp import settings  # noqa: E402
from socialmdp.physical.bridge import tasks_for_step  # noqa: E402
from socialmdp.physical.episode import PhysicalWorld  # noqa: E402
from socialmdp.physical.scene import build_scene  # noqa: E402
from socialmdp.physical.tabletop import build_tabletop  # noqa: E402
from socialmdp.video import render  # noqa: E402
from socialmdp.world.grid import NOOP, RIGHT  # noqa: E402
from socialmdp.world.layout import default_layout, parse_layout  # noqa: E402

SMALL = "....Y\n.....\nR.A.T\n"
"""Yellow in the top right corner (a move right goes into the boundary wall), red and the axe below."""
MODELS = Path(__file__).resolve().parents[2] / "models"
SCENE_FILES = ("arena/arena.xml", "tabletop/table.xml")
"""The two scenes' MJCF files: the wheeled robots' arena and the arms' tabletop."""


def test_render_presets_are_the_renderers():
    assert set(settings.RENDER_PRESETS) == set(render.PRESETS)


@pytest.mark.parametrize("name", SCENE_FILES)
def test_cameras_and_frame_size_are_the_scene_files(name):
    root = ET.parse(MODELS / name).getroot()
    assert tuple(c.get("name") for c in root.iter("camera")) == settings.CAMERAS
    (buffer,) = root.iter("global")
    assert (int(buffer.get("offwidth")), int(buffer.get("offheight"))) == settings.MAX_FRAME_SIZE


@pytest.mark.parametrize("build", [build_scene, build_tabletop], ids=["arena", "tabletop"])
def test_compiled_scenes_have_the_cameras_and_the_buffer(build):
    model = build(default_layout()).model
    for camera in settings.CAMERAS:
        assert model.camera(camera).name == camera
    assert (model.vis.global_.offwidth, model.vis.global_.offheight) == settings.MAX_FRAME_SIZE


def test_a_noop_stands_still_for_the_hold_time_in_simulation():
    scene = build_scene(parse_layout(SMALL, name="hold"))
    world = PhysicalWorld(scene, record_frames=False)
    execution = world.execute(tasks_for_step(scene, scene.layout.initial_cells(), (NOOP, NOOP)), 10.0, 0)
    hold, control_step = settings.DEFAULT_HOLD_TIME, 1.0 / settings.DEFAULT_CONTROL_HZ
    for outcome in execution.outcomes:
        assert outcome.outcome == "done"
        # a Hold ends at the first controller update after its time is up
        assert hold - 1e-9 <= outcome.seconds <= hold + control_step + 1e-9


def test_the_bridge_takes_each_infeasible_policy_and_only_those():
    """A move into the wall: held under one policy, tried under the other; any other name refused."""
    scene = build_scene(parse_layout(SMALL, name="wall"))
    cells = scene.layout.initial_cells()
    kinds = {p: tasks_for_step(scene, cells, (RIGHT, NOOP), infeasible=p)[0].kind
             for p in settings.INFEASIBLE_POLICIES}
    assert kinds == {"hold": "hold", "attempt": "goto"}
    with pytest.raises(ValueError, match="infeasible"):
        tasks_for_step(scene, cells, (RIGHT, NOOP), infeasible="teleport")
