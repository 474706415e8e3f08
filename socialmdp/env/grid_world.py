"""`GridWorld`: the discrete world as a PettingZoo parallel environment (the one joint transition)."""

from __future__ import annotations

import numpy as np

from socialmdp.env.world import SocialWorld
from socialmdp.world.transition import step


class GridWorld(SocialWorld):
    """The discrete world: each step is ``socialmdp.world.transition.step``, the planner's own transition.

    See `socialmdp.env.world` for agents, spaces, rewards and truncation. ``render()`` (with
    ``render_mode="rgb_array"``) draws the current cells in the MuJoCo scene through the stimulus renderer
    (each robot and object at its cell centre); that needs MuJoCo and an off-screen OpenGL backend.
    """

    _still = None

    def _start(self) -> tuple[int, ...]:
        return self.layout.initial_cells()

    def _transition(self, cells: tuple[int, ...], actions: tuple[int, int]) -> tuple[int, ...]:
        return step(self.layout, cells, actions)

    def render(self) -> np.ndarray | None:
        """An RGB image ``[height, width, 3]`` (uint8) of the current cells, or None without a render mode."""
        if self.render_mode is None:
            return None
        if self._still is None:
            from socialmdp.env.grid_render import CellRenderer

            self._still = CellRenderer(self.layout, self.settings)
        return self._still.render(self.cells)

    def close(self) -> None:
        if self._still is not None:
            self._still.close()
            self._still = None
