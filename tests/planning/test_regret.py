"""The exact solver's regret of a decision: known answers by hand, and the exact solver's own regret zero."""

from dataclasses import replace

import numpy as np
import pytest

from socialmdp.planning.agent import make_agents
from socialmdp.planning.agreement import Decision, agreement_of, compare_decisions, exact_planner
from socialmdp.planning.nested import NestedPlanner, PlannerConfig
from socialmdp.planning.regret import decision_row, regret_of, state_label
from socialmdp.rewards import AgentType, PhysicalGoal, SocialGoal
from socialmdp.world import parse_layout
from socialmdp.world.grid import NOOP, UP

# Yellow stands in a pocket walled on all four sides: every move is a bump that leaves the state as it is
# and costs a move (1), a no-op costs 0.1. The next state, the other's action and so every later reward
# are the same either way, so by hand Q*(no-op) - Q*(move) = 1 - 0.1 = 0.9 for a neutral robot.
POCKET = parse_layout("""
###...
#Y#.T.
###.A.
...R.C
""", name="pocket")
AXE_SITE = PhysicalGoal("construction_site", "axe")


def decision(q, a, social="neutral", robot=0):
    return Decision(0, 0, robot, social, (0, 1, 2), a, tuple(q))


def test_regret_by_hand_on_given_values():
    q = (10.0, 9.0, 10.0, 7.5, 9.95)
    assert decision(q, 0).regret == 0 and decision(q, 2).optimal          # a tie is no regret
    assert decision(q, 3).regret == pytest.approx(2.5) and not decision(q, 4).optimal
    decisions = [decision(q, a) for a in range(5)] + [decision(q, 1, "conflict", 1)]
    result = regret_of(decisions, move_cost=2.0, worst=3)
    moves = np.array([0, 1, 0, 2.5, 0.05, 1]) / 2.0
    assert result.decisions == 6 and result.mean == pytest.approx(moves.mean())
    assert result.below_one == pytest.approx(5 / 6)                   # only the 2.5 is a move (of 2) or more
    assert result.zero == pytest.approx(2 / 6) == agreement_of(decisions).rate
    assert result.max == pytest.approx(1.25)
    assert [d.fast_action for d in result.worst] == [3, 1, 1]          # worst first, ties in order
    assert result.by_social == {"neutral": (1, 5), "conflict": (0, 1)}
    # only decisions with regret are listed as the worst
    assert regret_of([decision(q, 0), decision(q, 4)], worst=5).worst == (decision(q, 4),)
    with pytest.raises(ValueError, match="move_cost"):
        regret_of(decisions, move_cost=0)


def test_a_bump_in_a_pocket_costs_exactly_point_nine_moves_by_the_exact_solver():
    exact = exact_planner(POCKET)
    cells = POCKET.initial_cells()
    yellow, _ = make_agents(POCKET, AgentType(AXE_SITE), AgentType(AXE_SITE), (1, 0))
    q, _ = yellow.evaluate(exact, exact.graph.index_of(cells))
    bump = Decision(0, 0, 0, "neutral", cells, UP, tuple(q))
    assert int(np.argmax(q)) == NOOP and np.allclose(np.delete(q, NOOP), q[UP])
    assert bump.regret == pytest.approx(0.9, abs=1e-9)
    result = regret_of([bump, replace(bump, fast_action=NOOP)])
    assert result.mean == pytest.approx(0.45) and result.below_one == 1.0 and result.zero == 0.5
    row = decision_row(POCKET, result, bump)
    assert row["fast"] == "up" and row["exact_best"] == "noop" and row["regret_moves"] == pytest.approx(0.9)
    assert row["state"] == state_label(POCKET, cells) == "yellow 1,1  red 3,3  axe 2,4"


TINY = parse_layout("""
Y..T
.A..
....
C..R
""", name="tiny4")


def test_the_exact_solver_has_no_regret_of_itself_and_the_fast_planner_some_but_bounded():
    """With the exact solver in the fast planner's place (and no near-tie rule) every decision has zero
    regret; the fast planner on the same episodes shares the agreement rate with its zero-regret share."""
    goals = (PhysicalGoal("tree", "axe"), PhysicalGoal("construction_site", "axe"))
    pairs = [(AgentType(goals[0], SocialGoal.COOPERATION), AgentType(goals[1]))]
    config = PlannerConfig(noop_margin=0.0)
    exact = exact_planner(TINY, config)
    exact_config = replace(config, solver="exact")
    same = compare_decisions(TINY, pairs, (2, 1), 3, config, exact=exact,
                             make_planner=lambda cells: NestedPlanner(TINY, cells, exact_config))
    assert len(same) == 6 and all(d.regret <= 1e-6 for d in same)
    assert regret_of(same).zero == 1.0 and regret_of(same).mean < 1e-6
    fast = compare_decisions(TINY, pairs, (2, 1), 3, PlannerConfig(horizon=2), exact=exact)
    result = regret_of(fast)
    assert result.zero == agreement_of(fast).rate and all(d.regret >= 0 for d in fast)
    assert [(d.t, d.robot) for d in fast] == [(t, k) for t in range(3) for k in (0, 1)]
