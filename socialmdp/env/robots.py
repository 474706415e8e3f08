"""Robot kinds a `MujocoWorld` can run: a scene builder, a default controller, the action-to-task bridge.

A `RobotKind` is what changes when the robots change: how the scene is built from a layout (two wheeled
robots on the grid arena; an arm on a tabletop), which ``controllers.make_controller`` kind drives each robot
by default, and how one discrete joint action becomes each robot's controller tasks. `RobotSpec` in the
settings names the kind (and may name another controller); `MujocoWorld` looks it up here. Two are
registered: "diffdrive" and "arm" (two 6-DoF arms on a tabletop: its own scene builder and controller kind,
the same bridge). To add a robot, ``register_robot_kind(RobotKind(name, build_scene, controller, tasks))``:
the episode loop, the recorders and the planner stay as they are. Unknown names are refused with the known
ones listed.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from socialmdp.physical.defaults import DEFAULT_CELL_SIZE
from socialmdp.settings import PhysicsSettings, RobotSpec
from socialmdp.world.layout import Layout

SceneBuilder = Callable[[Layout, PhysicsSettings], Any]
"""``build(layout, physics) -> socialmdp.physical.scene.Scene`` (or a scene with the same fields)."""
TaskBridge = Callable[..., tuple[Any, Any]]
"""``tasks(scene, cells, actions, physics, recovery) -> (yellow, red)`` `RobotTask`s
(`socialmdp.physical.bridge`); ``recovery`` is a `socialmdp.physical.bridge.Recovery` (per robot: retries
of a failed command, disabled by a physics fault), which a bridge may ignore."""


@dataclass(frozen=True)
class RobotKind:
    """One kind of robot.

    Attributes:
        name: The name `RobotSpec.kind` uses.
        build_scene: Builds the compiled scene of a layout.
        controller: Default ``controllers.make_controller`` kind for each robot.
        tasks_for_step: Turns a joint action at a discrete state into per-robot task sequences.
        cell_size: Edge of a grid cell, metres, when ``PhysicsSettings.cell_size`` is None; None leaves it
            to the scene builder, which fits it to the layout (the arms' tabletop).
    """

    name: str
    build_scene: SceneBuilder
    controller: str
    tasks_for_step: TaskBridge
    cell_size: float | None = DEFAULT_CELL_SIZE

    def cell_size_of(self, physics: PhysicsSettings) -> float | None:
        """The cell size a scene of this kind is built with: the physics settings', else the kind's own
        (None: the scene builder's for the layout)."""
        return self.cell_size if physics.cell_size is None else physics.cell_size


def _diffdrive_scene(layout: Layout, physics: PhysicsSettings):
    from socialmdp.physical.scene import build_scene

    return build_scene(layout, DIFFDRIVE.cell_size_of(physics), robot="diffdrive",
                       robot_yaw=physics.robot.yaw)


def _arm_scene(layout: Layout, physics: PhysicsSettings):
    from socialmdp.physical.tabletop import build_tabletop

    return build_tabletop(layout, ARM.cell_size_of(physics))


def _grid_tasks(scene, cells: tuple[int, ...], actions: tuple[int, int], physics: PhysicsSettings,
                recovery=None):
    from socialmdp.physical.bridge import NO_RECOVERY, tasks_for_step

    recovery = NO_RECOVERY if recovery is None else recovery
    return tasks_for_step(scene, cells, actions, infeasible=physics.infeasible, hold_time=physics.hold_time,
                          retries=recovery.retries, disabled=recovery.disabled)


DIFFDRIVE = RobotKind("diffdrive", _diffdrive_scene, "push", _grid_tasks)
"""Two wheeled robots on the grid arena, 0.5 m cells (`socialmdp.physical.scene`)."""
ARM = RobotKind("arm", _arm_scene, "arm", _grid_tasks, cell_size=None)
"""Two 6-DoF arms pushing with paddles on a tabletop (`socialmdp.physical.tabletop`), cells of up to
`TABLETOP_CELL_SIZE` (0.07 m) fitted to the arms' reach (0.0632 m on the paper's 11 x 11 lattice): the agent
is the paddle, so the same bridge turns actions into the same tasks."""
ROBOT_KINDS: dict[str, RobotKind] = {"diffdrive": DIFFDRIVE, "arm": ARM}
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


def check_robot(spec: RobotSpec) -> None:
    """Refuses, before any work, a robot or controller kind that is not registered (one line naming it).

    The defaults need no check (and no import of the controllers, which load MuJoCo).

    Raises:
        ValueError: naming the unknown kind and the known ones.
    """
    if spec.kind == RobotSpec().kind and spec.controller is None:
        return
    controller_kind(spec)
