"""How often the fast (horizon) solver picks an action the exact joint solver also deems best.

On worlds small enough for exact joint value iteration, run episodes with the fast planner;
at every visited state and for every robot, recompute the decision with the exact solver
from the same belief (`compare_decisions`), and count a match when the fast action is among the
exact optimal actions (within 1e-6 of the exact maximum: ties are real in symmetric grids). The
same decisions give the exact solver's regret of the fast action (`socialmdp.planning.regret`).

The exact planner is built once per world on the whole reachable space from the start, so
every state an episode visits is in it; its nested models do not depend on the beliefs and are
solved once for all episodes and steps (only each robot's belief mixture is re-solved).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field, replace

from socialmdp.planning.agent import make_agents
from socialmdp.planning.nested import NestedPlanner, PlannerConfig
from socialmdp.rewards import AgentType, SocialGoal
from socialmdp.world.layout import Layout
from socialmdp.world.transition import step

TIE = 1e-6
"""Two exact Q values within this of each other are equal (ties are real in symmetric grids)."""


@dataclass(frozen=True)
class Decision:
    """One decision of a fast-planner episode, and the exact solver's values of it.

    Attributes:
        pair: Index of the episode's type pair.
        t: Step.
        robot: The deciding robot.
        social: Its social goal (`SocialGoal.value`).
        cells: The state.
        fast_action: What the fast planner chose.
        exact_q: ``[A]`` the exact Q of the deciding robot at that state, from the same belief.
    """

    pair: int
    t: int
    robot: int
    social: str
    cells: tuple[int, ...]
    fast_action: int
    exact_q: tuple[float, ...]

    @property
    def regret(self) -> float:
        """``Q*(best) - Q*(chosen)``, in reward units (>= 0)."""
        return max(self.exact_q) - self.exact_q[self.fast_action]

    @property
    def optimal(self) -> bool:
        """The fast action is among the exact optimal ones (within `TIE`)."""
        return self.regret <= TIE


@dataclass(frozen=True)
class AgreementResult:
    """Counts of matching decisions.

    Attributes:
        matches: Decisions where the fast action is exact-optimal.
        decisions: Decisions compared.
        by_social: ``{social goal: (matches, decisions)}`` of the robot deciding.
        by_robot: ``((matches, decisions) of yellow, (matches, decisions) of red)``.
        mismatches: Every decision whose fast action is not exact-optimal, for diagnosis.
    """

    matches: int
    decisions: int
    by_social: dict[str, tuple[int, int]]
    by_robot: tuple[tuple[int, int], tuple[int, int]] = ((0, 0), (0, 0))
    mismatches: tuple[Decision, ...] = field(default=(), repr=False)

    @property
    def rate(self) -> float:
        return self.matches / max(self.decisions, 1)


def exact_planner(layout: Layout, fast: PlannerConfig = PlannerConfig()) -> NestedPlanner:
    """The exact reference for ``layout``: the whole space reachable from the start, solved lazily."""
    return NestedPlanner(layout, layout.initial_cells(), replace(fast, solver="exact"))


def compare_decisions(layout: Layout, pairs: list[tuple[AgentType, AgentType]],
                      levels: tuple[int, int] | list[tuple[int, int]], steps: int,
                      fast: PlannerConfig = PlannerConfig(), seed: int = 0,
                      exact: NestedPlanner | None = None,
                      make_planner: Callable[[tuple[int, ...]], NestedPlanner] | None = None
                      ) -> list[Decision]:
    """Every decision of fast-planner episodes, with the exact Q of the deciding robot from its belief.

    Args:
        layout: A world small enough for the exact solver (a few 10^4 joint states).
        pairs: ``(yellow type, red type)`` per episode.
        levels: Both robots' levels, for every pair or one ``(yellow, red)`` per pair.
        steps: Episode length.
        fast: The fast planner's settings; the exact planner uses the same but ``solver="exact"``.
        seed: Seeds the robots' tie-breaking.
        exact: A prebuilt `exact_planner` for ``layout`` (shares its solves across calls).
        make_planner: Builds the fast planner at a state (default: ``NestedPlanner(layout, cells, fast)``);
            a diagnostic may swap parts of it for the exact solver's.

    Returns:
        One `Decision` per robot and step, in the order taken (pair, step, yellow before red).
    """
    exact = exact_planner(layout, fast) if exact is None else exact
    if make_planner is None:
        def make_planner(cells: tuple[int, ...]) -> NestedPlanner:
            return NestedPlanner(layout, cells, fast)
    per_pair = [tuple(levels)] * len(pairs) if isinstance(levels[0], int) else list(levels)
    out = []
    for p, ((yellow, red), lv) in enumerate(zip(pairs, per_pair)):
        agents = make_agents(layout, yellow, red, lv, fast, seed)
        cells = layout.initial_cells()
        for t in range(steps):
            planner_fast = make_planner(cells)
            at = exact.graph.index_of(cells)
            actions = []
            for agent in agents:
                q_exact, _ = agent.evaluate(exact, at)       # before `act`, which moves the belief on
                a = agent.act(planner_fast)
                out.append(Decision(p, t, agent.index, agent.agent_type.social.value, tuple(cells), a,
                                    tuple(float(q) for q in q_exact)))
                actions.append(a)
            agents[0].observe(actions[1])
            agents[1].observe(actions[0])
            cells = step(layout, cells, (actions[0], actions[1]))
    return out


def agreement(layout: Layout, pairs: list[tuple[AgentType, AgentType]],
              levels: tuple[int, int] | list[tuple[int, int]], steps: int,
              fast: PlannerConfig = PlannerConfig(), seed: int = 0,
              exact: NestedPlanner | None = None,
              make_planner: Callable[[tuple[int, ...]], NestedPlanner] | None = None) -> AgreementResult:
    """Compare fast and exact decisions along fast-planner episodes (`compare_decisions`'s arguments)."""
    return agreement_of(compare_decisions(layout, pairs, levels, steps, fast, seed, exact, make_planner))


def agreement_of(decisions: list[Decision]) -> AgreementResult:
    """Counts of the ``decisions`` whose fast action is exact-optimal (`Decision.optimal`)."""
    by_social: dict[str, list[int]] = {x.value: [0, 0] for x in SocialGoal}
    by_robot = [[0, 0], [0, 0]]
    mismatches = []
    for d in decisions:
        ok = d.optimal
        for tally in (by_social[d.social], by_robot[d.robot]):
            tally[0] += ok
            tally[1] += 1
        if not ok:
            mismatches.append(d)
    matches = by_robot[0][0] + by_robot[1][0]
    n = by_robot[0][1] + by_robot[1][1]
    return AgreementResult(matches, n, {k: (v[0], v[1]) for k, v in by_social.items() if v[1]},
                           ((by_robot[0][0], by_robot[0][1]), (by_robot[1][0], by_robot[1][1])),
                           tuple(mismatches))
