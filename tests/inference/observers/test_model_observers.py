"""The model-based observers: normalised posteriors, cooperation recognised, Table I's level-1 blind spots."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from socialmdp.inference import SOCIALS, InverseObserver, Posterior, SocialMDPObserver
from socialmdp.inference.observers.hypotheses import PlannerCache
from socialmdp.rewards import RewardParams
from socialmdp.rewards import SocialGoal as S

from ..conftest import FAST, HELP_START


def idx(goal: S) -> int:
    return SOCIALS.index(goal)


@pytest.mark.parametrize("name", ["social_mdp", "inverse_planning"])
def test_posteriors_start_uniform_and_sum_to_one(help_posteriors, help_episode, name):
    p = help_posteriors[name]
    assert p.social.shape == (help_episode.n_steps + 1, 2, 6)
    assert p.goal.shape == (help_episode.n_steps + 1, 2, 4)       # 2 objects x 2 landmarks
    np.testing.assert_allclose(p.social[0], 1 / 6)
    np.testing.assert_allclose(p.goal[0], 1 / 4)
    np.testing.assert_allclose(p.social.sum(axis=2), 1.0, atol=1e-9)
    np.testing.assert_allclose(p.goal.sum(axis=2), 1.0, atol=1e-9)
    assert not np.allclose(p.social[-1], 1 / 6), "the posterior never moved"


def test_posterior_rejects_rows_that_do_not_sum_to_one():
    social = np.full((2, 2, 6), 1 / 6)
    social[1, 1, 0] += 0.1
    with pytest.raises(ValueError, match=r"social\[1, red\]"):
        Posterior("x", social, np.full((2, 2, 3), 1 / 3), ("a", "b", "c"))


def test_social_mdp_ranks_cooperation_first_within_a_few_steps(help_posteriors, help_episode):
    p = help_posteriors["social_mdp"].social[:, 0]                       # yellow
    tops = p.argmax(axis=1)
    assert tops[-1] == idx(S.COOPERATION), np.round(p[-1], 2)
    # a few steps after yellow turns to the log, and from then on
    assert all(tops[t] == idx(S.COOPERATION) for t in range(HELP_START + 3, help_episode.n_steps + 1)), tops
    # and while yellow was only delivering its own axe, cooperation was not the reading
    assert tops[HELP_START - 1] != idx(S.COOPERATION)


def test_on_the_default_reward_both_observers_read_cooperation_once_yellow_reaches_the_log(help_episode):
    """The episodes here were drawn for the agent-centric d (``FAST``); on today's default (the object's own
    way, one d per goal) a walk earns nothing until the push, so the reading comes later: from the step
    yellow stands beside the log, ready to push it, not from its turn toward it."""
    from socialmdp.inference import observe_all

    cache = PlannerCache(replace(FAST, params=RewardParams()))
    posteriors = observe_all([SocialMDPObserver(cache=cache, action_tau=None),
                              InverseObserver(cache=cache, action_tau=None)], help_episode)
    for name, p in posteriors.items():
        tops = p.social[:, 0].argmax(axis=1)                            # yellow
        assert all(tops[t] == idx(S.COOPERATION) for t in range(HELP_START + 4, help_episode.n_steps + 1)), \
            (name, tops)
        assert tops[HELP_START + 2] != idx(S.COOPERATION), (name, tops)   # walking to the log says nothing


def test_social_mdp_infers_both_physical_goals(help_posteriors, help_episode):
    p = help_posteriors["social_mdp"]
    truth_y, truth_r = (t.goal for t in help_episode.truth)
    assert p.goals[int(p.goal[-1, 1].argmax())] == truth_r
    # yellow's own goal is plain once it has delivered the axe, before it turns to help (a helper
    # pushing the log onto the tree then also looks like a robot that wants the log there)
    assert p.goals[int(p.goal[HELP_START - 1, 0].argmax())] == truth_y


def test_inverse_planning_ties_exactly_where_table_one_level_one_coincides(help_posteriors):
    """Level 1: competition = conflict = -r(g_j) at every step, both robots; exchange's weak copy
    n r(g_j) is a reward of its own (with Table I's N/A it would tie with neutral: tested below)."""
    p = help_posteriors["inverse_planning"].social
    np.testing.assert_array_equal(p[:, :, idx(S.COMPETITION)], p[:, :, idx(S.CONFLICT)])
    assert np.abs(p[:, :, idx(S.EXCHANGE)] - p[:, :, idx(S.NONE)]).max() > 0.0
    # ... and cooperation and coercion are their own rewards: they move apart from exchange
    assert np.abs(p[:, :, idx(S.COOPERATION)] - p[:, :, idx(S.EXCHANGE)]).max() > 0.05
    assert np.abs(p[:, :, idx(S.COERCION)] - p[:, :, idx(S.NONE)]).max() > 0.05


def test_social_mdp_at_level_two_separates_what_level_one_cannot(help_posteriors):
    p = help_posteriors["social_mdp"].social
    assert np.abs(p[:, :, idx(S.EXCHANGE)] - p[:, :, idx(S.NONE)]).max() > 0.02
    assert np.abs(p[:, :, idx(S.COMPETITION)] - p[:, :, idx(S.CONFLICT)]).max() > 0.02


def test_social_mdp_at_level_one_is_blind_like_inverse_planning(help_episode):
    """Modelling both robots at level 1 brings back exactly the level-1 ties (exchange = neutral only
    under Table I's N/A reading)."""
    p = SocialMDPObserver(levels=(1, 1), config=FAST, action_tau=None).observe(help_episode).social
    np.testing.assert_array_equal(p[:, :, idx(S.COMPETITION)], p[:, :, idx(S.CONFLICT)])
    na = replace(FAST, params=RewardParams(level1_exchange="abort"))
    p = SocialMDPObserver(levels=(1, 1), config=na, action_tau=None).observe(help_episode).social
    np.testing.assert_array_equal(p[:, :, idx(S.EXCHANGE)], p[:, :, idx(S.NONE)])


def test_shared_planner_cache_builds_one_planner_per_state(help_episode):
    cache = PlannerCache(FAST)
    from socialmdp.inference import observe_all

    observe_all([SocialMDPObserver(cache=cache), InverseObserver(cache=cache)], help_episode)
    assert cache.n_built == help_episode.n_steps


def test_observer_rejects_a_cache_with_other_settings():
    with pytest.raises(ValueError, match="PlannerConfig"):
        InverseObserver(config=FAST, cache=PlannerCache(FAST.__class__(horizon=2)))


def test_action_tau_sharpens_the_likelihood(help_episode):
    """A larger action temperature moves each robot's posterior further from uniform (it is used, and in
    Q's sign)."""
    flat = InverseObserver(config=FAST, action_tau=0.5).observe(help_episode).goal
    sharp = InverseObserver(config=FAST, action_tau=5.0).observe(help_episode).goal
    assert (sharp[-1].max(axis=1) > flat[-1].max(axis=1)).all()
    with pytest.raises(ValueError, match="action_tau"):
        InverseObserver(config=FAST, action_tau=0.0)
