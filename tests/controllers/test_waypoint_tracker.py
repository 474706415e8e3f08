"""The waypoint tracker drives a diff-drive robot to neighbouring cell centres, aligned and stopped."""

from __future__ import annotations

import math

import numpy as np
import pytest
from controller_scenes import CELL, DIRECTIONS, PREFIX
from controller_scenes import build_test_scene as build

from controllers import GoTo, diverged, make_controller, run_tasks

QUARTER_CELL = CELL / 4


@pytest.mark.parametrize("direction", sorted(DIRECTIONS))
@pytest.mark.parametrize("start_yaw", [0.0, 2.5])
def test_reaches_each_neighbour_cell_aligned(direction: str, start_yaw: float):
    model, data = build(robot_pose=(0.0, 0.0, start_yaw))
    tracker = make_controller("waypoint", PREFIX)
    dx, dy = DIRECTIONS[direction]
    goal = GoTo(CELL * dx, CELL * dy, heading=math.atan2(dy, dx))
    tracker.set_goal(goal)
    result = run_tasks(model, data, [tracker])
    assert tracker.done, tracker.failure_reason
    assert not result.diverged and not diverged(data)
    pose = tracker.pose(data)
    error = np.hypot(pose[0] - goal.x, pose[1] - goal.y)
    assert error < QUARTER_CELL
    assert error <= tracker.gains.position_tolerance * 2  # the tracker's own tolerance, with its hysteresis
    heading_error = (pose[2] - goal.heading + math.pi) % (2 * math.pi) - math.pi
    assert abs(heading_error) <= tracker.gains.heading_tolerance * 1.5
    assert result.sim_time < 10.0


def test_goal_behind_is_reached_and_any_heading_accepted():
    model, data = build(robot_pose=(0.0, 0.0, 0.0))
    tracker = make_controller("waypoint", PREFIX)
    tracker.set_goal(GoTo(-1.0, 0.5))
    run_tasks(model, data, [tracker])
    assert tracker.done, tracker.failure_reason
    assert np.hypot(*(tracker.pose(data)[:2] - [-1.0, 0.5])) < tracker.gains.position_tolerance * 2


def test_same_inputs_same_final_state():
    finals = []
    for _ in range(2):
        model, data = build(robot_pose=(0.1, -0.2, 1.0))
        tracker = make_controller("waypoint", PREFIX)
        tracker.set_goal(GoTo(-0.5, 0.5, heading=-1.0))
        run_tasks(model, data, [tracker])
        finals.append(np.concatenate([data.qpos, data.qvel, [data.time]]))
    np.testing.assert_array_equal(finals[0], finals[1])
