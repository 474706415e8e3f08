"""Test scenes for the controllers: small MjSpec scenes with one robot, the real objects and walls."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import mujoco
import numpy as np

from controllers import Controller, RunResult, run_tasks

REPO = Path(__file__).resolve().parents[2]
ROBOT_FILE = REPO / "models" / "robots" / "diffdrive" / "diffdrive.xml"
OBJECTS_DIR = REPO / "models" / "objects"
OBJECT_NAMES = ("axe", "bucket", "log")
PREFIX = "yellow/"
CELL = 0.5
DIRECTIONS = {"+x": (1.0, 0.0), "-x": (-1.0, 0.0), "+y": (0.0, 1.0), "-y": (0.0, -1.0)}


def _model_file(path: Path) -> Path:
    if not path.is_file():
        raise FileNotFoundError(f"model file missing: {path}")
    return path


def build_test_scene(
    robot_pose: tuple[float, float, float] = (0.0, 0.0, 0.0),
    objects: Mapping[str, tuple[float, float, float]] | None = None,
    walls: Mapping[str, tuple[float, float, float, float]] | None = None,
) -> tuple[mujoco.MjModel, mujoco.MjData]:
    """Floor, the robot attached as "yellow/", real objects attached as "<name>/", and fixed wall boxes.

    Args:
        robot_pose: (x, y, yaw in radians) of the robot.
        objects: {object file stem: (x, y, yaw in radians)}.
        walls: {name: (x, y, half size x, half size y)}, 0.3 m tall.

    Returns:
        The compiled model and its data after mj_forward.
    """
    spec = mujoco.MjSpec()
    spec.modelname = "controller_test"
    spec.option.timestep = 0.004
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.worldbody.add_geom(name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[6, 6, 0.1], condim=3)
    spec.worldbody.add_light(name="light", pos=[0, 0, 4], dir=[0, 0, -1])
    robot = mujoco.MjSpec.from_file(str(_model_file(ROBOT_FILE)))
    x, y, yaw = robot_pose
    frame = spec.worldbody.add_frame(name="yellow_mount", pos=[x, y, 0.0], euler=[0.0, 0.0, np.degrees(yaw)])
    frame.attach_body(robot.body("base"), PREFIX, "")
    for name, (ox, oy, oyaw) in (objects or {}).items():
        obj = mujoco.MjSpec.from_file(str(_model_file(OBJECTS_DIR / f"{name}.xml")))
        mount = spec.worldbody.add_frame(
            name=f"{name}_mount", pos=[ox, oy, 0.0], euler=[0, 0, np.degrees(oyaw)]
        )
        mount.attach_body(obj.body("base"), f"{name}/", "")
    for name, (wx, wy, hx, hy) in (walls or {}).items():
        spec.worldbody.add_geom(
            name=name, type=mujoco.mjtGeom.mjGEOM_BOX, size=[hx, hy, 0.15], pos=[wx, wy, 0.15], condim=3
        )
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    return model, data


def half_extent_x(obj: str) -> float:
    """How far the object's collision geoms reach along +x from its origin, placed unrotated, metres."""
    model, data = build_test_scene(robot_pose=(-2.0, 0.0, 0.0), objects={obj: (0.0, 0.0, 0.0)})
    root = model.body(f"{obj}/base").id
    geoms = [
        g
        for g in range(model.ngeom)
        if model.body_rootid[model.geom_bodyid[g]] == root
        and (model.geom_contype[g] or model.geom_conaffinity[g])
    ]
    reach = []
    for g in geoms:
        centre, half = model.geom_aabb[g, :3], model.geom_aabb[g, 3:]
        rot = data.geom_xmat[g].reshape(3, 3)
        reach.append(data.geom_xpos[g, 0] + rot[0] @ centre + np.abs(rot[0]) @ half)
    return float(max(reach))


def run_recording(
    model: mujoco.MjModel, data: mujoco.MjData, controller: Controller
) -> tuple[RunResult, np.ndarray]:
    """Runs one controller's task to its end and records every command it sent; commands shape (n, nu)."""
    ids = controller.actuator_ids(model)
    sent: list[np.ndarray] = []
    result = run_tasks(model, data, [controller], on_update=lambda d: sent.append(d.ctrl[ids].copy()))
    return result, np.asarray(sent)
