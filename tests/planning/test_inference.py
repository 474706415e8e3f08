"""Belief updates (Eq. 5-6): watching a cooperator lifts cooperation and finds its goal."""

from dataclasses import replace

import numpy as np
import pytest

from socialmdp.planning.agent import Belief, hypothesis_space
from socialmdp.rewards import AgentType, PhysicalGoal, RewardParams, SocialGoal
from tests.planning.worlds import AXE_TO_TREE, CONFIG, HELP, STAY_AT_SITE, run

S = SocialGoal
HYPOTHESES = [STAY_AT_SITE, PhysicalGoal("tree", None), AXE_TO_TREE, PhysicalGoal("construction_site", "axe")]


def test_watching_a_level1_cooperator():
    # Agent-centric d: with the object's own way (the default) a neutral yellow whose goal were the axe at
    # the tree would push it there just as the cooperator does, and three steps could not tell them apart.
    agent_d = replace(CONFIG, params=RewardParams(distance="agent"))
    traj, agents = run(HELP, AgentType(STAY_AT_SITE, S.COOPERATION), AgentType(AXE_TO_TREE), (1, 2), 3,
                       yellow_hyp=[AXE_TO_TREE], red_hyp=HYPOTHESES, config=agent_d)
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


def test_retemper_is_the_softmax_at_another_temperature():
    from socialmdp.planning.agent import retemper

    q = np.array([[1.0, 0.0, -2.0, 0.5, 0.5], [0.0, 0.0, 0.0, 0.0, 0.0]])
    soft = lambda t: np.exp(t * q) / np.exp(t * q).sum(axis=1, keepdims=True)  # noqa: E731
    np.testing.assert_allclose(retemper(soft(2.0), 0.25), soft(0.5))
    np.testing.assert_allclose(retemper(soft(2.0), 0.25)[1], 0.2)             # a uniform row stays uniform
    assert np.isnan(retemper(np.full((1, 5), np.nan), 0.25)).all()


def test_the_belief_temperature_scores_moves_softer_and_leaves_the_inert_filter_alone():
    from dataclasses import replace

    from socialmdp.planning.agent import SocialAgent, retemper
    from socialmdp.planning.nested import PlannerConfig

    config = PlannerConfig()
    agents = {bt: SocialAgent(0, AgentType(AXE_TO_TREE), 1, (AXE_TO_TREE, STAY_AT_SITE),
                              config=replace(config, belief_tau=bt)) for bt in (None, 2.0, 0.5)}
    n = len(agents[None].belief.hypotheses)
    rng = np.random.default_rng(0)
    predicted = rng.dirichlet(np.ones(5), size=n)
    for agent in agents.values():
        agent._predicted = predicted
        agent.observe(0)                                  # a no-op: the inert filter updates too
    np.testing.assert_allclose(agents[2.0].belief.probs, agents[None].belief.probs)
    floor = agents[0.5].lapse / 5
    like = (1 - agents[0.5].lapse) * retemper(predicted, 0.25)[:, 0] + floor
    np.testing.assert_allclose(agents[0.5].belief.probs, like / like.sum())
    assert not np.allclose(agents[0.5].belief.probs, agents[None].belief.probs)
    assert agents[0.5].belief.inert == pytest.approx(agents[None].belief.inert)
    with pytest.raises(ValueError, match="belief_tau"):
        PlannerConfig(belief_tau=0.0)


def test_the_factorised_belief_is_eq5_times_eq6():
    """`FactorisedBelief` (`belief_form="factorised"`): after two updates its weights are the physical goal's
    marginal of the joint posterior (Eq. 6) times the social distribution Eq. 5 gives (each step's
    likelihood summed over the goals, unweighted), and they differ from the joint posterior's."""
    from socialmdp.planning.agent import BELIEF_FORMS, FactorisedBelief

    goals, socials = (AXE_TO_TREE, STAY_AT_SITE), tuple(S)
    hyps = hypothesis_space(goals, socials)
    b = BELIEF_FORMS["factorised"].uniform(hyps)
    assert isinstance(b, FactorisedBelief)
    np.testing.assert_allclose(b.probs, 1 / len(hyps))
    rng = np.random.default_rng(3)
    likes = [rng.uniform(0.05, 1.0, len(hyps)) for _ in range(2)]
    for like in likes:
        b.update(like)
    grid = [lk.reshape(len(goals), len(socials)) for lk in likes]             # goal major, as the hypotheses
    joint = grid[0] * grid[1]
    p_goal = joint.sum(axis=1) / joint.sum()                                    # Eq. 6
    p_social = grid[0].sum(axis=0) * grid[1].sum(axis=0)                        # Eq. 5, twice
    p_social /= p_social.sum()
    np.testing.assert_allclose(b.probs, np.outer(p_goal, p_social).ravel())
    np.testing.assert_allclose(b.goal_marginal()[AXE_TO_TREE.label], p_goal[0])
    assert not np.allclose(b.probs, (joint / joint.sum()).ravel())
    with pytest.raises(ValueError, match="no probability mass"):
        b.update(np.zeros(len(hyps)))
