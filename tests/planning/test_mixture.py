"""How the acting robot mixes its hypotheses (`PlannerConfig.mixture`): one value function for the
belief (the paper's Eq. 4, "shared") or one per type, mixed at the state ("qmdp")."""

from dataclasses import replace

import numpy as np
import pytest

from socialmdp.planning.agent import hypothesis_space
from socialmdp.planning.nested import NestedPlanner, PlannerConfig
from socialmdp.rewards import AgentType, SocialGoal
from tests.planning.worlds import RED_SWAP, SWAP, YELLOW_SWAP

S = SocialGoal
SHARED = PlannerConfig(horizon=4)
QMDP = replace(SHARED, mixture="qmdp")
GOALS = (YELLOW_SWAP, RED_SWAP)
OWN = AgentType(YELLOW_SWAP, S.EXCHANGE)
HYPOTHESES = hypothesis_space(GOALS, (S.NONE, S.COOPERATION, S.CONFLICT, S.EXCHANGE))


def _q(config, belief, inert=0.0, level=2):
    planner = NestedPlanner(SWAP, SWAP.initial_cells(), config)
    q, predicted = planner.mixture_q(level, 0, OWN, HYPOTHESES, belief, 0, inert)
    return planner, q, predicted


def test_sure_of_one_type_both_mixtures_are_that_types_q():
    belief = np.zeros(len(HYPOTHESES))
    belief[HYPOTHESES.index(AgentType(RED_SWAP, S.CONFLICT))] = 1.0
    _, q_shared, _ = _q(SHARED, belief)
    planner, q_qmdp, _ = _q(QMDP, belief)
    np.testing.assert_allclose(q_qmdp, q_shared, atol=1e-9)
    sure = planner.q_values(2, 0, OWN, AgentType(RED_SWAP, S.CONFLICT))
    np.testing.assert_allclose(q_qmdp, sure, atol=1e-9)


def test_qmdp_is_the_belief_weighted_sum_of_the_types_q_and_differs_from_one_shared_value():
    belief = np.zeros(len(HYPOTHESES))
    types = (AgentType(RED_SWAP, S.COOPERATION), AgentType(RED_SWAP, S.CONFLICT))
    for t, b in zip(types, (0.5, 0.5)):
        belief[HYPOTHESES.index(t)] = b
    planner, q_qmdp, predicted_qmdp = _q(QMDP, belief)
    expected = sum(0.5 * planner.q_values(2, 0, OWN, t) for t in types)
    np.testing.assert_allclose(q_qmdp, expected, atol=1e-9)
    _, q_shared, predicted_shared = _q(SHARED, belief)
    # the other's predicted moves (the belief update's input) do not depend on the mixture
    np.testing.assert_array_equal(np.isnan(predicted_qmdp), np.isnan(predicted_shared))
    np.testing.assert_allclose(np.nan_to_num(predicted_qmdp), np.nan_to_num(predicted_shared), atol=1e-12)
    # a helper and a hinderer redrawn each step are not the average of the two solved apart
    assert np.abs(q_qmdp - q_shared).max() > 1e-3


def test_qmdp_gives_the_inert_hypothesis_its_weight():
    belief = np.full(len(HYPOTHESES), 1.0 / len(HYPOTHESES))
    planner, q0, _ = _q(QMDP, belief, inert=0.0)
    _, q1, _ = _q(QMDP, belief, inert=1.0)
    _, qw, _ = _q(QMDP, belief, inert=0.3)
    np.testing.assert_allclose(qw, 0.7 * q0 + 0.3 * q1, atol=1e-9)
    assert np.abs(q1 - q0).max() > 1e-3


def test_an_unknown_mixture_is_refused_by_name():
    with pytest.raises(ValueError, match="mixture must be one of .*'average'"):
        PlannerConfig(mixture="average")
