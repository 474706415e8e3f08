"""How the planner values waiting: self-loops in closed form, and the belief that the other has stopped."""

import numpy as np
import pytest

from socialmdp.planning.agent import SocialAgent
from socialmdp.planning.bellman import exact_q, finite_horizon_q, loop_probability
from socialmdp.planning.nested import NestedPlanner, PlannerConfig
from socialmdp.rewards import AgentType, PhysicalGoal
from socialmdp.world.grid import N_ACTIONS, NOOP
from tests.planning.worlds import AXE_TO_TREE, HELP, STAY_AT_SITE

GAMMA = 0.99
RIGHT = 4


def waiting_graph():
    """One interior state: no-op (whatever the other does) comes back to it, a move reaches a leaf.

    Waiting earns 0.9 a step; moving costs 1 and reaches a leaf worth 100. The state's own estimate
    (its leaf value before any backup) is an optimistic 101, as a lone value that ignores the other
    robot would be."""
    succ = np.ones((1, N_ACTIONS, N_ACTIONS), dtype=int)
    succ[0, NOOP, :] = 0
    Rbar = np.full((1, N_ACTIONS), -1.0)
    Rbar[0, NOOP] = 0.9
    pi = np.full((1, N_ACTIONS), 1.0 / N_ACTIONS)
    return succ, Rbar, pi, np.array([101.0, 100.0])


def test_loop_probability_counts_the_others_actions_that_lead_back():
    succ, _, pi, _ = waiting_graph()
    succ[0, NOOP, RIGHT] = 1                       # the other's right move changes the state
    p = loop_probability(succ, pi)
    assert p[0, NOOP] == pytest.approx(0.8)
    assert np.all(p[0, 1:] == 0)


def test_a_shallow_lookahead_makes_waiting_look_better_than_it_is_and_closed_loops_do_not():
    succ, Rbar, pi, leaf = waiting_graph()
    plain = finite_horizon_q(succ, Rbar, pi, leaf, GAMMA, sweeps=1)
    closed = finite_horizon_q(succ, Rbar, pi, leaf, GAMMA, sweeps=1, closed_loops=True)
    # H = 1 backup: waiting is 0.9 + gamma 101 (the optimistic estimate of the very state it stays in)
    assert plain[0, NOOP] == pytest.approx(0.9 + GAMMA * 101)
    assert plain[0].argmax() == NOOP
    # closed: V* = max(0.9 / (1 - gamma), -1 + gamma 100) = 98, and waiting once is worth 0.9 + gamma 98
    assert closed[0, RIGHT] == pytest.approx(-1 + GAMMA * 100)
    assert closed[0, NOOP] == pytest.approx(0.9 + GAMMA * 98)
    assert closed[0].argmax() != NOOP


def test_closed_loops_keep_the_bellman_fixed_point():
    rng = np.random.default_rng(3)
    m = 7
    succ = rng.integers(m, size=(m, N_ACTIONS, N_ACTIONS))
    succ[:, NOOP, NOOP] = np.arange(m)             # waiting together keeps every state
    Rbar = rng.normal(size=(m, N_ACTIONS))
    pi = rng.dirichlet(np.ones(N_ACTIONS), size=m)
    exact = exact_q(succ, Rbar, pi, GAMMA)
    closed = finite_horizon_q(succ, Rbar, pi, np.zeros(m), GAMMA, sweeps=4000, closed_loops=True)
    np.testing.assert_allclose(closed, exact, atol=1e-6)


def agent(hazard: float) -> SocialAgent:
    goal = PhysicalGoal("tree", "axe")
    return SocialAgent(0, AgentType(goal), 1, (goal,), PlannerConfig(inert_hazard=hazard))


def predict(robot: SocialAgent, p_noop: float) -> None:
    """Every hypothesis predicts a no-op with ``p_noop``, the rest spread over the moves."""
    pred = np.full((len(robot.belief.hypotheses), N_ACTIONS), (1 - p_noop) / (N_ACTIONS - 1))
    pred[:, NOOP] = p_noop
    robot._predicted = pred


def test_no_ops_the_model_did_not_expect_make_the_other_look_inert_and_a_move_undoes_it():
    robot = agent(0.01)
    assert robot.belief.inert == pytest.approx(0.01)
    seen = []
    for _ in range(3):
        predict(robot, 0.02)
        robot.observe(NOOP)
        seen.append(robot.belief.inert)
    assert seen[0] > 0.2 and seen[1] > seen[0] and seen[2] > 0.95
    predict(robot, 0.02)
    robot.observe(RIGHT)
    assert robot.belief.inert < 0.02
    # so sure that the posterior has rounded to 1: a move still refutes it (Bayes' rule alone is 0 / 0)
    for _ in range(40):
        predict(robot, 0.0)
        robot.observe(NOOP)
    assert robot.belief.inert == 1.0
    predict(robot, 0.0)
    robot.observe(RIGHT)
    assert robot.belief.inert == pytest.approx(0.01)


def test_expected_no_ops_are_little_evidence_and_no_hazard_means_no_inert_belief():
    robot = agent(0.01)
    predict(robot, 0.95)
    robot.observe(NOOP)
    assert robot.belief.inert < 0.03
    plain = agent(0.0)
    for _ in range(5):
        predict(plain, 0.02)
        plain.observe(NOOP)
    assert plain.belief.inert is None


def test_the_inert_mixture_is_the_model_at_zero_weight_and_lets_the_other_stay_at_full_weight():
    planner = NestedPlanner(HELP, HELP.initial_cells(), PlannerConfig())
    own, hyps = AgentType(STAY_AT_SITE), [AgentType(AXE_TO_TREE)]
    q_model, _ = planner.mixture_q(1, 0, own, hyps, np.ones(1))
    q_zero, _ = planner.mixture_q(1, 0, own, hyps, np.ones(1), inert=0.0)
    np.testing.assert_array_equal(q_model, q_zero)
    q_stay, _ = planner.mixture_q(1, 0, own, hyps, np.ones(1), inert=1.0)
    assert not np.allclose(q_stay, q_model)
