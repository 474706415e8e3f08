"""Discrete episodes: `run_discrete` runs `socialmdp.env.run_episode` in a `GridWorld`."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import replace

from socialmdp.env.episode import Policy, run_episode
from socialmdp.env.grid_world import GridWorld
from socialmdp.env.recorders import TrajectoryRecorder
from socialmdp.planning.agent import SocialAgent, make_agents
from socialmdp.planning.nested import PlannerConfig
from socialmdp.scenarios import Scenario
from socialmdp.settings import DEFAULT_SETTINGS, Settings
from socialmdp.trajectory import StepRecord, Trajectory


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
