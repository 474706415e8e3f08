"""Robot kinds a `MujocoWorld` can run: a scene builder, a default controller, the action-to-task bridge.

A `RobotKind` is what changes when the robots change: how the scene is built from a layout (two wheeled
robots on the grid arena; an arm on a tabletop), which ``controllers.make_controller`` kind drives each robot
by default, and how one discrete joint action becomes each robot's controller tasks. `RobotSpec` in the
settings names the kind (and may name another controller); `MujocoWorld` looks it up here. To add a robot,
``register_robot_kind(RobotKind("arm", build_arm_scene, "arm", arm_tasks_for_step))``: the episode loop,
the recorders and the planner stay as they are. Unknown names are refused with the known ones listed.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from socialmdp.settings import PhysicsSettings, RobotSpec
from socialmdp.world.layout import Layout

SceneBuilder = Callable[[Layout, PhysicsSettings], Any]
"""``build(layout, physics) -> socialmdp.physical.scene.Scene`` (or a scene with the same fields)."""
TaskBridge = Callable[[Any, tuple[int, ...], tuple[int, int], PhysicsSettings], tuple[Any, Any]]
"""``tasks(scene, cells, actions, physics) -> (yellow, red)`` `socialmdp.physical.bridge.RobotTask`s."""


@dataclass(frozen=True)
class RobotKind:
    """One kind of robot.

    Attributes:
        name: The name `RobotSpec.kind` uses.
        build_scene: Builds the compiled scene of a layout.
        controller: Default ``controllers.make_controller`` kind for each robot.
        tasks_for_step: Turns a joint action at a discrete state into per-robot task sequences.
    """

    name: str
    build_scene: SceneBuilder
    controller: str
    tasks_for_step: TaskBridge


def _diffdrive_scene(layout: Layout, physics: PhysicsSettings):
    from socialmdp.physical.scene import build_scene

    return build_scene(layout, physics.cell_size, robot="diffdrive", robot_yaw=physics.robot.yaw)


def _grid_tasks(scene, cells: tuple[int, ...], actions: tuple[int, int], physics: PhysicsSettings):
    from socialmdp.physical.bridge import tasks_for_step

    return tasks_for_step(scene, cells, actions, infeasible=physics.infeasible, hold_time=physics.hold_time)


ROBOT_KINDS: dict[str, RobotKind] = {
    "diffdrive": RobotKind("diffdrive", _diffdrive_scene, "push", _grid_tasks),
}
"""Registered robot kinds by name."""


def register_robot_kind(kind: RobotKind) -> None:
    """Makes ``kind`` available to `RobotSpec.kind` (a kind of the same name is replaced)."""
    ROBOT_KINDS[kind.name] = kind


def robot_kind(spec: RobotSpec) -> RobotKind:
    """The registered kind ``spec`` names.

    Raises:
        ValueError: naming the unknown kind and the known ones.
    """
    try:
        return ROBOT_KINDS[spec.kind]
    except KeyError:
        raise ValueError(f"robot kind {spec.kind!r} is not one of {', '.join(sorted(ROBOT_KINDS))}") from None


def controller_kind(spec: RobotSpec) -> str:
    """The controller kind of ``spec``: its own, or its robot kind's default.

    Raises:
        ValueError: naming a controller kind ``controllers.make_controller`` does not know.
    """
    from controllers import CONTROLLER_KINDS

    kind = robot_kind(spec).controller if spec.controller is None else spec.controller
    if kind not in CONTROLLER_KINDS:
        raise ValueError(f"unknown controller kind {kind!r}; known kinds: {sorted(CONTROLLER_KINDS)}")
    return kind
