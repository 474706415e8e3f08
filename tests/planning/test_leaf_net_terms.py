"""`PlannerConfig.leaf_net_terms`: beyond the search, the two robots' opposite terms of one goal whose r is
the same for both are one net term, so a reward with no net interest in the goal sees no race in it."""

import numpy as np

from socialmdp.goals import PhysicalGoal
from socialmdp.planning.nested import NestedPlanner, PlannerConfig
from socialmdp.rewards import LinearReward
from socialmdp.world import parse_layout

WORLD = parse_layout("""
T.....C
.......
..B.AL.
Y.....R
""", name="race")
TREE = PhysicalGoal.of_landmark("tree")


def leaf(net: bool, reward: LinearReward) -> np.ndarray:
    planner = NestedPlanner(WORLD, WORLD.initial_cells(), PlannerConfig(leaf_net_terms=net))
    return planner.leaf_values(reward)


def test_a_competitor_sure_of_a_shared_goal_values_only_its_costs_beyond_the_search():
    params = PlannerConfig().params
    competes = LinearReward.goal(0, TREE, params) - LinearReward.goal(1, TREE, params) - LinearReward.cost(0)
    costs_only = -LinearReward.cost(0)
    netted, race = leaf(True, competes), leaf(False, competes)
    assert np.array_equal(netted, leaf(True, costs_only))
    # the lone pursuits, one per robot, turn the same reward into a race: yellow nearer the bucket gains
    assert not np.allclose(race, netted)


def test_terms_of_one_sign_and_of_two_goals_are_valued_as_before():
    params = PlannerConfig().params
    site = PhysicalGoal.of_landmark("construction_site")
    for reward in (LinearReward.goal(0, TREE, params) + LinearReward.goal(1, TREE, params),
                   LinearReward.goal(0, TREE, params) - LinearReward.goal(1, site, params)):
        assert np.array_equal(leaf(True, reward), leaf(False, reward))
