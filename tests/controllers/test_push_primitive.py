"""The push primitive delivers the real axe, log and bucket one cell each way, and knows when it cannot."""

from __future__ import annotations

import math

import numpy as np
import pytest
from controller_scenes import CELL, DIRECTIONS, OBJECT_NAMES, PREFIX, half_extent_x
from controller_scenes import build_test_scene as build

from controllers import Push, diverged, make_controller, run_tasks

QUARTER_CELL = CELL / 4


def _yaw(data, body: str) -> float:
    mat = data.body(body).xmat
    return math.atan2(mat[3], mat[0])


def _push(obj: str, direction: str, robot_pose, object_yaw: float = 0.0, **overrides):
    """Object at the origin pushed one cell along `direction`: (model, data, pusher, result, path)."""
    model, data = build(robot_pose=robot_pose, objects={obj: (0.0, 0.0, object_yaw)})
    pusher = make_controller("push", PREFIX, **overrides)
    a = np.array(DIRECTIONS[direction])
    pusher.set_goal(Push(f"{obj}/base", *(CELL * a), tuple(a)))
    path = []  # (phase, object x, object y) after every control period
    result = run_tasks(
        model,
        data,
        [pusher],
        on_update=lambda d: path.append((pusher.phase, *d.body(f"{obj}/base").xpos[:2])),
    )
    return model, data, pusher, result, path


@pytest.mark.parametrize("direction", sorted(DIRECTIONS))
@pytest.mark.parametrize("obj", OBJECT_NAMES)
def test_pushes_each_object_one_cell_each_way(obj: str, direction: str):
    a = np.array(DIRECTIONS[direction])
    start_yaw = math.atan2(a[1], a[0]) + {"axe": 0.0, "bucket": 1.3, "log": -2.4}[obj]  # some turning to do
    _, data, pusher, result, _ = _push(obj, direction, (*(-CELL * a), start_yaw), object_yaw=0.05)
    assert pusher.done, pusher.failure_reason
    assert not result.diverged and not diverged(data)
    final = data.body(f"{obj}/base").xpos
    assert np.hypot(*(final[:2] - CELL * a)) < QUARTER_CELL
    assert np.hypot(*(final[:2] - CELL * a)) <= pusher.push_gains.target_tolerance
    assert abs(_yaw(data, f"{obj}/base") - 0.05) < 0.35  # still square to the grid
    assert final[2] < 0.01  # still on the floor
    assert result.sim_time < pusher.push_gains.timeout


@pytest.mark.parametrize("start", ["side", "front_diagonal"])
@pytest.mark.parametrize("obj", ["log", "axe"])
def test_approach_routes_around_the_object_without_touching_it(obj: str, start: str):
    a, side = np.array(DIRECTIONS["+y"]), np.array([-1.0, 0.0])
    robot = CELL * side if start == "side" else CELL * (side + a)
    _, data, pusher, _, path = _push(obj, "+y", (*robot, 0.0))
    assert pusher.done, pusher.failure_reason
    approach = np.array([(x, y) for phase, x, y in path if phase == "approach"])
    assert len(approach) > 50  # the robot did drive round
    assert np.abs(approach).max() < 0.005  # and the object stayed where it was until the push began


def test_four_pushes_round_a_square_from_wherever_the_last_ended():
    model, data = build(robot_pose=(-CELL, 0.0, 0.0), objects={"log": (0.0, 0.0, 0.0)})
    pusher = make_controller("push", PREFIX)
    target = np.zeros(2)
    for direction in ("+x", "+y", "-x", "-y"):
        a = np.array(DIRECTIONS[direction])
        target = target + CELL * a
        pusher.set_goal(Push("log/base", *target, tuple(a)))
        run_tasks(model, data, [pusher])
        assert pusher.done, f"{direction}: {pusher.failure_reason}"
        assert np.hypot(*(data.body("log/base").xpos[:2] - target)) < QUARTER_CELL


@pytest.mark.parametrize("obj", ["bucket", "log"])
def test_push_into_a_wall_fails_within_its_time_limit(obj: str):
    wall = (half_extent_x(obj) + 0.052, 0.0, 0.05, 0.5)  # 2 mm in front of the object
    model, data = build(robot_pose=(-CELL, 0.0, 0.0), objects={obj: (0.0, 0.0, 0.0)}, walls={"wall": wall})
    pusher = make_controller("push", PREFIX)
    pusher.set_goal(Push(f"{obj}/base", CELL, 0.0, (1.0, 0.0)))
    result = run_tasks(model, data, [pusher])
    assert pusher.failed and "has not moved toward the target" in pusher.failure_reason
    assert result.sim_time < pusher.push_gains.timeout
    assert not result.diverged
    base = data.body(PREFIX + "base")
    assert base.xpos[2] < 0.01 and base.xmat[8] > 0.99  # it pushed, it did not climb
    assert data.body(f"{obj}/base").xpos[0] < 0.01


def test_unknown_body_fails_naming_it():
    model, data = build()
    pusher = make_controller("push", PREFIX)
    pusher.set_goal(Push("anvil/base", 0.5, 0.0, (1.0, 0.0)))
    run_tasks(model, data, [pusher])
    assert pusher.failed and "anvil/base" in pusher.failure_reason


def test_same_inputs_same_final_state():
    finals = []
    for _ in range(2):
        _, data, pusher, _, _ = _push("axe", "-y", (0.03, CELL, 0.7), object_yaw=-0.04)
        assert pusher.done
        finals.append(np.concatenate([data.qpos, data.qvel, [data.time]]))
    np.testing.assert_array_equal(finals[0], finals[1])


@pytest.mark.parametrize("obj", ["axe", "log"])
def test_lateral_drift_during_the_push_is_corrected(obj: str):
    """A sideways shove mid-push (1.6 x its sliding friction, 0.25 s) is steered out again."""
    model, data = build(robot_pose=(-CELL, 0.0, 0.0), objects={obj: (0.0, 0.0, 0.0)})
    pusher = make_controller("push", PREFIX)
    pusher.set_goal(Push(f"{obj}/base", CELL, 0.0, (1.0, 0.0)))
    body = model.body(f"{obj}/base").id
    shove = 1.6 * 0.5 * 9.81 * model.body_subtreemass[body]  # the objects slide with friction 0.5
    shoved_at: list[float] = []
    drift: list[float] = []

    def disturb(d) -> None:
        if not shoved_at and pusher.phase == "push" and d.xpos[body, 0] > 0.1:
            shoved_at.append(d.time)
        d.xfrc_applied[body, 1] = shove if shoved_at and d.time - shoved_at[0] < 0.25 else 0.0
        drift.append(abs(d.xpos[body, 1]))

    run_tasks(model, data, [pusher], on_update=disturb)
    assert max(drift) > 0.08  # the shove did push it well off the line
    assert pusher.done, pusher.failure_reason
    assert abs(data.body(f"{obj}/base").xpos[1]) < 0.03


def test_a_second_push_the_same_way_starts_without_a_new_approach():
    model, data = build(robot_pose=(-CELL, 0.0, 0.0), objects={"bucket": (0.0, 0.0, 0.0)})
    pusher = make_controller("push", PREFIX)
    phases = []
    for k in (1, 2):
        pusher.set_goal(Push("bucket/base", k * CELL, 0.0, (1.0, 0.0)))
        phases.append([])
        run_tasks(model, data, [pusher], on_update=lambda d, seen=phases[-1]: seen.append(pusher.phase))
        assert pusher.done, pusher.failure_reason
    assert "approach" in phases[0] and "approach" not in phases[1]
    assert np.hypot(*(data.body("bucket/base").xpos[:2] - [2 * CELL, 0.0])) < QUARTER_CELL


@pytest.mark.parametrize("obj", OBJECT_NAMES)
def test_release_backs_straight_to_the_cell_centre_without_turning_or_moving_the_object(obj: str):
    """After delivery the robot reverses along the axis to `release`: no turn next to the object it left."""
    model, data = build(robot_pose=(-CELL, 0.0, 0.0), objects={obj: (0.0, 0.0, 0.0)})
    pusher = make_controller("push", PREFIX)
    pusher.set_goal(Push(f"{obj}/base", CELL, 0.0, (1.0, 0.0), release=(0.0, 0.0)))
    body, base = model.body(f"{obj}/base").id, model.body(PREFIX + "base").id
    released = []  # (robot x, robot yaw, object x, object y) during the release

    def log(d) -> None:
        if pusher.phase == "release":
            mat = d.xmat[base]
            released.append((d.xpos[base, 0], math.atan2(mat[3], mat[0]), *d.xpos[body, :2]))

    run_tasks(model, data, [pusher], on_update=log)
    assert pusher.done, pusher.failure_reason
    trace = np.array(released)
    # At contact the robot stood well past the centre of the cell it pushed from (0.06 m for the axe, whose
    # 0.30 m face rests on the bumper's wing tips; more for a face flush on its flat middle).
    assert trace[0, 0] > 0.05
    assert abs(data.xpos[base, 0]) <= pusher.gains.position_tolerance + 1e-3  # and ended on it
    assert abs(data.xpos[base, 1]) < 0.02
    assert np.abs(trace[:, 1]).max() < 0.05  # heading held: it backed off, it did not turn
    assert np.ptp(trace[:, 2]) < 0.003 and np.ptp(trace[:, 3]) < 0.003  # the object stayed put
    assert np.hypot(*(data.xpos[body, :2] - [CELL, 0.0])) <= pusher.push_gains.target_tolerance


def test_a_blocked_release_fails_naming_it_with_the_object_delivered():
    """A release point behind a wall: the robot backs into the wall, stalls, and says so; the push held."""
    model, data = build(robot_pose=(-CELL, 0.0, 0.0), objects={"axe": (0.0, 0.0, 0.0)},
                        walls={"wall": (-0.75, 0.0, 0.05, 0.5)})  # just behind the robot's start
    pusher = make_controller("push", PREFIX)
    pusher.set_goal(Push("axe/base", CELL, 0.0, (1.0, 0.0), release=(-1.0, 0.0)))
    result = run_tasks(model, data, [pusher])
    assert pusher.failed and "blocked" in pusher.failure_reason, pusher.failure_reason
    assert result.sim_time < pusher.push_gains.timeout
    assert np.hypot(*(data.body("axe/base").xpos[:2] - [CELL, 0.0])) <= pusher.push_gains.target_tolerance
