"""A robot turns on the spot only where its swept circle clears the other bodies (the paper's 72 under MuJoCo:
a robot leaving an axe it had just pushed swept it askew, and the next push of it nearly failed)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from controller_scenes import PREFIX
from controller_scenes import build_test_scene as build

from controllers import GoTo, Push, make_controller, run_tasks
from controllers.diffdrive import DriveLeg, WaypointTracker

JUST_PUSHED = {"axe": (-0.47, 0.0, 0.2)}
"""Where a push to the left leaves the axe: lengthwise on the axis, turned 0.2 rad (the largest turn a push
gives it, models/robots/diffdrive/README.md), 0.47 m from the robot, which has backed to within its 0.02 m
tolerance of its cell's centre, still facing the axe (yaw pi)."""


def _axe_pose(model, data) -> np.ndarray:
    body = model.body("axe/base").id
    mat = data.xmat[body]
    return np.array([*data.xpos[body, :2], math.atan2(mat[3], mat[0])])


def _leave(task, objects=JUST_PUSHED, controller="waypoint"):
    model, data = build(robot_pose=(0.0, 0.0, math.pi), objects=objects)
    robot = make_controller(controller, PREFIX)
    before = _axe_pose(model, data)
    robot.set_goal(task)
    run_tasks(model, data, [robot])
    return robot, data, _axe_pose(model, data) - before


def test_a_move_away_from_a_just_pushed_axe_leaves_it_where_it_lay():
    robot, data, moved = _leave(GoTo(0.5, 0.0))
    assert robot.done, robot.failure_reason
    assert np.hypot(*(robot.pose(data)[:2] - [0.5, 0.0])) <= 2 * robot.gains.position_tolerance
    assert np.abs(moved).max() < 1e-3


def test_without_the_clearing_leg_the_same_turn_sweeps_the_axe(monkeypatch):
    monkeypatch.setattr(WaypointTracker, "clear_turn", lambda self, model, data, leg: [])
    _, _, moved = _leave(GoTo(0.5, 0.0))
    assert np.hypot(*moved[:2]) > 0.02 or abs(moved[2]) > 0.1  # the fault the clearing leg removes


def test_a_push_that_starts_with_a_turn_beside_the_axe_leaves_it_too():
    objects = {**JUST_PUSHED, "log": (0.0, 0.5, 0.0)}
    robot, data, moved = _leave(Push("log/base", 0.0, 1.0, (0.0, 1.0)), objects, controller="push")
    assert robot.done, robot.failure_reason
    assert np.abs(moved).max() < 1e-3


def _legs_before(target: tuple[float, float], heading: float | None, objects) -> list:
    model, data = build(robot_pose=(0.0, 0.0, math.pi), objects=objects)
    robot = make_controller("waypoint", PREFIX)
    robot.actuator_ids(model)  # binds the robot to the model
    g = robot.gains
    return robot.clear_turn(model, data, DriveLeg(target, heading, g.position_tolerance, g.heading_tolerance))


def test_beside_the_axe_the_leg_before_the_turn_backs_straight_off_it():
    (leg,) = _legs_before((0.5, 0.0), None, JUST_PUSHED)
    assert 0.0 < leg.target[0] <= 0.08 and leg.target[1] == pytest.approx(0.0, abs=1e-9)


@pytest.mark.parametrize("objects", [{}, {"axe": (-0.6, 0.0, 0.0)}])
def test_with_room_to_turn_no_leg_is_added(objects):
    assert _legs_before((0.5, 0.0), None, objects) == []


def test_a_move_with_no_turn_adds_no_leg_even_beside_the_axe():
    assert _legs_before((-0.02, 0.0), math.pi, JUST_PUSHED) == []
    assert _legs_before((0.3, 0.0), None, JUST_PUSHED) != []  # the same leg turning does need one
