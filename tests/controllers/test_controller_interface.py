"""The controller interface: factory, tasks, clipping, time budget, divergence, and no Social MDP imports."""

from __future__ import annotations

import ast
import math
from pathlib import Path

import mujoco
import numpy as np
import pytest
from controller_scenes import PREFIX, REPO, run_recording

from controllers import (
    CONTROLLER_KINDS,
    GoTo,
    Hold,
    Push,
    PushPrimitive,
    Status,
    WaypointTracker,
    load_gains,
    make_controller,
    run_tasks,
)
from controllers.diffdrive import DiffDriveController


def test_factory_builds_every_kind():
    assert isinstance(make_controller("waypoint", PREFIX), WaypointTracker)
    assert isinstance(make_controller("push", PREFIX), PushPrimitive)
    assert set(CONTROLLER_KINDS) == {"waypoint", "push", "arm"}


def test_factory_rejects_an_unknown_kind_by_name():
    with pytest.raises(ValueError, match="'hovercraft'"):
        make_controller("hovercraft", PREFIX)


def test_factory_rejects_an_unknown_gain_by_name():
    with pytest.raises(ValueError, match="warp_factor"):
        make_controller("push", PREFIX, warp_factor=9.0)


def test_factory_applies_overrides_to_the_right_table():
    tracker = make_controller("waypoint", PREFIX, max_speed=0.1)
    pusher = make_controller("push", PREFIX, push_speed=0.07, max_speed=0.2, timeout=5.0)
    assert tracker.gains.max_speed == 0.1
    assert pusher.push_gains.push_speed == 0.07 and pusher.gains.max_speed == 0.2
    assert pusher.push_gains.timeout == 5.0  # [push] wins over [waypoint] for a shared name
    assert pusher.gains.timeout == load_gains()["waypoint"]["timeout"]


def test_gains_file_with_unknown_or_missing_key_is_rejected(tmp_path: Path):
    gains = load_gains()
    lines = ["[waypoint]", *(f"{k} = {v}" for k, v in gains["waypoint"].items()), "bogus_gain = 1.0"]
    extra = tmp_path / "extra.toml"
    extra.write_text("\n".join(lines))
    with pytest.raises(ValueError, match="bogus_gain"):
        make_controller("waypoint", PREFIX, gains_file=extra)
    short = tmp_path / "short.toml"
    short.write_text("\n".join(line for line in lines[:-1] if not line.startswith("k_heading")))
    with pytest.raises(ValueError, match="k_heading"):
        make_controller("waypoint", PREFIX, gains_file=short)


def test_tasks_are_validated_and_frozen():
    push = Push("axe/base", 1.0, 0.0, (2.0, 0.0))
    assert push.axis == (1.0, 0.0)
    assert hash(push) == hash(Push("axe/base", 1.0, 0.0, (1.0, 0.0)))
    with pytest.raises(ValueError, match="axis"):
        Push("axe/base", 1.0, 0.0, (0.0, 0.0))
    assert Push("axe/base", 1.0, 0.0, (1.0, 0.0), release=(0, 1)).release == (0.0, 1.0)
    with pytest.raises(ValueError, match="release x"):
        Push("axe/base", 1.0, 0.0, (1.0, 0.0), release=(math.inf, 0.0))
    with pytest.raises(ValueError, match="release must be"):
        Push("axe/base", 1.0, 0.0, (1.0, 0.0), release=(0.0,))
    with pytest.raises(ValueError, match="x"):
        GoTo(math.nan, 0.0)
    with pytest.raises(ValueError, match="timeout"):
        GoTo(0.0, 0.0, timeout=-1.0)
    with pytest.raises(ValueError, match="duration"):
        Hold(-0.5)
    with pytest.raises(AttributeError):
        push.body = "log/base"  # type: ignore[misc]


def test_unsupported_task_is_refused():
    with pytest.raises(TypeError, match="Push"):
        make_controller("waypoint", PREFIX).set_goal(Push("axe/base", 1.0, 0.0, (1.0, 0.0)))


def test_unknown_robot_prefix_fails_loudly(scene):
    model, data = scene()
    with pytest.raises(KeyError, match="blue/left_wheel"):
        make_controller("waypoint", "blue/").compute(model, data)


def test_hold_keeps_the_robot_still_and_ends(scene):
    model, data = scene(robot_pose=(0.0, 0.0, 0.3))
    tracker = make_controller("waypoint", PREFIX)
    tracker.set_goal(Hold(duration=1.0))
    result = run_tasks(model, data, [tracker])
    assert tracker.done and 1.0 <= result.sim_time < 1.1
    assert np.allclose(data.body(PREFIX + "base").xpos[:2], 0.0, atol=2e-3)


class _Overdrive(DiffDriveController):
    """Asks for ten times the wheels' range, to see the base class clip it."""

    supported_tasks = (Hold, GoTo)

    def _command(self, model, data):
        return np.array([10.0, -10.0]) * model.actuator_ctrlrange[self.actuator_ids(model), 1]


def test_ctrl_is_clipped_to_ctrlrange_in_the_base_class(scene):
    model, data = scene()
    ctrl = _Overdrive(PREFIX, make_controller("waypoint", PREFIX).gains)
    ctrl.set_goal(GoTo(1.0, 0.0))
    ranges = model.actuator_ctrlrange[ctrl.actuator_ids(model)]
    assert np.all(ranges[:, 1] > 0)
    out = ctrl.compute(model, data)  # first call starts the task
    out = ctrl.compute(model, data)
    np.testing.assert_array_equal(out, [ranges[0, 1], ranges[1, 0]])


def test_commands_stay_within_ctrlrange_while_pushing(scene):
    model, data = scene(robot_pose=(-0.5, 0.0, 2.0), objects={"log": (0.0, 0.0, 0.0)})
    pusher = make_controller("push", PREFIX, max_speed=5.0, max_turn_rate=50.0)  # asks beyond the wheels
    pusher.set_goal(Push("log/base", 0.5, 0.0, (1.0, 0.0)))
    _, sent = run_recording(model, data, pusher)
    ranges = model.actuator_ctrlrange[pusher.actuator_ids(model)]
    assert sent.shape[0] > 10
    assert np.all(sent >= ranges[:, 0]) and np.all(sent <= ranges[:, 1])
    assert np.abs(sent).max() == pytest.approx(ranges[:, 1].max())  # the limits were actually reached


def test_unreachable_goal_fails_within_its_time_budget(scene):
    model, data = scene(walls={"wall": (0.5, 0.0, 0.05, 1.0)})
    tracker = make_controller("waypoint", PREFIX)
    tracker.set_goal(GoTo(1.0, 0.0, timeout=3.0))
    result = run_tasks(model, data, [tracker], max_time=30.0)
    assert tracker.failed and "time budget" in tracker.failure_reason
    assert 3.0 <= result.sim_time <= 3.1


def test_divergence_fails_the_task(scene):
    model, data = scene()
    tracker = make_controller("waypoint", PREFIX)
    tracker.set_goal(GoTo(1.0, 0.0))
    tracker.compute(model, data)
    data.qvel[:] = np.nan
    mujoco.mj_step(model, data)  # MuJoCo flags the bad state and resets the data
    assert data.warning[mujoco.mjtWarning.mjWARN_BADQVEL].number > 0
    tracker.compute(model, data)
    assert tracker.status is Status.FAILED and "diverged" in tracker.failure_reason


def _imported_modules(path: Path) -> set[str]:
    tree = ast.parse(path.read_text(), filename=str(path))
    names: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names.add(node.module)
    return names


def test_import_reader_sees_socialmdp_imports(tmp_path: Path):
    bad = tmp_path / "bad.py"
    bad.write_text("import os\nif True:\n    from socialmdp.world import grid\n")
    assert any(name.split(".")[0] == "socialmdp" for name in _imported_modules(bad))


def test_controllers_never_import_socialmdp():
    files = sorted((REPO / "controllers").rglob("*.py"))
    assert len(files) >= 5
    offenders = {
        str(f.relative_to(REPO)): sorted(n for n in _imported_modules(f) if n.split(".")[0] == "socialmdp")
        for f in files
    }
    assert not {f: n for f, n in offenders.items() if n}
