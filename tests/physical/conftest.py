"""Fixtures for the MuJoCo grounding tests: off-screen GL, cached scenes, a camera projection."""

import os

os.environ.setdefault("MUJOCO_GL", "egl")  # before mujoco is imported anywhere

import mujoco  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from socialmdp.physical.scene import Scene, build_scene  # noqa: E402
from socialmdp.scenarios import arrangement  # noqa: E402
from socialmdp.world.layout import builtin_layout  # noqa: E402

LAYOUT_NAMES = ("S35", "default", "corridor6")
"""The paper's world (scenario 35's 11 x 11 arrangement: cones, landmarks) and two built-in layouts (10x10
without walls, 6x6 with walls); `scene_of` also builds ``small5`` and any other arrangement ``S<n>``."""


@pytest.fixture(scope="session")
def scene_of():
    """A function ``name -> Scene`` for the built-in layouts and the paper's arrangements (``"S35"``),
    building each scene once."""
    cache: dict[str, Scene] = {}

    def get(name: str) -> Scene:
        if name not in cache:
            layout = arrangement(name) if name[:1] == "S" and name[1:2].isdigit() else builtin_layout(name)
            cache[name] = build_scene(layout)
        return cache[name]

    return get


@pytest.fixture(params=LAYOUT_NAMES)
def scene(request, scene_of) -> Scene:
    """Each of `LAYOUT_NAMES`' scenes at the default cell size."""
    return scene_of(request.param)


@pytest.fixture
def fresh_data():
    """A function ``Scene -> MjData`` at the initial pose, after ``mj_forward``."""
    def make(scene: Scene) -> mujoco.MjData:
        data = mujoco.MjData(scene.model)
        mujoco.mj_forward(scene.model, data)
        return data

    return make


def project(model: mujoco.MjModel, data: mujoco.MjData, camera: str, points: np.ndarray,
            width: int, height: int) -> np.ndarray:
    """Pixel ``(column, row)`` ``[k, 2]`` of world points ``[k, 3]`` seen by a named camera.

    Written from MuJoCo's camera conventions (looks along its -z, image up is its +y; perspective fovy is the
    vertical field of view in degrees, orthographic fovy the view's height in metres), independently of the
    scene code that aims the cameras.
    """
    cam = model.camera(camera).id
    rot = data.cam_xmat[cam].reshape(3, 3)
    local = (np.atleast_2d(points) - data.cam_xpos[cam]) @ rot  # [k, 3] in the camera frame
    if model.cam_projection[cam] == mujoco.mjtProjection.mjPROJ_ORTHOGRAPHIC:
        scale = np.full(len(local), height / model.cam_fovy[cam])
    else:
        focal = (height / 2) / np.tan(np.radians(model.cam_fovy[cam]) / 2)
        scale = focal / -local[:, 2]
    return np.stack([width / 2 + local[:, 0] * scale, height / 2 - local[:, 1] * scale], axis=1)


@pytest.fixture(scope="session")
def projector():
    """The `project` function, as a fixture."""
    return project
