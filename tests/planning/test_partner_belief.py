"""The tracked partner model (`PlannerConfig.partner_belief = "tracked"`): a level-3 robot models the other
as the level-2 robot it would be, holding the belief that robot holds."""

import numpy as np
import pytest

from socialmdp.env.grid_world import run_discrete
from socialmdp.planning.agent import SocialAgent
from socialmdp.planning.nested import NestedPlanner, PlannerConfig
from socialmdp.rewards import AgentType, SocialGoal
from socialmdp.scenarios import Scenario
from tests.planning.worlds import RED_SWAP, SWAP, YELLOW_SWAP

S = SocialGoal
TRACKED = PlannerConfig(horizon=4, partner_belief="tracked")
GOALS = (YELLOW_SWAP, RED_SWAP)
SOCIALS = (S.NONE, S.COOPERATION, S.EXCHANGE)


def _pair(config, red_level=3):
    yellow = SocialAgent(0, AgentType(YELLOW_SWAP, S.EXCHANGE), 2, GOALS, config, socials=SOCIALS,
                         partner_space=(GOALS, SOCIALS))
    red = SocialAgent(1, AgentType(RED_SWAP, S.EXCHANGE), red_level, GOALS, config, socials=SOCIALS,
                      partner_space=(GOALS, SOCIALS))
    return yellow, red


def test_the_shadow_of_the_true_type_holds_the_real_partners_belief_at_every_step():
    yellow, red = _pair(TRACKED)
    truth = red.belief.hypotheses.index(yellow.agent_type)
    seen = []

    def check(record) -> None:
        shadow = red.shadows[truth]
        assert shadow is not None and shadow.level == 2 and shadow.shadows is None
        np.testing.assert_allclose(shadow.belief.probs, yellow.belief.probs, atol=1e-12)
        assert shadow.belief.inert == pytest.approx(yellow.belief.inert)
        seen.append(record.t)

    scenario = Scenario(0, SWAP.name, SWAP, yellow.agent_type, red.agent_type, (2, 3), 5)
    run_discrete(scenario, TRACKED, agents=(yellow, red), on_step=check)
    assert seen == [0, 1, 2, 3, 4]
    # the beliefs did move (otherwise the check above says nothing)
    assert np.abs(yellow.belief.probs - 1 / len(yellow.belief.probs)).max() > 0.05


def test_the_tracked_model_predicts_what_the_real_partner_would_do():
    """At the root, red's prediction of yellow under yellow's true type is Softmax(tau Q) of the real
    level-2 yellow's Q; the point model (a yellow sure of red's type) predicts something else."""
    for config in (TRACKED, PlannerConfig(horizon=4)):
        yellow, red = _pair(config)
        planner = NestedPlanner(SWAP, SWAP.initial_cells(), config)
        truth = red.belief.hypotheses.index(yellow.agent_type)
        _, predicted = red.evaluate(planner)
        q = yellow.consider(planner)
        real = np.exp(config.tau * (q - q.max()))
        real /= real.sum()
        if config.partner_belief == "tracked":
            np.testing.assert_allclose(predicted[truth], real, atol=1e-9)
        else:
            assert np.abs(predicted[truth] - real).max() > 0.05


def test_below_level_3_tracked_and_point_plan_alike():
    planner = NestedPlanner(SWAP, SWAP.initial_cells(), TRACKED)
    yellow, _ = _pair(TRACKED)
    point, _ = _pair(PlannerConfig(horizon=4))
    assert yellow.shadows is None
    np.testing.assert_allclose(yellow.evaluate(planner)[0], point.evaluate(planner)[0])


def test_a_pruned_hypothesis_drops_its_shadow():
    yellow, red = _pair(TRACKED)
    planner = NestedPlanner(SWAP, SWAP.initial_cells(), TRACKED)
    red.belief.probs = np.full(len(red.belief.probs), 1e-6)
    red.belief.probs[0] = 1 - 1e-6 * (len(red.belief.probs) - 1)
    red.act(planner)
    red.observe(0)
    assert red.shadows[0] is not None
    assert all(s is None for s in red.shadows[1:])


def test_partner_belief_is_checked():
    with pytest.raises(ValueError, match="partner_belief.*'mind'"):
        PlannerConfig(partner_belief="mind")
