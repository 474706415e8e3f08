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


# ----- a goal of two objects under one d (`RewardParams.goal_distance="joint"`) -------------------------
PAIR_WORLD = parse_layout("""
T....
.....
.A.L.
Y...R
""", name="pair")
BOTH_TREE = PhysicalGoal("tree", ("axe", "log"))
JOINT = RewardParams(goal_distance="joint", delta=8.0)


def test_one_d_is_the_sum_of_the_objects_ways():
    from socialmdp.rewards import reward_distance
    cells = np.array([PAIR_WORLD.initial_cells()])
    da, dl = (int(reward_distance(PAIR_WORLD, PhysicalGoal("tree", o), 0, cells)[0]) for o in ("axe", "log"))
    assert (da, dl) == (2, 4)                            # the axe up twice; the log up twice, left twice
    joint = physical_reward(PAIR_WORLD, BOTH_TREE, 0, cells, JOINT)[0]
    parts = physical_reward(PAIR_WORLD, BOTH_TREE, 0, cells,
                            RewardParams(delta=8.0, goal_distance="parts"))[0]
    assert joint == 1.25 * (1 - (da + dl) / 8.0)
    assert parts == 1.25 * (1 - da / 8.0) + 1.25 * (1 - dl / 8.0)


def test_pair_transitions_push_one_object_and_never_into_the_other():
    from socialmdp.world.grid import action_index
    from socialmdp.world.pushing import push_pair_transitions
    nc = PAIR_WORLD.n_cells
    succ = push_pair_transitions(PAIR_WORLD)
    cell = PAIR_WORLD.cell

    def state(robot, axe, log):
        return (cell(*robot) * nc + cell(*axe)) * nc + cell(*log)

    right = action_index("right")
    assert succ[state((2, 0), (2, 1), (2, 3)), right] == state((2, 1), (2, 2), (2, 3))    # pushes the axe
    assert succ[state((2, 1), (2, 2), (2, 3)), right] == state((2, 1), (2, 2), (2, 3))    # not into the log
    assert succ[state((2, 1), (2, 4), (2, 2)), right] == state((2, 2), (2, 4), (2, 3))    # pushes the log


def test_pair_values_equal_the_linear_solve():
    from socialmdp.planning.single_agent import _lone_cells
    from socialmdp.world.pushing import push_pair_transitions
    gv = goal_values(PAIR_WORLD, BOTH_TREE, JOINT)
    assert gv.objects == ("axe", "log")
    succ = push_pair_transitions(PAIR_WORLD)
    r_after = physical_reward(PAIR_WORLD, BOTH_TREE, 0, _lone_cells(PAIR_WORLD, gv.objects), JOINT)[succ]
    one = np.ones((succ.shape[0], 1))
    Q = exact_q(succ[:, :, None], r_after - action_costs(JOINT), one, JOINT.gamma)
    start = np.array([PAIR_WORLD.initial_cells()])
    s = gv.index(PAIR_WORLD, BOTH_TREE, 0, start)[0]
    reachable = np.zeros(succ.shape[0], dtype=bool)     # the states a lone robot reaches from the start
    frontier = np.array([s])
    while frontier.size:
        reachable[frontier] = True
        frontier = np.unique(succ[frontier].ravel())
        frontier = frontier[~reachable[frontier]]
    assert reachable.sum() > 1000
    assert np.allclose((gv.Vr - gv.Vc)[reachable], Q.max(axis=1)[reachable], atol=1e-7)
    assert gv.Vr[s] > 0 and gv.Vc[s] > 0


def test_a_goal_of_two_objects_summed_part_by_part_has_no_pair_solve():
    import pytest
    with pytest.raises(ValueError, match="parts"):
        goal_values(PAIR_WORLD, BOTH_TREE, RewardParams(goal_distance="parts"))


def test_pair_transitions_follow_the_rules_state_by_state():
    """Every state and action of the vectorised table against the rules applied one state at a time."""
    from socialmdp.world.grid import neighbour_table
    from socialmdp.world.pushing import push_pair_transitions
    nc, nb, blocked = PAIR_WORLD.n_cells, neighbour_table(PAIR_WORLD), PAIR_WORLD.blocked_mask
    succ = push_pair_transitions(PAIR_WORLD)

    def step(robot, o1, o2, a):
        if blocked[[robot, o1, o2]].any() or len({robot, o1, o2}) < 3:
            return robot, o1, o2
        t = nb[robot, a]
        if t < 0:
            return robot, o1, o2
        if t in (o1, o2):
            pushed, other = (o1, o2) if t == o1 else (o2, o1)
            b = nb[pushed, a]
            if b < 0 or b == other:
                return robot, o1, o2
            return (t, b, o2) if t == o1 else (t, o1, b)
        return t, o1, o2

    expected = [[(lambda r, x, y: (r * nc + x) * nc + y)(*step(s // nc ** 2, s // nc % nc, s % nc, a))
                 for a in range(succ.shape[1])] for s in range(nc ** 3)]
    assert np.array_equal(succ, expected)


def plain_value_iteration(succ, r_after, c, gamma):
    """The reference: Jacobi sweeps ``V <- max_a r[succ] - c + gamma V[succ]`` from staying for ever, until a
    sweep moves no value at all."""
    from socialmdp.world.grid import NOOP
    V = (r_after[:, NOOP] - c[NOOP]) / (1.0 - gamma)
    while True:
        Q = r_after - c + gamma * V[succ]
        if np.array_equal(Q.max(axis=1), V):
            return V, Q.argmax(axis=1)
        V = Q.max(axis=1)


def _pair_problem(params):
    from socialmdp.planning.single_agent import _lone_cells
    from socialmdp.world.pushing import push_pair_transitions
    succ = push_pair_transitions(PAIR_WORLD)
    r = physical_reward(PAIR_WORLD, BOTH_TREE, 0, _lone_cells(PAIR_WORLD, BOTH_TREE.objects), params)
    return succ, r, action_costs(params)


def test_value_bands_give_the_sweeps_values_and_policy_on_every_state():
    """The two-object solve against plain value iteration: the same policy on all 8,000 states (so the
    same reward/cost split), and its values those of the sweeps on every state a lone robot reaches."""
    from socialmdp.planning.single_agent import deterministic_value_iteration
    for params in (JOINT, RewardParams(goal_distance="joint", delta=8.0, noop_cost=1.0)):  # no value bands
        succ, r, c = _pair_problem(params)
        V, policy = plain_value_iteration(succ, r[succ], c, params.gamma)
        assert np.array_equal(deterministic_value_iteration(succ, r[succ], c, params.gamma), policy)
    gv = goal_values(PAIR_WORLD, BOTH_TREE, JOINT)
    succ, r, c = _pair_problem(JOINT)
    V, _ = plain_value_iteration(succ, r[succ], c, JOINT.gamma)
    reachable = np.zeros(succ.shape[0], dtype=bool)
    frontier = gv.index(PAIR_WORLD, BOTH_TREE, 0, np.array([PAIR_WORLD.initial_cells()]))
    while frontier.size:
        reachable[frontier] = True
        frontier = np.unique(succ[frontier].ravel())
        frontier = frontier[~reachable[frontier]]
    assert reachable.sum() > 1000
    assert np.allclose((gv.Vr - gv.Vc)[reachable], V[reachable], atol=1e-9)


def test_arrangements_of_one_lattice_share_their_lone_solves():
    """A lone solve covers every state: where the robots and objects start does not enter it, so the
    paper's arrangements (one lattice) share each solve, blocked cells included."""
    from socialmdp.scenarios import paper_scenario

    first, other = paper_scenario(1).layout, paper_scenario(35).layout
    assert first.object_cells != other.object_cells
    goal, blocked = PhysicalGoal("tree", "bucket"), frozenset({first.cell(5, 5)})
    assert goal_values(first, goal, blocked=blocked) is goal_values(other, goal, blocked=blocked)
    assert goal_values(first, goal) is not goal_values(first, goal, blocked=blocked)
