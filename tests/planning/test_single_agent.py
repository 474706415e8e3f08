"""Lone-pursuit values beyond the search: exact, split into reward and cost, aware of other objects."""

import numpy as np

from socialmdp.planning.bellman import exact_q, policy_evaluation
from socialmdp.planning.single_agent import discounted_path_sum, goal_values
from socialmdp.rewards import PhysicalGoal, RewardParams, action_costs, physical_reward
from socialmdp.world import parse_layout
from socialmdp.world.pushing import push_transitions

WORLD = parse_layout("""
T.....
......
..#...
YA.LR.
.....C
""", name="lone")
AXE_TREE = PhysicalGoal("tree", "axe")


def linear_solve_values(layout, goal, params=RewardParams()):
    """The reference: stochastic-MDP machinery (sparse linear solves) on the same lone MDP."""
    succ = push_transitions(layout)
    robot, obj = np.divmod(np.arange(layout.n_cells ** 2), layout.n_cells)
    cells = np.zeros((robot.size, layout.n_entities), dtype=np.int64)
    cells[:, 0], cells[:, 2 + layout.object_index(goal.obj)] = robot, obj
    r_after = physical_reward(layout, goal, 0, cells, params)[succ]
    c = action_costs(params)
    one = np.ones((succ.shape[0], 1))
    Q = exact_q(succ[:, :, None], r_after - c, one, params.gamma)
    Vr = policy_evaluation(succ[:, :, None], r_after, one, Q.argmax(axis=1), params.gamma)
    return Q.max(axis=1), Vr


def test_path_sum_matches_the_geometric_series():
    nxt = np.array([1, 2, 2])                      # 0 -> 1 -> 2 -> 2 ...
    x = np.array([1.0, 2.0, 3.0])
    V = discounted_path_sum(nxt, x, 0.9)
    assert np.allclose(V, [1 + 0.9 * 2 + 0.81 * 3 / 0.1, 2 + 0.9 * 3 / 0.1, 3 / 0.1])


def test_lone_values_equal_the_linear_solve():
    gv = goal_values(WORLD, AXE_TREE)
    V, Vr = linear_solve_values(WORLD, AXE_TREE)
    floor = ~WORLD.wall_mask
    robot, obj = np.divmod(np.arange(WORLD.n_cells ** 2), WORLD.n_cells)
    ok = floor[robot] & floor[obj] & (robot != obj)
    assert np.allclose((gv.Vr - gv.Vc)[ok], V[ok], atol=1e-8)
    assert np.allclose(gv.Vr[ok], Vr[ok], atol=1e-8)


def test_other_objects_as_obstacles_equal_walls_there():
    log = WORLD.object_cells[WORLD.object_index("log")]
    blocked = goal_values(WORLD, AXE_TREE, blocked=frozenset({log}))
    walls = list(WORLD.walls)
    walls[log] = True
    from dataclasses import replace
    walled = replace(WORLD, walls=tuple(walls))
    V, _ = linear_solve_values(walled, AXE_TREE)
    s = WORLD.agent_cells[0] * WORLD.n_cells + WORLD.object_cells[0]
    assert np.isclose(blocked.Vr[s] - blocked.Vc[s], V[s])
    free = goal_values(WORLD, AXE_TREE)
    assert blocked.Vr[s] - blocked.Vc[s] <= free.Vr[s] - free.Vc[s] + 1e-9


def test_cache_is_one_key_however_called():
    assert goal_values(WORLD, AXE_TREE) is goal_values(WORLD, AXE_TREE, RewardParams(), frozenset())


GAP = parse_layout("""
T..#...
...#.A.
...L..Y
R..#..C
""", name="gap")


def test_planner_leaf_values_see_an_object_in_the_way():
    """The log stands in the gap the axe must go through: with obstacles the lone value drops,
    and in graph states where the search has pushed the log away it is the free value again."""
    from socialmdp.planning.nested import NestedPlanner, PlannerConfig

    goal = PhysicalGoal("tree", "axe")
    seen = NestedPlanner(GAP, GAP.initial_cells(), PlannerConfig(horizon=3))
    blind = NestedPlanner(GAP, GAP.initial_cells(), PlannerConfig(horizon=3, leaf_obstacles=False))
    v_seen, v_blind = seen.lone_values(0, goal)[0], blind.lone_values(0, goal)[0]
    log = 2 + GAP.object_index("log")
    home = seen.graph.cells[:, log] == GAP.object_cells[GAP.object_index("log")]
    assert (v_seen[home] <= v_blind[home] + 1e-9).all()
    assert v_seen[0] < v_blind[0] - 1.0
    assert np.allclose(v_seen[~home], v_blind[~home])


ROBOT_GAP = parse_layout("""
T..#...
...R.A.
...#..Y
L..#..C
""", name="robot_gap")


def test_planner_leaf_values_see_the_other_robot_standing_in_the_way():
    """Red stands in the one gap the axe must pass: where the search leaves red in place, yellow's lone
    value counts the gap as closed; where red has moved, it is the free value again."""
    from socialmdp.planning.nested import NestedPlanner, PlannerConfig

    goal = PhysicalGoal("tree", "axe")
    root = ROBOT_GAP.initial_cells()
    seen = NestedPlanner(ROBOT_GAP, root, PlannerConfig(horizon=2, leaf_robot_obstacle=True))
    blind = NestedPlanner(ROBOT_GAP, root, PlannerConfig(horizon=2))
    v_seen, v_blind = seen.lone_values(0, goal)[0], blind.lone_values(0, goal)[0]
    stays = seen.graph.cells[:, 1] == root[1]
    assert v_seen[0] < v_blind[0] - 1.0
    assert (v_seen[stays] <= v_blind[stays] + 1e-9).all()
    assert np.allclose(v_seen[~stays], v_blind[~stays])
