"""The fast solver against exact joint value iteration on a world small enough for both."""

import numpy as np

from socialmdp.planning.agreement import agreement
from socialmdp.planning.graph import build_graph
from socialmdp.planning.nested import NestedPlanner, PlannerConfig
from socialmdp.rewards import AgentType, SocialGoal, object_goals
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
    goals = object_goals(TINY)
    pairs = [(AgentType(goals[0], x), AgentType(goals[1])) for x in (SocialGoal.NONE, SocialGoal.COOPERATION)]
    result = agreement(TINY, pairs, (1, 0), steps=4, fast=PlannerConfig(horizon=6, sweeps=12))
    assert result.decisions == 2 * 2 * 4
    # The figure for the product is measured by `make bench` (docs/PERFORMANCE.md); this guards
    # against the solver drifting far from the exact one (it measured 0.62-0.69 here).
    assert result.rate >= 0.6, result


def test_exact_planner_values_are_finite():
    goals = object_goals(TINY)
    p = NestedPlanner(TINY, TINY.initial_cells(), PlannerConfig(solver="exact"))
    q = p.level0_q(0, AgentType(goals[0]))
    assert q.shape == (p.graph.n_states, 5)
    assert (q < 1.25 / (1 - 0.99)).all()          # no reward exceeds rho per step


def test_with_the_exact_models_and_leaves_the_fast_planner_is_the_exact_one():
    """The diagnostic of benchmarks/agreement_sources.py: swapping in both exact parts leaves only the
    fast backups, which then start at the exact fixed point, so the Q values are the exact ones; with the
    fast parts the values differ (what the diagnostic apportions)."""
    from benchmarks.agreement_sources import PartlyExactPlanner
    from socialmdp.planning.agent import make_agents
    from socialmdp.planning.agreement import exact_planner

    goals = object_goals(TINY)
    config = PlannerConfig(horizon=2)
    exact = exact_planner(TINY, config)
    yellow, _ = make_agents(TINY, AgentType(goals[0], SocialGoal.COOPERATION), AgentType(goals[1]), (2, 1),
                            config)
    cells = TINY.initial_cells()
    q_exact, _ = yellow.evaluate(exact, exact.graph.index_of(cells))
    both = PartlyExactPlanner(TINY, cells, config, exact, models=True, leaves=True)
    assert np.allclose(yellow.evaluate(both)[0], q_exact, atol=1e-6)
    fast = PartlyExactPlanner(TINY, cells, config, exact, models=False, leaves=False)
    assert not np.allclose(yellow.evaluate(fast)[0], q_exact, atol=1e-2)
