"""Arbitrary nesting depth: levels 0..3 on one shared graph, each level reusing the one below."""

import numpy as np
import pytest

from socialmdp.planning.agent import hypothesis_space
from socialmdp.planning.nested import NestedPlanner, PlannerConfig, model_key
from socialmdp.rewards import AgentType, RewardParams, SocialGoal, object_goals
from tests.planning.worlds import SWAP


@pytest.mark.parametrize("level", [1, 2, 3])
def test_each_level_solves_more_and_predicts_distributions(level):
    goals = object_goals(SWAP)
    own = AgentType(goals[0], SocialGoal.COOPERATION)
    hyps = hypothesis_space(goals)
    planner = NestedPlanner(SWAP, SWAP.initial_cells(), PlannerConfig(horizon=3, prune_below=0.0))
    Q, predicted = planner.mixture_q(level, 0, own, hyps, np.full(len(hyps), 1 / len(hyps)))
    assert Q.shape == (planner.graph.n_interior, 5) and np.isfinite(Q).all()    # leaves have no Q
    assert 0 < planner.graph.n_interior < planner.graph.n_states
    np.testing.assert_allclose(predicted.sum(axis=1), 1.0)
    # level l needs the other's level l-1 policy for each hypothesis, which needs level l-2 ...
    lower = NestedPlanner(SWAP, SWAP.initial_cells(), PlannerConfig(horizon=3, prune_below=0.0))
    if level > 1:
        lower.mixture_q(level - 1, 0, own, hyps, np.full(len(hyps), 1 / len(hyps)))
        assert planner.n_solves > lower.n_solves


def test_level3_distinguishes_what_level1_cannot():
    """At level 1 the other's social goal changes nothing; at level 3 it changes the prediction."""
    goals = object_goals(SWAP)
    own = AgentType(goals[0], SocialGoal.NONE)
    planner = NestedPlanner(SWAP, SWAP.initial_cells(), PlannerConfig(horizon=3))
    coop, conflict = AgentType(goals[1], SocialGoal.COOPERATION), AgentType(goals[1], SocialGoal.CONFLICT)
    np.testing.assert_allclose(planner.other_policy(1, 0, own, coop),
                               planner.other_policy(1, 0, own, conflict))
    assert not np.allclose(planner.other_policy(3, 0, own, coop), planner.other_policy(3, 0, own, conflict))


def test_model_keys_name_coinciding_mdps_alike_and_are_cached():
    goals = object_goals(SWAP)
    own = AgentType(goals[0], SocialGoal.NONE)
    coop, conflict = AgentType(goals[1], SocialGoal.COOPERATION), AgentType(goals[1], SocialGoal.CONFLICT)
    params = RewardParams()
    # a level-0 robot's social goal changes nothing (Table I), so the two level-0 models coincide
    assert model_key(0, 1, coop, own, params) == model_key(0, 1, conflict, own, params)
    assert model_key(0, 1, coop, own, params) is model_key(0, 1, coop, own, params)
    assert model_key(2, 1, coop, own, params) != model_key(2, 1, conflict, own, params)
    assert model_key(1, 0, own, coop, params)[2] == model_key(0, 1, coop, own, params)
