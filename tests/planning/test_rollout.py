"""Values beyond the search from a joint rollout (`PlannerConfig.leaf_rollout`): both robots at once."""

import numpy as np
import pytest

from socialmdp.planning.experimental.rollout import RolloutLeaf
from socialmdp.planning.leaves import LoneLeaf
from socialmdp.planning.nested import NestedPlanner, PlannerConfig
from socialmdp.rewards import LinearReward, RewardParams, action_costs, object_goals, physical_reward
from socialmdp.world import builtin_layout, default_layout
from socialmdp.world.grid import NOOP

GAMMA = RewardParams().gamma
ROLLOUT = PlannerConfig(leaf_rollout=30)


def own_reward(agent, goal):
    return LinearReward.physical(agent, goal) - LinearReward.cost(agent)


@pytest.mark.parametrize("world", ["small5", "default"])
def test_a_lone_robot_rolls_out_to_its_lone_value(world):
    """The other robot absent, the rollout follows the lone optimal policy: the same values everywhere
    (so `RolloutLeaf.rollout_values` takes the lone values directly where one robot has no plan)."""
    layout = builtin_layout(world) if world != "default" else default_layout()
    goal = object_goals(layout)[0]
    root = layout.initial_cells()
    lone = NestedPlanner(layout, root, PlannerConfig(horizon=3))
    rolled = NestedPlanner(layout, root, PlannerConfig(horizon=3, leaf_rollout=30), graph=lone.graph)
    reward = own_reward(0, goal)
    plan = (goal, None)
    assert isinstance(rolled.leaf, RolloutLeaf)
    value = rolled.leaf.term(plan, False, 0, goal) - rolled.leaf.term(plan, False, 0, None)
    assert np.allclose(value, lone.leaf_values(reward), atol=1e-8)
    assert np.array_equal(rolled.leaf.rollout_values(reward, goals=plan), lone.leaf_values(reward))


def test_a_tug_of_war_is_valued_as_the_standoff_it_is():
    """small5, the axe between the robots, each pushing it toward its own landmark: the pushes block each
    other at once, so the rollout rests and values red's reward as standing there for ever, far below
    its lone value (which has red deliver the axe)."""
    layout = builtin_layout("small5")
    to_site, to_tree = object_goals(layout)[:2]
    state = (11, 13, 12)                                   # yellow | axe | red, one row
    planner = NestedPlanner(layout, state, ROLLOUT)
    reward = own_reward(1, to_tree)
    rolled = planner.leaf.rollout_values(reward, goals=(to_site, to_tree))[0]
    here = physical_reward(layout, to_tree, 1, np.asarray([state]))[0]
    standoff = (here - action_costs()[NOOP]) / (1 - GAMMA)
    assert rolled == pytest.approx(standoff)
    lone = NestedPlanner(layout, state, PlannerConfig()).leaf_values(reward)[0]
    assert rolled < lone - 20


def test_an_inert_partner_stands_still_in_the_rollout():
    """Under "the other stays" the other robot no-ops through the rollout. Alone, its terms are its reward
    where it stands, received for ever (the lone reading); with yellow pushing the axe to the site, red's
    reward falls as the axe leaves the tree's side."""
    layout = builtin_layout("small5")
    to_site, to_tree = object_goals(layout)[:2]
    state = layout.initial_cells()
    planner = NestedPlanner(layout, state, ROLLOUT)
    reward = own_reward(1, to_tree)
    alone = planner.leaf.rollout_values(reward, still=1)[0]
    r_red = physical_reward(layout, to_tree, 1, np.asarray([state]))[0]
    assert alone == pytest.approx((r_red - action_costs()[NOOP]) / (1 - GAMMA))
    assert planner.leaf.rollout_values(reward, still=1, goals=(to_site, None))[0] < alone - 1


def test_the_exact_solver_ignores_the_rollout():
    """The rollout is an estimate beyond a search; the exact solver has no leaves, so it keeps the lone
    estimate (which starts its policy iteration)."""
    layout = builtin_layout("small5")
    planner = NestedPlanner(layout, layout.initial_cells(), PlannerConfig(solver="exact", leaf_rollout=30))
    assert isinstance(planner.leaf, LoneLeaf) and not isinstance(planner.leaf, RolloutLeaf)


def test_leaf_rollout_must_not_be_negative():
    with pytest.raises(ValueError, match="leaf_rollout"):
        PlannerConfig(leaf_rollout=-1)


def test_models_roll_out_from_their_level():
    """As first measured, from level 2: a level-1 model keeps the lone values and a level-2 model's tug of
    war changes its values. With ``rollout_from_level=1`` the level-1 model, whose partner is a level-0
    robot (a plain MDP, goal-directed), rolls out too, and a level-0 model, whose partner is uniformly
    random, never does."""
    from socialmdp.rewards import AgentType

    layout = builtin_layout("small5")
    to_site, to_tree = object_goals(layout)[:2]
    state = (11, 13, 12)
    yellow, red = AgentType(to_site), AgentType(to_tree)
    rolled = NestedPlanner(layout, state, ROLLOUT)
    lone = NestedPlanner(layout, state, PlannerConfig(), graph=rolled.graph)
    assert np.array_equal(rolled.q_values(1, 1, red, yellow), lone.q_values(1, 1, red, yellow))
    assert not np.allclose(rolled.q_values(2, 1, red, yellow), lone.q_values(2, 1, red, yellow), atol=1.0)
    from_one = NestedPlanner(layout, state, PlannerConfig(leaf_rollout=30, rollout_from_level=1),
                             graph=rolled.graph)
    assert not np.allclose(from_one.q_values(1, 1, red, yellow), lone.q_values(1, 1, red, yellow), atol=1.0)
    assert np.array_equal(from_one.q_values(0, 1, red, red), lone.q_values(0, 1, red, red))
    with pytest.raises(ValueError, match="rollout_from_level must be >= 1"):
        PlannerConfig(rollout_from_level=0)


def test_goals_contend_when_they_cannot_both_hold():
    from socialmdp.rewards import PhysicalGoal

    axe_tree = PhysicalGoal("tree", "axe")
    assert axe_tree.contends(PhysicalGoal("construction_site", "axe"))      # one object, two landmarks
    assert not axe_tree.contends(PhysicalGoal("tree", "log"))    # two objects beside one landmark: room
    site = PhysicalGoal.of_landmark("construction_site")
    assert site.contends(PhysicalGoal("tree", "log")) and not site.contends(PhysicalGoal.of_landmark("tree"))
    assert not axe_tree.contends(axe_tree)
    assert not axe_tree.contends(PhysicalGoal("construction_site", "log"))
    assert not axe_tree.contends(PhysicalGoal("tree"))                      # reaching a landmark


def test_rollout_contested_leaves_compatible_goals_to_the_lone_values():
    from socialmdp.rewards import AgentType

    layout = builtin_layout("small5")
    to_site, to_tree = object_goals(layout)[:2]
    state = (11, 13, 12)
    contested = NestedPlanner(layout, state, PlannerConfig(leaf_rollout=30, rollout_contested=True))
    lone = NestedPlanner(layout, state, PlannerConfig(), graph=contested.graph)
    same = (AgentType(to_tree), AgentType(to_tree))
    opposed = (AgentType(to_tree), AgentType(to_site))
    assert np.array_equal(contested.q_values(2, 1, *same), lone.q_values(2, 1, *same))
    assert not np.allclose(contested.q_values(2, 1, *opposed), lone.q_values(2, 1, *opposed), atol=1.0)
