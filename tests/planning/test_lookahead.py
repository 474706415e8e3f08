"""The belief-space lookahead (`PlannerConfig.mixture` "lookahead" and "lookahead_shared"): two joint steps
with the belief Bayes-updated on each predicted move of the other, then QMDP under the belief the robot
would then hold, or one more decision and the shared mixture's values."""

from dataclasses import replace

import numpy as np
import pytest

from socialmdp.planning.agent import hypothesis_space
from socialmdp.planning.nested import NestedPlanner, PlannerConfig, model_key
from socialmdp.rewards import AgentType, SocialGoal, object_goals
from socialmdp.world import parse_layout
from socialmdp.world.grid import N_ACTIONS
from tests.planning.worlds import RED_SWAP, SWAP, YELLOW_SWAP

S = SocialGoal
GOALS = (YELLOW_SWAP, RED_SWAP)
OWN = AgentType(YELLOW_SWAP, S.EXCHANGE)
HYPOTHESES = hypothesis_space(GOALS, (S.NONE, S.COOPERATION, S.CONFLICT, S.EXCHANGE))
FAST = PlannerConfig(horizon=4, mixture="lookahead")
EXACT = replace(FAST, solver="exact")
TINY = parse_layout("""
Y..T
.A..
....
C..R
""", name="tiny4")                                   # small enough for the exact solver
TO_TREE, TO_SITE = object_goals(TINY)
TINY_OWN = AgentType(TO_TREE, S.COOPERATION)
TINY_HYPOTHESES = hypothesis_space((TO_TREE, TO_SITE), (S.NONE, S.COOPERATION, S.CONFLICT))


def _belief(weights: dict) -> np.ndarray:
    belief = np.zeros(len(HYPOTHESES))
    for hyp, w in weights.items():
        belief[HYPOTHESES.index(hyp)] = w
    return belief / belief.sum()


SPREAD = _belief({AgentType(RED_SWAP, S.COOPERATION): 1, AgentType(RED_SWAP, S.CONFLICT): 1,
                  AgentType(RED_SWAP, S.EXCHANGE): 1, AgentType(YELLOW_SWAP, S.NONE): 1})


def _q(config, belief, inert=0.0, layout=SWAP, own=OWN, hypotheses=HYPOTHESES):
    planner = NestedPlanner(layout, layout.initial_cells(), config)
    q, _ = planner.mixture_q(2, 0, own, hypotheses, belief, 0, inert)
    q_qmdp, _ = NestedPlanner(layout, layout.initial_cells(), replace(config, mixture="qmdp")).mixture_q(
        2, 0, own, hypotheses, belief, 0, inert)
    return planner, q, q_qmdp


def _by_loops(planner: NestedPlanner, belief: np.ndarray, values: np.ndarray | None = None) -> np.ndarray:
    """The lookahead's equations, one action at a time (no inert hypothesis); ``values``: V beyond s2's
    decision (the shared leaves), else QMDP at s2."""
    types = [h for h, b in zip(HYPOTHESES, belief) if b > 0]
    p = np.array([b for b in belief if b > 0])
    psi = [planner.other_policy(2, 0, OWN, h) for h in types]
    Q = [planner.q_values(2, 0, OWN, h) for h in types]
    R = [planner.reward_array(model_key(2, 0, OWN, h, planner.config.params)[1], 0) for h in types]
    succ, gamma, K = planner._succ[0], planner.config.params.gamma, len(types)

    def posterior(prior, s, move):
        joint = np.array([prior[k] * psi[k][s, move] for k in range(K)])
        return joint / joint.sum() if joint.sum() > 0 else joint

    def U_at(s2, p2, a2):
        if values is None:
            return sum(p2[k] * Q[k][s2, a2] for k in range(K))
        return sum(p2[k] * psi[k][s2, j2] * (R[k][s2, a2, j2] + gamma * values[succ[s2, a2, j2]])
                   for k in range(K) for j2 in range(N_ACTIONS))

    def W(s1, p1):
        best = -np.inf
        for a1 in range(N_ACTIONS):
            total = 0.0
            for j1 in range(N_ACTIONS):
                weight = sum(p1[k] * psi[k][s1, j1] for k in range(K))
                if weight == 0:
                    continue
                s2, p2 = succ[s1, a1, j1], posterior(p1, s1, j1)
                U = max(U_at(s2, p2, a2) for a2 in range(N_ACTIONS))
                total += sum(p1[k] * psi[k][s1, j1] * R[k][s1, a1, j1] for k in range(K)) + gamma * weight * U
            best = max(best, total)
        return best

    row = np.zeros(N_ACTIONS)
    for a in range(N_ACTIONS):
        for j in range(N_ACTIONS):
            weight = sum(p[k] * psi[k][0, j] for k in range(K))
            row[a] += sum(p[k] * psi[k][0, j] * R[k][0, a, j] for k in range(K))
            if weight > 0:
                row[a] += gamma * weight * W(succ[0, a, j], posterior(p, 0, j))
    return row


def test_the_vectorised_lookahead_is_its_equations():
    planner, q, _ = _q(FAST, SPREAD)
    np.testing.assert_allclose(q[0], _by_loops(planner, SPREAD), atol=1e-9)


def test_the_vectorised_lookahead_on_shared_values_is_its_equations():
    config = replace(FAST, mixture="lookahead_shared")
    planner = NestedPlanner(SWAP, SWAP.initial_cells(), config)
    q, _ = planner.mixture_q(2, 0, OWN, HYPOTHESES, SPREAD, 0, 0.0)
    q_shared, _ = NestedPlanner(SWAP, SWAP.initial_cells(), replace(config, mixture="shared")).mixture_q(
        2, 0, OWN, HYPOTHESES, SPREAD, 0, 0.0)
    values = _shared_leaf(planner)                     # V of the shared mixture: beyond the search its
    values[:planner.n_interior] = q_shared.max(1)      # leaves, inside the max of its Q
    np.testing.assert_allclose(q[0], _by_loops(planner, SPREAD, values), atol=1e-9)
    np.testing.assert_array_equal(q[1:], q_shared[1:])
    assert np.abs(q[0] - q_shared[0]).max() > 1e-3


def _shared_leaf(planner: NestedPlanner) -> np.ndarray:
    """The belief-weighted values beyond the search of the shared mixture under ``SPREAD``."""
    leaf = np.zeros(planner.graph.n_states)
    for hyp, b in zip(HYPOTHESES, SPREAD):
        if b > 0:
            reward = model_key(2, 0, OWN, hyp, planner.config.params)[1]
            leaf += b * planner.leaf_values(reward)
    return leaf


@pytest.mark.parametrize("mixture", ["lookahead", "lookahead_shared"])
def test_sure_of_one_type_the_exact_lookahead_is_that_types_q(mixture):
    """Nothing to find out: two Bellman steps on the exact Q_k give Q_k back."""
    sure = np.zeros(len(TINY_HYPOTHESES))
    sure[TINY_HYPOTHESES.index(AgentType(TO_SITE, S.CONFLICT))] = 1.0
    planner, q, _ = _q(replace(EXACT, mixture=mixture), sure, layout=TINY, own=TINY_OWN,
                       hypotheses=TINY_HYPOTHESES)
    expected = planner.q_values(2, 0, TINY_OWN, AgentType(TO_SITE, S.CONFLICT))[0]
    np.testing.assert_allclose(q[0], expected, atol=1e-6)


def test_the_exact_lookahead_knows_less_than_qmdp_and_changes_only_the_root():
    """QMDP acts as if the type were known from the next step on, the lookahead only after what it
    would observe: never above QMDP on the exact values; every other state keeps the QMDP row."""
    spread = np.full(len(TINY_HYPOTHESES), 1.0 / len(TINY_HYPOTHESES))
    _, q, q_qmdp = _q(EXACT, spread, inert=0.2, layout=TINY, own=TINY_OWN, hypotheses=TINY_HYPOTHESES)
    assert (q[0] <= q_qmdp[0] + 1e-9).all()
    assert np.abs(q[0] - q_qmdp[0]).max() > 1e-3
    np.testing.assert_array_equal(q[1:], q_qmdp[1:])


def test_a_search_too_shallow_for_two_steps_keeps_the_qmdp_row():
    _, q, q_qmdp = _q(replace(FAST, horizon=2), SPREAD)
    np.testing.assert_array_equal(q, q_qmdp)
