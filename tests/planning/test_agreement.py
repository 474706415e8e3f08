"""The fast solver against exact joint value iteration on a world small enough for both."""

from socialmdp.planning.agreement import agreement
from socialmdp.planning.graph import build_graph
from socialmdp.planning.nested import NestedPlanner, PlannerConfig
from socialmdp.rewards import AgentType, SocialGoal, default_goals
from socialmdp.world import parse_layout

TINY = parse_layout("""
Y..T
.A..
....
C..R
""", name="tiny4")


def test_exact_graph_is_closed_and_fast_graph_has_leaves():
    full = build_graph(TINY, TINY.initial_cells(), horizon=None)
    assert not full.leaf.any()
    assert full.succ.max() < full.n_states
    short = build_graph(TINY, TINY.initial_cells(), horizon=2)
    assert short.leaf.any() and short.n_states < full.n_states
    assert set(short.depth.tolist()) == {0, 1, 2}
    # the interior rows come first, the leaves after them (the solvers slice the interior off)
    m = short.n_interior
    assert full.n_interior == full.n_states and 0 < m < short.n_states
    assert not short.leaf[:m].any() and short.leaf[m:].all()


def test_fast_agrees_with_exact_on_a_tiny_world():
    goals = default_goals(TINY)
    pairs = [(AgentType(goals[0], x), AgentType(goals[1])) for x in (SocialGoal.NONE, SocialGoal.COOPERATION)]
    result = agreement(TINY, pairs, (1, 0), steps=4, fast=PlannerConfig(horizon=6, sweeps=12))
    assert result.decisions == 2 * 2 * 4
    # The figure for the product is measured by `make bench` (docs/PERFORMANCE.md); this guards
    # against the solver drifting far from the exact one (it measured 0.62-0.69 here).
    assert result.rate >= 0.6, result


def test_exact_planner_values_are_finite():
    goals = default_goals(TINY)
    p = NestedPlanner(TINY, TINY.initial_cells(), PlannerConfig(solver="exact"))
    q = p.level0_q(0, AgentType(goals[0]))
    assert q.shape == (p.graph.n_states, 5)
    assert (q < 1.25 / (1 - 0.99)).all()          # no reward exceeds rho per step
