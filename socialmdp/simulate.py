"""Discrete episodes: both robots plan from the shared state, act at once, and update beliefs.

`decide` is the one decision step, used by the discrete loop here and by the physical loop in
`socialmdp.physical.episode`: one state graph and one `NestedPlanner` per step serve both
robots, so every MDP they have in common is solved once.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

from socialmdp.planning.agent import SocialAgent, make_agents
from socialmdp.planning.nested import NestedPlanner, PlannerConfig
from socialmdp.scenarios import Scenario
from socialmdp.trajectory import StepRecord, Trajectory
from socialmdp.world.transition import step


@dataclass(frozen=True)
class Decision:
    """Both robots' actions at one state, and what the decision cost."""

    actions: tuple[int, int]
    seconds: tuple[float, float]
    graph_seconds: float
    graph_states: int


def decide(agents: tuple[SocialAgent, SocialAgent], layout, cells: tuple[int, ...],
           config: PlannerConfig) -> Decision:
    """Plan from ``cells`` for both robots and choose their actions (beliefs are not updated)."""
    t0 = time.perf_counter()
    planner = NestedPlanner(layout, cells, config)
    t1 = time.perf_counter()
    actions, seconds = [], []
    for agent in agents:
        s = time.perf_counter()
        actions.append(agent.act(planner))
        seconds.append(time.perf_counter() - s)
    return Decision((actions[0], actions[1]), (seconds[0], seconds[1]), t1 - t0, planner.graph.n_states)


def observe(agents: tuple[SocialAgent, SocialAgent], actions: tuple[int, int]) -> None:
    """Each robot scores the other's action against its predictions (Eq. 5-6)."""
    agents[0].observe(actions[1])
    agents[1].observe(actions[0])


def run_discrete(scenario: Scenario, config: PlannerConfig = PlannerConfig(), seed: int = 0,
                 steps: int | None = None,
                 on_step: Callable[[StepRecord], None] | None = None,
                 agents: tuple[SocialAgent, SocialAgent] | None = None) -> Trajectory:
    """Run a scenario in the discrete world.

    Args:
        scenario: What to run.
        config: Planner settings.
        seed: Seeds both robots' generators.
        steps: Episode length (default: the scenario's).
        on_step: Called with each finished step (for printing progress).
        agents: Robots to use instead of the scenario's defaults (e.g. restricted hypotheses).

    Returns:
        The `Trajectory`.
    """
    layout = scenario.layout
    if agents is None:
        agents = make_agents(layout, scenario.yellow, scenario.red, scenario.levels, config, seed)
    traj = Trajectory.start(scenario, config, seed)
    cells = layout.initial_cells()
    for t in range(scenario.steps if steps is None else steps):
        decision = decide(agents, layout, cells, config)
        observe(agents, decision.actions)
        nxt = step(layout, cells, decision.actions)
        record = StepRecord.make(t, cells, decision, agents)
        traj.steps.append(record)
        if on_step is not None:
            on_step(record)
        cells = nxt
    traj.final_cells = cells
    return traj
