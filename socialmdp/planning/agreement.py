"""How often the fast (horizon) solver picks an action the exact joint solver also deems best.

On worlds small enough for exact joint value iteration, run episodes with the fast planner;
at every visited state and for every robot, recompute the decision with the exact solver
from the same belief, and count a match when the fast action is among the exact optimal
actions (within 1e-6 of the exact maximum: ties are real in symmetric grids).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from socialmdp.planning.agent import make_agents
from socialmdp.planning.nested import NestedPlanner, PlannerConfig
from socialmdp.rewards import AgentType, SocialGoal
from socialmdp.world.layout import Layout
from socialmdp.world.transition import step


@dataclass(frozen=True)
class AgreementResult:
    """Counts of matching decisions.

    Attributes:
        matches: Decisions where the fast action is exact-optimal.
        decisions: Decisions compared.
        by_social: ``{social goal: (matches, decisions)}`` of the robot deciding.
    """

    matches: int
    decisions: int
    by_social: dict[str, tuple[int, int]]

    @property
    def rate(self) -> float:
        return self.matches / max(self.decisions, 1)


def agreement(layout: Layout, pairs: list[tuple[AgentType, AgentType]], levels: tuple[int, int],
              steps: int, fast: PlannerConfig = PlannerConfig(), seed: int = 0) -> AgreementResult:
    """Compare fast and exact decisions along fast-planner episodes.

    Args:
        layout: A world small enough for the exact solver (a few 10^4 joint states).
        pairs: ``(yellow type, red type)`` per episode.
        levels: Both robots' levels.
        steps: Episode length.
        fast: The fast planner's settings; the exact planner uses the same but ``solver="exact"``.
        seed: Seeds the robots' tie-breaking.
    """
    exact = replace(fast, solver="exact")
    exact_graph = None
    matches = decisions = 0
    by_social: dict[str, list[int]] = {x.value: [0, 0] for x in SocialGoal}
    for yellow, red in pairs:
        agents = make_agents(layout, yellow, red, levels, fast, seed)
        cells = layout.initial_cells()
        for _ in range(steps):
            planner_fast = NestedPlanner(layout, cells, fast)
            if exact_graph is None:
                exact_graph = NestedPlanner(layout, cells, exact).graph
            root = exact_graph.index_of(cells)
            planner_exact = NestedPlanner(layout, cells, exact, graph=_rerooted(exact_graph, root))
            actions = []
            for agent in agents:
                q_exact, _ = agent.evaluate(planner_exact)
                a = agent.act(planner_fast)
                ok = bool(q_exact[a] >= q_exact.max() - 1e-6)
                matches += ok
                decisions += 1
                tally = by_social[agent.agent_type.social.value]
                tally[0] += ok
                tally[1] += 1
                actions.append(a)
            agents[0].observe(actions[1])
            agents[1].observe(actions[0])
            cells = step(layout, cells, (actions[0], actions[1]))
    return AgreementResult(matches, decisions, {k: (v[0], v[1]) for k, v in by_social.items() if v[1]})


def _rerooted(graph, root: int):
    """The same closed graph with state ``root`` moved to index 0 (planners read the root there)."""
    n = graph.n_states
    perm = np.arange(n)
    perm[[0, root]] = perm[[root, 0]]
    inv = np.empty(n, dtype=np.int64)
    inv[perm] = np.arange(n)
    return replace(graph, cells=graph.cells[perm], succ=inv[graph.succ[perm]], depth=graph.depth[perm],
                   leaf=graph.leaf[perm])
