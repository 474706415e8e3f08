"""Rewards: the physical reward, and every row of Table I at level 1 and at level > 1, as numbers."""

import numpy as np
import pytest

from socialmdp.rewards import (
    AgentType,
    LinearReward,
    PhysicalGoal,
    RewardParams,
    SocialGoal,
    level_reward,
    physical_reward,
    social_term,
)
from socialmdp.world import parse_layout

S = SocialGoal
G_I = PhysicalGoal("tree", "axe")              # i's goal (agent 0)
G_J = PhysicalGoal("construction_site", "log")  # j's hypothesised goal (agent 1)
# A constructed case: numeric values of the basis terms.
R_I, R_J, C_I, C_J = 0.7, 0.3, 1.0, 0.1
N = RewardParams().exchange_n


def value(lr: LinearReward, r_j: float = R_J) -> float:
    """Evaluate a linear reward with r(g_i; i)=R_I, r(g~_j; j)=r_j, c(a_i)=C_I, c(a_j)=C_J."""
    total = 0.0
    for k, _goal, w in lr.goal_terms:
        total += w * (R_I if k == 0 else r_j)
    return total + lr.cost_weights[0] * C_I + lr.cost_weights[1] * C_J


def xi(level, own_social, other_social, same_goal=False):
    own = AgentType(G_I, own_social)
    other = AgentType(G_I if same_goal else G_J, other_social)
    r_j = R_I if same_goal else R_J
    return value(social_term(level, 0, own, other), r_j=r_j)


# j's level-1 reward R~_j^1 = r(g_j) + xi_j^1 - c(a_j), with j's estimate of i = i's true goal.
# A level-1 exchanger holds a weak copy n r(g) of the other's goal (the default reading; see below).
RJ1 = {S.NONE: R_J - C_J, S.COOPERATION: R_J + R_I - C_J, S.CONFLICT: R_J - R_I - C_J,
       S.COMPETITION: R_J - R_I - C_J, S.COERCION: 2 * R_J - C_J, S.EXCHANGE: R_J + N * R_I - C_J}

LEVEL1 = {S.NONE: 0.0, S.COOPERATION: R_J, S.CONFLICT: -R_J, S.COMPETITION: -R_J,
          S.COERCION: R_I, S.EXCHANGE: N * R_J}


@pytest.mark.parametrize("own", list(S))
@pytest.mark.parametrize("other", list(S))
def test_level1_column(own, other):
    """Level 1 depends on g~_j only: the other's social goal makes no difference."""
    assert xi(1, own, other) == pytest.approx(LEVEL1[own])


def level2_expected(own, other, same_goal=False):
    rj = RJ1[other] if not same_goal else None
    if own is S.NONE:
        return 0.0
    if own is S.COOPERATION:
        return rj
    if own is S.CONFLICT:
        return -rj
    if own is S.COMPETITION:
        return {S.COOPERATION: rj, S.CONFLICT: -rj, S.COMPETITION: -rj, S.COERCION: -rj,
                S.EXCHANGE: rj, S.NONE: 0.0}[other]                       # gap 1: xi = 0 (default)
    if own is S.COERCION:
        return {S.COOPERATION: rj + R_I, S.CONFLICT: -rj + R_I, S.COMPETITION: -rj + R_I,
                S.COERCION: -rj + R_I, S.EXCHANGE: rj + R_I, S.NONE: 0.0}[other]
    return N * R_J + rj if other is S.EXCHANGE else 0.0       # exchange; N/A otherwise


@pytest.mark.parametrize("own", list(S))
@pytest.mark.parametrize("other", list(S))
def test_level2_column_different_goals(own, other):
    assert xi(2, own, other) == pytest.approx(level2_expected(own, other))


def test_level2_conditional_rows_with_the_same_goal():
    """Competition vs coercion and coercion vs competition switch sign when g_i = g~_j."""
    rj_coercion_same = 2 * R_I - C_J           # j coerces with i's goal: r(g_j) + r(g_j) - c_j
    rj_competition_same = R_I - R_I - C_J      # j competes for i's goal
    assert xi(2, S.COMPETITION, S.COERCION, same_goal=True) == pytest.approx(rj_coercion_same)
    assert xi(2, S.COMPETITION, S.COERCION) == pytest.approx(-RJ1[S.COERCION])
    assert xi(2, S.COERCION, S.COMPETITION, same_goal=True) == pytest.approx(rj_competition_same)
    assert xi(2, S.COERCION, S.COMPETITION) == pytest.approx(-RJ1[S.COMPETITION] + R_I)


def test_gap_one_is_nothing_by_default_and_the_level1_entry_under_its_first_reading():
    """Gap 1 (a partner with no social goal at level > 1): the default substitutes nothing; the first
    reading, ``no_social_goal="level1"``, the level-1 entry. Only the rows with no level > 1 entry differ."""
    first = RewardParams(no_social_goal="level1")
    level1_entry = {S.COMPETITION: -R_J, S.COERCION: R_I}
    for own in (S.COMPETITION, S.COERCION):
        assert social_term(2, 0, AgentType(G_I, own), AgentType(G_J)) == LinearReward()
        assert value(social_term(2, 0, AgentType(G_I, own), AgentType(G_J), first)) == \
            pytest.approx(level1_entry[own])
        for other in (S.COOPERATION, S.CONFLICT, S.COERCION):              # entries the table gives
            assert value(social_term(2, 0, AgentType(G_I, own), AgentType(G_J, other), first)) == \
                pytest.approx(level2_expected(own, other))
    assert value(social_term(1, 0, AgentType(G_I, S.COMPETITION), AgentType(G_J))) == \
        pytest.approx(-R_J)                                                # level 1 has no gap
    with pytest.raises(ValueError, match="no_social_goal"):
        RewardParams(no_social_goal="zero")


def test_competition_shared_goal_competes_only_for_the_same_goal():
    params = RewardParams(competition="shared-goal")
    own = AgentType(G_I, S.COMPETITION)
    for level in (1, 2):
        for other in S:
            assert social_term(level, 0, own, AgentType(G_J, other), params) == LinearReward()
    same = value(social_term(2, 0, own, AgentType(G_I, S.CONFLICT), params), r_j=R_I)
    assert same == pytest.approx(xi(2, S.COMPETITION, S.CONFLICT, same_goal=True)) != 0.0
    assert social_term(1, 0, AgentType(G_I, S.CONFLICT), AgentType(G_J), params) != LinearReward()
    with pytest.raises(ValueError, match="competition"):
        RewardParams(competition="always")


def test_level3_substitutes_the_whole_level2_reward():
    """At level 3, cooperation adds R~_j^2, which itself holds j's level-2 social term about i."""
    own, other = AgentType(G_I, S.COOPERATION), AgentType(G_J, S.CONFLICT)
    # R~_j^2 = r(g_j) + xi_j^2(conflict toward a cooperating i) - c(a_j)
    #        = r(g_j) - R~_i^1 - c(a_j),  R~_i^1 = r(g_i) + r(g_j) - c(a_i)
    expected = R_J - (R_I + R_J - C_I) - C_J
    assert value(social_term(3, 0, own, other)) == pytest.approx(expected)


def test_level1_exchange_abort_is_the_papers_na():
    """Table I's N/A at level 1: an exchanger that cannot see social goals has xi = 0."""
    params = RewardParams(level1_exchange="abort")
    own, other = AgentType(G_I, S.EXCHANGE), AgentType(G_J, S.EXCHANGE)
    assert social_term(1, 0, own, other, params) == LinearReward()
    with pytest.raises(ValueError, match="level1_exchange"):
        RewardParams(level1_exchange="sometimes")


def test_delta_none_is_the_layouts_height_plus_width():
    layout = parse_layout(".T...\n.....\nY.A.R\n.....\n", name="d")
    assert RewardParams(delta=None).delta_for(layout) == 9.0 and RewardParams().delta_for(layout) == 5.0
    cells = np.array([layout.initial_cells()])
    goal = PhysicalGoal("tree", "axe")
    d = 2                           # the axe's way to a cell beside the tree (the default, object-centric d)
    assert physical_reward(layout, goal, 0, cells, RewardParams(delta=None))[0] == \
        pytest.approx(1.25 * (1 - d / 9))
    assert physical_reward(layout, goal, 0, cells, RewardParams(delta=2))[0] == 0.0
    with pytest.raises(ValueError, match="delta must be positive"):
        RewardParams(delta=0)


def test_exchange_text_reading_is_a_small_copy():
    params = RewardParams(exchange_reading="text")
    own, other = AgentType(G_I, S.EXCHANGE), AgentType(G_J, S.EXCHANGE)
    assert value(social_term(2, 0, own, other, params)) == pytest.approx(N * R_J)
    assert value(social_term(2, 0, own, AgentType(G_J, S.COOPERATION), params)) == 0.0


def test_level_reward_adds_own_goal_and_cost():
    own = AgentType(G_I, S.COOPERATION)
    lr = level_reward(1, 0, own, AgentType(G_J))
    assert value(lr) == pytest.approx(R_I + R_J - C_I)
    assert value(level_reward(0, 0, own, AgentType(G_J))) == pytest.approx(R_I - C_I)


def test_social_weight_scales_the_social_term_and_every_nested_estimate():
    """R_i^l = r(g_i) + k xi - c(a_i), with j's estimated reward inside xi built with the same k."""
    params = RewardParams(social_weight=2.0)
    own, other = AgentType(G_I, S.COOPERATION), AgentType(G_J, S.COOPERATION)
    assert value(level_reward(1, 0, own, other, params)) == pytest.approx(R_I + 2 * R_J - C_I)
    rj1 = R_J + 2 * R_I - C_J                          # j, a level-1 cooperator, under the same k
    assert value(level_reward(2, 0, own, other, params)) == pytest.approx(R_I + 2 * rj1 - C_I)
    for level in (0, 1, 2, 3):                         # k = 1 is Table I as written
        assert level_reward(level, 0, own, other, RewardParams(social_weight=1.0)) == \
            level_reward(level, 0, own, other)
    with pytest.raises(ValueError, match="social_weight must be a finite number >= 0, got -1"):
        RewardParams(social_weight=-1.0)


def test_physical_reward_agent_centric_counts_the_walk_and_object_centric_does_not():
    layout = parse_layout("Y.A...T\n.......\n....R..")
    goal = PhysicalGoal("tree", "axe")
    agent = RewardParams(distance="agent")
    state = np.array([layout.initial_cells()])
    # yellow: 1 step to stand next to the axe + 3 from the axe to beside the tree = 4 -> 0.25; red: 3 + 3
    assert physical_reward(layout, goal, 0, state, agent)[0] == pytest.approx(0.25)
    assert physical_reward(layout, goal, 1, state, agent)[0] == 0.0
    near = np.array([[layout.cell(0, 3), layout.cell(2, 4), layout.cell(0, 4)]])
    # yellow next to the axe (d_adj 0) with the axe 1 from beside the tree: 1.25 * (1 - 1/5) = 1.0
    assert physical_reward(layout, goal, 0, near, agent)[0] == pytest.approx(1.0)
    # red is 1 step from standing next to it: d = 2 -> 0.75; the nearer robot gets more
    assert physical_reward(layout, goal, 1, near, agent)[0] == pytest.approx(0.75)
    # the object's own way (the default): the same for both robots, wherever they stand
    assert physical_reward(layout, goal, 0, near)[0] == physical_reward(layout, goal, 1, near)[0] == \
        pytest.approx(1.0)


def test_a_delivered_object_pays_its_owner_wherever_it_stands_only_under_anywhere():
    layout = parse_layout("Y.A...T\n.......\n....R..")
    goal = PhysicalGoal("tree", "axe")
    # the axe delivered beside the tree, yellow in the far corner: 6 steps from standing beside it
    far = np.array([[layout.cell(2, 0), layout.cell(2, 4), layout.cell(0, 5)]])
    agent = RewardParams(distance="agent")
    assert physical_reward(layout, goal, 0, far, agent)[0] == 0.0
    anywhere = RewardParams(delivered="anywhere", distance="agent")
    assert physical_reward(layout, goal, 0, far, anywhere)[0] == pytest.approx(1.25)
    assert physical_reward(layout, goal, 1, far, anywhere)[0] == pytest.approx(1.25)
    # short of the landmark nothing changes: the agent-centric d, rivals and all
    near = np.array([[layout.cell(0, 3), layout.cell(2, 4), layout.cell(0, 4)]])
    assert physical_reward(layout, goal, 1, near, anywhere)[0] == pytest.approx(0.75)
    with pytest.raises(ValueError, match="'somewhere'"):
        RewardParams(delivered="somewhere")


def test_pushed_distance_counts_the_walk_round_and_sees_dead_corners():
    layout = parse_layout("T......\n.......\n...A..Y\n.......\nC....R.")
    goal = PhysicalGoal("tree", "axe")
    free = RewardParams(distance="agent")
    pushed = RewardParams(object_distance="pushed")
    from socialmdp.rewards import reward_distance
    start = np.array([layout.initial_cells()])
    # free: yellow 2 steps to stand right of the axe, the axe 4 from beside the tree = 6; pushed: 2 + 3
    # pushes left, then round below it (2 steps) and 1 push up, beside the tree = 8
    assert reward_distance(layout, goal, 0, start, free)[0] == 6
    assert reward_distance(layout, goal, 0, start, pushed)[0] == 8
    # the axe in the top-right corner can never leave it: no finite pushed distance, so r = 0 there
    corner = np.array([[layout.cell(1, 5), layout.cell(4, 5), layout.cell(0, 6)]])
    assert reward_distance(layout, goal, 0, corner, free)[0] == 1 + 5
    assert reward_distance(layout, goal, 0, corner, pushed)[0] >= 10_000
    assert physical_reward(layout, goal, 0, corner, pushed)[0] == 0.0
    with pytest.raises(ValueError, match="'manhattan'"):
        RewardParams(object_distance="manhattan")


def test_bad_inputs_name_the_value():
    with pytest.raises(ValueError, match="'friendship'"):
        SocialGoal.parse("friendship")
    with pytest.raises(ValueError, match="exchange_reading"):
        RewardParams(exchange_reading="poem")
    with pytest.raises(ValueError, match="level must be >= 0, got -1"):
        social_term(-1, 0, AgentType(G_I), AgentType(G_J))


def test_netted_merges_opposite_terms_of_a_goal_whose_r_is_the_same_for_both():
    """``w_y r(g) + w_r r(g)`` is ``(w_y + w_r) r(g)`` when r(g; k) does not depend on k (the object's own
    way); the net term stays on the robot of the larger weight, and cancelling terms are gone."""
    params = RewardParams()
    reach = PhysicalGoal("tree")                       # a reach goal: each robot's own way, never netted
    race = LinearReward.physical(0, G_I) - LinearReward.physical(1, G_I) - LinearReward.cost(0)
    assert race.netted(params.same_for_both) == -LinearReward.cost(0)
    two_to_one = 2 * LinearReward.physical(1, G_I) - LinearReward.physical(0, G_I)
    assert two_to_one.netted(params.same_for_both) == LinearReward.physical(1, G_I)
    both = LinearReward.physical(0, G_I) + LinearReward.physical(1, G_I)          # one sign: as it was
    assert both.netted(params.same_for_both) == both
    other_goals = LinearReward.physical(0, G_I) - LinearReward.physical(1, G_J)   # two goals: as it was
    assert other_goals.netted(params.same_for_both) == other_goals
    walks = LinearReward.physical(0, reach) - LinearReward.physical(1, reach)
    assert walks.netted(params.same_for_both) == walks
    agent_centric = RewardParams(distance="agent")                                # r differs by robot
    assert race.netted(agent_centric.same_for_both) == race
    # the reward's value at every state is unchanged where the r's are one function
    layout = parse_layout("Y.A...T\n.......\n....R..")
    goal = PhysicalGoal("tree", "axe")
    cells = np.array([layout.initial_cells(), [layout.cell(0, 3), layout.cell(2, 4), layout.cell(0, 4)]])
    r = physical_reward(layout, goal, 0, cells)
    assert np.array_equal(r, physical_reward(layout, goal, 1, cells))


def test_agent_next_counts_the_walk_to_the_nearest_object_still_to_deliver():
    """``distance="agent-next"``: the objects' ways plus the robot's walk to the nearest undelivered one; a
    delivered object no longer holds its robot (the agent-centric d charges the walk back to it)."""
    from socialmdp.rewards import next_work_distance

    layout = parse_layout("C.A.L..\n.......\n.Y....R")
    site = PhysicalGoal.of_landmark("construction_site")
    cell = layout.cell
    # yellow at (2,1): the axe at (0,2) is 1 from beside the site, the log at (0,4) 3 from it
    start = np.array([layout.initial_cells()])
    ways = 1 + 3
    walk_axe = 2                                        # yellow to stand beside the axe: (1,2), 2 steps
    assert next_work_distance(layout, site, 0, start)[0] == ways + walk_axe
    # the axe delivered at (0,1): only the log's way and the walk to the log count
    done = np.array([[cell(0, 2), cell(2, 6), cell(0, 1), cell(0, 4)]])
    assert next_work_distance(layout, site, 0, done)[0] == 3 + 1      # the log's way; yellow 1 from (0,3)
    # both delivered: d = 0 wherever the robot stands; the agent-centric d still charges its walks
    both = np.array([[cell(2, 5), cell(2, 6), cell(0, 1), cell(1, 0)]])
    assert next_work_distance(layout, site, 0, both)[0] == 0
    params = RewardParams(distance="agent-next")
    assert physical_reward(layout, site, 0, both, params)[0] == pytest.approx(1.25)
    assert physical_reward(layout, site, 0, both, RewardParams(distance="agent"))[0] < 1.25
    with pytest.raises(ValueError, match="object_distance must be 'free' and delivered 'beside', got "
                       "'pushed' and 'beside'"):
        RewardParams(distance="agent-next", object_distance="pushed")
    # two robots, one goal: the nearer robot's d is smaller (a race the object-centric d does not hold);
    # red at (2,6) is 3 from beside the log, yellow 2 from beside the axe
    assert next_work_distance(layout, site, 1, start)[0] > next_work_distance(layout, site, 0, start)[0]


def test_estimate_without_costs_drops_every_cost_inside_r_j_and_keeps_the_robots_own():
    """Table I's caption writes R = r(g) + xi; Eq. 2 adds the acting robot's own -c(a_i)."""
    params = RewardParams(estimate_costs="excluded")
    own, other = AgentType(G_I, S.COOPERATION), AgentType(G_J, S.COOPERATION)
    assert level_reward(2, 0, own, other).cost_weights == (-1.0, -1.0)       # today: j's cost inside R~_j
    assert level_reward(2, 0, own, other, params).cost_weights == (-1.0, 0.0)
    assert value(level_reward(2, 0, own, other, params)) == pytest.approx(R_I + (R_J + R_I) - C_I)
    conflict = AgentType(G_I, S.CONFLICT)
    assert social_term(2, 0, conflict, other).cost_weights == (0.0, 1.0)     # rewarded by j's moves, and
    assert social_term(2, 0, conflict, other, params).cost_weights == (0.0, 0.0)   # no longer
    # level 3: j's level-2 estimate of i (inside R~_j) carries no cost of i's either
    assert level_reward(3, 0, own, other, params).cost_weights == (-1.0, 0.0)
    for level in (0, 1):                                                    # no R~_j below level 2
        assert level_reward(level, 0, own, other, params) == level_reward(level, 0, own, other)
    with pytest.raises(ValueError, match="estimate_costs"):
        RewardParams(estimate_costs="half")
