"""Physics faults a closed-loop episode must notice: a robot flipped or stuck on something, an object lost.

`detect_faults` reads the poses of every robot and object (``data.xpos``, ``data.xmat``) and names what
has gone wrong, per entity; the episode records each fault with its step, ends the step's task of a
faulty robot instead of letting it run into the time limit, and goes on.

Fault kinds (thresholds below; base origins sit on the surface at rest: the floor, or the table's top on
the tabletop, `Scene.surface_z`):

- ``"flipped"``: a robot or object whose up axis leans more than `FLIP_TILT` from the world's z (it lies
  on its side or its back and cannot drive or be pushed as a box);
- ``"stuck"``: a robot or object lifted more than `LIFT_HEIGHT`, or a robot leaning more than `STUCK_TILT`
  (but not flipped): it has ridden onto an object or a wall (a robot's wheels have lost the floor);
- ``"out_of_grid"``: a robot or object whose origin lies outside the grid's rectangle, beyond the
  boundary wall.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import mujoco
import numpy as np

from socialmdp.physical.scene import Scene
from socialmdp.world.layout import AGENTS

FLIP_TILT = math.radians(60.0)
"""Tilt of a body's up axis beyond which it counts as flipped, radians."""
STUCK_TILT = math.radians(15.0)
"""Tilt of a robot beyond which it counts as stuck on something (not flipped), radians."""
LIFT_HEIGHT = 0.03
"""Height of a base origin above the surface it rests on (`Scene.surface_z`) beyond which it counts as
lifted, metres."""
ROBOT_FAULTS = ("flipped", "stuck")
"""Fault kinds that keep a robot from driving (the episode then has it hold)."""


@dataclass(frozen=True)
class Fault:
    """One physics fault of one entity.

    Attributes:
        kind: ``"flipped"``, ``"stuck"`` or ``"out_of_grid"``.
        entity: ``"yellow"``, ``"red"`` or an object's name.
        detail: What was measured, for a person (tilt in degrees, height, position).
    """

    kind: str
    entity: str
    detail: str


@functools.lru_cache(maxsize=16)
def _free_bodies(scene: Scene) -> tuple[np.ndarray, tuple[str, ...]]:
    """Body ids ``[F]`` and names of the robots and objects that move on a free joint, in layout order.

    Only free bodies can flip, ride up or leave the grid; an arm's paddle (a link of a fixed-base arm) is
    not one, and is left out. Scenes hash by identity.
    """
    model = scene.model
    ids, names = [], []
    for name in scene.layout.entity_names:
        body = model.body(scene.bodies[name])
        joints = range(int(body.jntadr[0]), int(body.jntadr[0] + body.jntnum[0]))
        if any(model.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE for j in joints):
            ids.append(body.id)
            names.append(name)
    return np.array(ids, dtype=int), tuple(names)


def detect_faults(scene: Scene, data: mujoco.MjData) -> tuple[Fault, ...]:
    """The faults of every free-moving robot and object now, in layout order (empty when all is well).

    Tilt is ``arccos(R_zz)``, the angle between a body's up axis (the third column of its rotation
    matrix ``R``) and the world's z; height is the origin's z above the surface (`Scene.surface_z`); the
    grid spans ``|x| <= W c / 2`` and ``|y| <= H c / 2`` (`socialmdp.physical.scene`).
    """
    layout = scene.layout
    ids, names = _free_bodies(scene)
    pos = data.xpos[ids]                                                   # [E, 3]
    tilt = np.arccos(np.clip(data.xmat[ids, 8], -1.0, 1.0))                # [E]
    half = np.array([layout.width, layout.height]) * scene.cell_size / 2   # [2]
    outside = np.any(np.abs(pos[:, :2]) > half, axis=1)                    # [E]
    lifted = pos[:, 2] - scene.surface_z > LIFT_HEIGHT                     # [E]
    faults = []
    for k, name in enumerate(names):
        robot = name in AGENTS
        x, y, z = pos[k]
        where = f"at ({x:.2f}, {y:.2f}, {z:.2f}) m, tilted {math.degrees(tilt[k]):.0f} deg"
        if tilt[k] > FLIP_TILT:
            faults.append(Fault("flipped", name, where))
        elif lifted[k] or (robot and tilt[k] > STUCK_TILT):
            faults.append(Fault("stuck", name, where))
        if outside[k]:
            faults.append(Fault("out_of_grid", name, where))
    return tuple(faults)
