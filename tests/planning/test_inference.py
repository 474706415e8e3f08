"""Belief updates (Eq. 5-6): watching a cooperator lifts cooperation and finds its goal."""

import numpy as np
import pytest

from socialmdp.planning.agent import Belief, hypothesis_space
from socialmdp.rewards import AgentType, PhysicalGoal, SocialGoal
from tests.planning.worlds import AXE_TO_TREE, HELP, STAY_AT_SITE, run

S = SocialGoal
HYPOTHESES = [STAY_AT_SITE, PhysicalGoal("tree", None), AXE_TO_TREE, PhysicalGoal("construction_site", "axe")]


def test_watching_a_level1_cooperator():
    traj, agents = run(HELP, AgentType(STAY_AT_SITE, S.COOPERATION), AgentType(AXE_TO_TREE), (1, 2), 3,
                       yellow_hyp=[AXE_TO_TREE], red_hyp=HYPOTHESES)
    red = agents[1].belief
    social, goal = red.social_marginal(), red.goal_marginal()
    assert social["cooperation"] > 1 / 6
    assert max(social, key=social.get) == "cooperation"
    assert max(goal, key=goal.get) == STAY_AT_SITE.label
    # the record of every step holds a distribution
    for rec in traj.steps:
        assert sum(rec.beliefs["red"]["joint"]) == pytest.approx(1.0)
        assert rec.beliefs["yellow"] is not None


def test_belief_starts_uniform_and_follows_bayes():
    hyps = hypothesis_space((AXE_TO_TREE, STAY_AT_SITE))
    b = Belief.uniform(hyps)
    np.testing.assert_allclose(b.probs, 1 / len(hyps))
    like = np.linspace(0.1, 1.0, len(hyps))
    b.update(like)
    np.testing.assert_allclose(b.probs, like / like.sum())
    with pytest.raises(ValueError, match="no probability mass"):
        b.update(np.zeros(len(hyps)))


def test_level0_keeps_no_belief_and_observe_needs_a_prediction():
    from socialmdp.planning.agent import SocialAgent

    a = SocialAgent(0, AgentType(AXE_TO_TREE), 0, (AXE_TO_TREE,))
    assert a.belief is None
    a.observe(3)                                  # level 0: nothing to update
    b = SocialAgent(0, AgentType(AXE_TO_TREE), 1, (AXE_TO_TREE,))
    with pytest.raises(RuntimeError, match="before act"):
        b.observe(1)
