"""`GridWorld`: the discrete world as a PettingZoo parallel environment (the one joint transition), and
`run_discrete`, which runs an episode in it."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import replace

import numpy as np

from socialmdp.env.episode import Policy, run_episode
from socialmdp.env.recorders import TrajectoryRecorder
from socialmdp.env.world import SocialWorld
from socialmdp.planning.agent import SocialAgent, make_agents
from socialmdp.planning.nested import PlannerConfig
from socialmdp.scenarios import Scenario
from socialmdp.settings import DEFAULT_SETTINGS, Settings
from socialmdp.trajectory import StepRecord, Trajectory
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


def run_discrete(scenario: Scenario, settings: Settings | PlannerConfig = DEFAULT_SETTINGS, *,
                 seed: int | None = None, steps: int | None = None,
                 on_step: Callable[[StepRecord], None] | None = None,
                 agents: Sequence[SocialAgent | Policy] | None = None) -> Trajectory:
    """Runs a scenario in the discrete world.

    Args:
        scenario: What to run.
        settings: Planner settings, seed (both robots' generators) and episode length (default: the
            scenario's). A bare `PlannerConfig` stands for the default settings with that planner.
        seed: Shorthand for ``settings.seed`` (replaces it when given).
        steps: Shorthand for ``settings.steps`` (replaces it when given).
        on_step: Called with each finished step (for printing progress).
        agents: Robots to use instead of the scenario's defaults (e.g. restricted hypotheses, or any
            `socialmdp.env.Policy`).

    Returns:
        The `Trajectory`.
    """
    if isinstance(settings, PlannerConfig):
        settings = Settings(planner=settings)
    if seed is not None or steps is not None:
        settings = replace(settings, seed=settings.seed if seed is None else seed,
                           steps=settings.steps if steps is None else steps)
    if agents is None:
        agents = make_agents(scenario.layout, scenario.yellow, scenario.red, scenario.levels,
                             settings.planner, settings.seed)
    recorder = TrajectoryRecorder(on_step)
    run_episode(scenario, agents, GridWorld(scenario, settings), (recorder,))
    return recorder.trajectory
