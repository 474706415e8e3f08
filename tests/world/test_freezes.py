"""The freeze detector: no-ops while nothing moves, with an unfinished goal that is still reachable."""

import numpy as np
import pytest

from socialmdp.rewards import PhysicalGoal
from socialmdp.world import parse_layout
from socialmdp.world.freezes import (
    Freeze,
    find_freezes,
    frozen_steps,
    goal_completable,
    goal_met,
    goal_reachable,
    paced_steps,
)
from socialmdp.world.grid import DOWN, NOOP, RIGHT, UP
from socialmdp.world.transition import step

WORLD = parse_layout("""
T.....
......
.YA..R
......
C.....
""", name="freeze-world")
AXE_TREE = PhysicalGoal("tree", "axe")
REACH_SITE = PhysicalGoal("construction_site", None)


def rollout(actions):
    states = [WORLD.initial_cells()]
    for a in actions:
        states.append(step(WORLD, states[-1], a))
    return np.array(states), np.array(actions)


def test_a_robot_that_waits_with_nothing_moving_is_frozen():
    states, actions = rollout([(NOOP, NOOP)] * 6)
    assert find_freezes(WORLD, states, actions, (AXE_TREE, REACH_SITE), k=5) == [
        Freeze(0, 0, 6), Freeze(1, 0, 6)]
    assert find_freezes(WORLD, states, actions, (AXE_TREE, REACH_SITE), k=7) == []


def test_moving_or_a_moving_world_is_not_a_freeze():
    # Red walks while yellow waits: something moves, so yellow's no-ops do not count.
    states, actions = rollout([(NOOP, UP), (NOOP, UP), (NOOP, NOOP), (NOOP, NOOP)])
    frozen = frozen_steps(WORLD, states, actions, (AXE_TREE, REACH_SITE))
    assert frozen[:, 0].tolist() == [False, False, True, True]
    # A bump into a wall changes nothing but is not a no-op.
    states, actions = rollout([(RIGHT, NOOP)] * 3)
    assert not frozen_steps(WORLD, states, actions, (AXE_TREE, REACH_SITE))[:, 0].any()


def test_a_finished_goal_is_not_a_freeze():
    done = parse_layout("""
TA....
.Y....
..L..R
C.....
""")
    y, r, axe, log = done.initial_cells()
    on_tree = (done.cell(0, 1), r, done.landmark_cell("tree"), log)     # axe delivered, yellow beside it
    states = np.array([on_tree] * 7)
    actions = np.zeros((6, 2), dtype=int)
    goals = (PhysicalGoal("tree", "axe"), PhysicalGoal("construction_site", None))
    frozen = frozen_steps(done, states, actions, goals)
    assert not frozen[:, 0].any()        # the axe is on the tree and yellow stands next to it
    assert frozen[:, 1].all()            # red has not reached the site


def test_an_unreachable_goal_is_not_a_freeze():
    stuck = parse_layout("""
A...T
..L..
Y...R
C....
""")
    goal = PhysicalGoal("tree", "axe")
    assert not goal_reachable(stuck, goal, stuck.agent_cells[0], stuck.initial_cells())
    # the log can go to the site (pushed down from above), and the answers are cached per question
    log = PhysicalGoal("construction_site", "log")
    yellow_above_log = stuck.cell(0, 2)
    for _ in range(2):
        assert goal_reachable(stuck, log, yellow_above_log, stuck.initial_cells())
        assert not goal_reachable(stuck, goal, stuck.agent_cells[0], stuck.initial_cells())
    states = np.array([stuck.initial_cells()] * 7)
    frozen = frozen_steps(stuck, states, np.zeros((6, 2), dtype=int), (goal, goal))
    assert not frozen.any()


def test_a_delivered_object_is_a_met_goal_for_its_owners_wherever_they_stand():
    # Both robots want the axe on the tree; it is there, red beside it, yellow three cells off. The
    # agent-centric d of yellow is still 3 (it would earn more beside the axe), but the goal is met.
    done = parse_layout("""
T....
..A..
..Y.R
C....
""")
    y, r, axe = done.initial_cells()
    cells = (y, done.cell(1, 0), done.landmark_cell("tree"))
    assert goal_met(done, AXE_TREE, y, cells)
    assert not goal_met(done, AXE_TREE, y, done.initial_cells())
    states = np.array([cells] * 7)
    assert not frozen_steps(done, states, np.zeros((6, 2), dtype=int), (AXE_TREE, AXE_TREE)).any()


def test_an_object_wedged_by_another_is_no_freeze():
    # The axe and the log fill a one-cell-wide pocket, open above and below: a push of either runs into
    # the other, so neither ever moves. With the axe absent a lone robot could push the log out below
    # and round to the tree; with the axe where it lies it never can.
    wedged = parse_layout("""
......
T.#A#.
..#L#.
Y.#.#.
C.....
.....R
""")
    log_tree = PhysicalGoal("tree", "log")
    y = wedged.agent_cells[0]
    cells = wedged.initial_cells()
    assert goal_reachable(wedged, log_tree, y, cells)            # the other objects absent
    assert not goal_completable(wedged, log_tree, y, cells)      # the axe in the way
    states = np.array([cells] * 7)
    assert not frozen_steps(wedged, states, np.zeros((6, 2), dtype=int), (log_tree, log_tree)).any()
    # with the axe out of its pocket the same wait is a freeze
    freed = (*cells[:2], wedged.cell(0, 5), cells[3])
    states = np.array([freed] * 7)
    assert goal_completable(wedged, log_tree, y, freed)
    assert frozen_steps(wedged, states, np.zeros((6, 2), dtype=int), (log_tree, log_tree))[:, 0].all()


def test_bad_shapes_and_k_are_refused():
    states, actions = rollout([(NOOP, NOOP)] * 3)
    with pytest.raises(ValueError, match="states must be"):
        frozen_steps(WORLD, states[:-1], actions, (AXE_TREE, REACH_SITE))
    with pytest.raises(ValueError, match="k must be"):
        find_freezes(WORLD, states, actions, (AXE_TREE, REACH_SITE), k=0)


def test_a_robot_that_paces_back_and_forth_is_frozen_too():
    # Yellow steps up and down beside its axe for 6 steps while red waits: the state returns every two
    # steps, no object moves, yellow's goal is open and reachable.
    states, actions = rollout([(UP, NOOP), (DOWN, NOOP)] * 3)
    paced = paced_steps(WORLD, states, actions, (AXE_TREE, REACH_SITE))
    assert paced[:, 0].all() and not paced[:, 1].any()         # red does not move: it waits, not paces
    found = find_freezes(WORLD, states, actions, (AXE_TREE, REACH_SITE), k=5)
    assert Freeze(0, 0, 6, "pace") in found
    assert [f.kind for f in found if f.robot == 1] == []       # red's no-ops never see a still world


def test_one_turn_or_a_pushing_robot_is_not_pacing():
    # Up twice, then down: one turn back (two steps of a cycle), not a robot pacing for k steps.
    states, actions = rollout([(UP, NOOP)] * 2 + [(DOWN, NOOP)] * 4)
    assert paced_steps(WORLD, states, actions, (AXE_TREE, REACH_SITE))[:, 0].sum() == 2
    assert find_freezes(WORLD, states, actions, (AXE_TREE, REACH_SITE), k=3) == []
    # Pushing the axe: an object moves at every step, so the state never returns.
    states, actions = rollout([(RIGHT, NOOP)] * 3)
    assert not paced_steps(WORLD, states, actions, (AXE_TREE, REACH_SITE)).any()


def test_a_freeze_behind_the_other_robot_is_blocked_one_with_a_way_round_is_not():
    # A corridor: yellow must push the axe right to the site; red stands in front of the axe.
    corridor = parse_layout("""
######
TYA.RC
######
""", name="corridor")
    goal = PhysicalGoal("construction_site", "axe")
    other = PhysicalGoal("tree", None)
    states = np.array([corridor.initial_cells()] * 7)
    actions = np.zeros((6, 2), dtype=int)
    (yellow, *_) = find_freezes(corridor, states, actions, (goal, other))
    assert yellow.robot == 0 and yellow.blocked and yellow.to_dict()["blocked"] is True
    # In the open world red stands beside the axe's path, and yellow could push round: not blocked.
    states, actions = rollout([(NOOP, NOOP)] * 6)
    assert not any(f.blocked for f in find_freezes(WORLD, states, actions, (AXE_TREE, REACH_SITE)))
