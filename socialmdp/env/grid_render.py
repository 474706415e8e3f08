"""Images of discrete states: each robot and object placed at its cell centre in the MuJoCo scene."""

from __future__ import annotations

# ruff: noqa: I001  (gl must be imported before mujoco: it chooses MUJOCO_GL)
from socialmdp.video import gl  # noqa: F401

import mujoco
import numpy as np

from socialmdp.env.robots import robot_kind
from socialmdp.physical.scene import FREE_JOINT
from socialmdp.settings import Settings
from socialmdp.video.render import FrameRenderer
from socialmdp.world.layout import Layout


class CellRenderer:
    """Renders cells ``(yellow, red, *objects)`` with the settings' camera, size and preset."""

    def __init__(self, layout: Layout, settings: Settings) -> None:
        self.scene = robot_kind(settings.physics.robot).build_scene(layout, settings.physics)
        self.data = mujoco.MjData(self.scene.model)
        mujoco.mj_forward(self.scene.model, self.data)
        r = settings.render
        self.renderer = FrameRenderer(self.scene.model, width=r.width, height=r.height, camera=r.camera,
                                      preset=r.preset)
        self._qpos = [self.scene.model.joint(f"{name}/{FREE_JOINT}").qposadr[0]
                      for name in layout.entity_names]

    def render(self, cells: tuple[int, ...]) -> np.ndarray:
        """An RGB image ``[height, width, 3]`` of the scene with every entity at its cell's centre."""
        for adr, cell in zip(self._qpos, cells, strict=True):
            self.data.qpos[adr:adr + 2] = self.scene.cell_centers[int(cell)]
        mujoco.mj_forward(self.scene.model, self.data)
        return self.renderer.render(self.data)

    def close(self) -> None:
        self.renderer.close()
