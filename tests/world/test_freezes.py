"""The freeze detector: waits, paces and cycles with an unfinished, reachable goal; blocking apart."""

import numpy as np
import pytest

from socialmdp.rewards import PhysicalGoal
from socialmdp.rewards import SocialGoal as S
from socialmdp.world import parse_layout
from socialmdp.world.freezes import (
    Freeze,
    cycles,
    find_freezes,
    frozen_steps,
    goal_completable,
    goal_met,
    goal_reachable,
    longest_standstill,
    paced_steps,
)
from socialmdp.world.grid import DOWN, LEFT, NOOP, RIGHT, UP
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
    # Both robots want the axe at the tree; it stands beside it, red next to it, yellow three cells off.
    # The agent-centric d of yellow is still 3 (it would earn more beside the axe), but the goal is met.
    done = parse_layout("""
T....
..A..
..Y.R
C....
""")
    y, r, axe = done.initial_cells()
    cells = (y, done.cell(1, 1), done.cell(0, 1))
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


def test_the_same_wait_is_blocking_when_the_other_robot_may_hinder():
    # Five no-ops of both robots: a freeze of each. Told the robots' social goals, a robot whose partner
    # holds conflict, competition or coercion is blocking (the hinderer's standoff), counted apart.
    states, actions = rollout([(NOOP, NOOP)] * 5)
    goals = (AXE_TREE, REACH_SITE)
    assert [f.category for f in find_freezes(WORLD, states, actions, goals)] == ["freeze", "freeze"]
    for hinderer in (S.CONFLICT, S.COMPETITION, S.COERCION):
        yellow, red = find_freezes(WORLD, states, actions, goals, socials=(S.NONE, hinderer))
        assert (yellow.category, red.category) == ("blocking", "freeze") and yellow.blocking
        assert yellow.to_dict()["category"] == "blocking"
    for partner in (S.NONE, S.COOPERATION, S.EXCHANGE):
        # a conflicter that waits is frozen (its own goal is no excuse); its partner's wait is blocking
        found = find_freezes(WORLD, states, actions, goals, socials=(S.CONFLICT, partner))
        assert [f.category for f in found] == ["freeze", "blocking"]
    with pytest.raises(ValueError, match="category"):
        Freeze(0, 0, 5, category="stuck")


SQUARE = [(LEFT, NOOP), (UP, NOOP), (RIGHT, NOOP), (DOWN, NOOP)]
"""Yellow walks round a 2 x 2 square beside its axe (no push) and is back where it started."""


def test_a_loop_of_four_joint_states_gone_round_twice_is_a_cycle():
    states, actions = rollout(SQUARE * 2)
    assert (states[4] == states[0]).all() and (states[8] == states[0]).all()
    found = find_freezes(WORLD, states, actions, (AXE_TREE, REACH_SITE))
    assert found == [Freeze(0, 0, 8, "cycle", period=4), Freeze(1, 0, 8, "cycle", period=4)]
    assert found[0].to_dict()["period"] == 4
    # red stands still while yellow circles: nothing moves for neither, yet both goals stay undone
    assert not frozen_steps(WORLD, states, actions, (AXE_TREE, REACH_SITE)).any()
    assert not paced_steps(WORLD, states, actions, (AXE_TREE, REACH_SITE)).any()
    # three rounds: one longer cycle, not two
    states, actions = rollout(SQUARE * 3)
    assert cycles(WORLD, states, (AXE_TREE, REACH_SITE)) == [(0, 0, 12, 4), (1, 0, 12, 4)]


def test_once_round_the_loop_a_finished_goal_or_a_shorter_loop_is_no_cycle():
    # Once round and three steps into the second: the loop has not closed twice.
    states, actions = rollout(SQUARE + SQUARE[:3])
    assert cycles(WORLD, states, (AXE_TREE, REACH_SITE)) == []
    # A robot whose goal is done round the loop is not frozen in it: red's "reach" goal met all along.
    site = WORLD.landmark_cell("construction_site")
    states, actions = rollout(SQUARE * 2)
    states[:, 1] = site
    assert [c[0] for c in cycles(WORLD, states, (AXE_TREE, REACH_SITE))] == [0]
    # Pacing (period 2) repeats with periods 4, 6 and 8 too; it is a pace, not a cycle.
    states, actions = rollout([(UP, NOOP), (DOWN, NOOP)] * 5)
    assert {f.kind for f in find_freezes(WORLD, states, actions, (AXE_TREE, REACH_SITE))} == {"pace"}
    # A loop of 9 states (round a 2 x 4 block, then a no-op) is longer than the detector looks for.
    long_loop = [(UP, NOOP)] + [(RIGHT, NOOP)] * 3 + [(DOWN, NOOP)] + [(LEFT, NOOP)] * 3 + [(NOOP, NOOP)]
    states, actions = rollout([(UP, NOOP)] + long_loop * 2)
    assert (states[10] == states[1]).all() and cycles(WORLD, states, (AXE_TREE, REACH_SITE)) == []
    assert cycles(WORLD, states, (AXE_TREE, REACH_SITE), periods=range(3, 10)) == [(0, 1, 18, 9),
                                                                                   (1, 1, 18, 9)]


def test_a_wait_a_step_and_back_repeated_is_a_loop_of_three():
    # noop, up, down, noop, up, down, ...: period 3 (two distinct states), neither a 5-step wait nor a pace.
    states, actions = rollout([(NOOP, NOOP), (UP, NOOP), (DOWN, NOOP)] * 3)
    found = find_freezes(WORLD, states, actions, (AXE_TREE, REACH_SITE))
    assert {(f.robot, f.kind, f.period) for f in found} == {(0, "cycle", 3), (1, "cycle", 3)}


def test_a_five_step_loop_is_a_cycle_of_both_robots_with_work_undone():
    # Yellow goes round a square and waits a step, over and over (the shape of the five-step cycle the
    # default planner once circled on random layout 0-2); red stands. Both goals stay undone, so both
    # robots are frozen in the loop, the one that stands too.
    loop = [(UP, NOOP), (LEFT, NOOP), (DOWN, NOOP), (RIGHT, NOOP), (NOOP, NOOP)]
    states, actions = rollout(loop * 3)
    assert (states[5] == states[0]).all() and (states[10] == states[0]).all()
    found = find_freezes(WORLD, states, actions, (AXE_TREE, REACH_SITE))
    assert {(f.robot, f.kind, f.period) for f in found} == {(0, "cycle", 5), (1, "cycle", 5)}



def test_longest_standstill_is_the_longest_run_of_whole_states_repeating():
    a, b, c = [0, 1, 2], [0, 1, 3], [4, 1, 3]
    assert longest_standstill(np.array([a, a, b, b, b, c])) == 2
    assert longest_standstill(np.array([a, b, c])) == 0
    assert longest_standstill(np.array([a])) == 0
    with pytest.raises(ValueError, match=r"\[T \+ 1, E\]"):
        longest_standstill(np.array(a))
