"""Recovery and physics faults inside `MujocoWorld`: failures are reported, never re-issued unchanged, and
the episode goes on; a flipped robot or an object over the boundary is reported with its step and entity."""

import math

import mujoco
import pytest

from socialmdp.env.mujoco_world import MujocoWorld
from socialmdp.scenarios import paper_scenario
from socialmdp.settings import PhysicsSettings, Settings
from socialmdp.world.grid import NOOP, RIGHT, UP
from socialmdp.world.layout import parse_layout

MAP = """
.......
.YA...T
.....B.
R.L...C
"""
SETTINGS = Settings(physics=PhysicsSettings(frames=False, compare_discrete=False, step_time_limit=12.0),
                    steps=8)


@pytest.fixture
def world():
    w = MujocoWorld(paper_scenario(1, parse_layout(MAP, name="recovery")), SETTINGS)
    w.reset()
    yield w
    w.close()


def _play(world, actions):
    steps = []
    for a in actions:
        world.step({"yellow": a[0], "red": a[1]})
        steps.append(world.last_physical)
    return steps


def _make_axe_immovable(model) -> None:
    """40 times the axe's mass: sliding it takes ~160 N (friction 0.5), the wheels give 24, so a push
    stalls. (A friction of 20 instead made its pyramidal contacts sink the axe through the floor, sooner
    the faster the robot pushed.)"""
    axe = model.body("axe/base").id
    model.body_mass[axe] *= 40
    model.body_inertia[axe] *= 40
    mujoco.mj_setConst(model, mujoco.MjData(model))         # the derived masses the solver uses


def test_a_failed_push_is_retried_changed_then_held_and_the_episode_goes_on(world):
    model, data = world.scene.model, world.engine.data
    _make_axe_immovable(model)
    steps = _play(world, [(RIGHT, UP)] + [(RIGHT, NOOP)] * 4)
    yellow = [s.task("yellow") for s in steps]
    # Step 1 starts from other cells (red moved up), so it is a first try; then retries from one state.
    assert [t.outcome for t in yellow] == ["failed", "failed", "failed", "done", "failed"]
    assert [t.retry for t in yellow] == [0, 0, 1, 2, 3]  # a hold for retry 2 does not reset the count
    assert "retry 1: re-centred first" in yellow[2].note and yellow[3].note.startswith("held: retry 2")
    assert yellow[3].kind == "hold" and yellow[4].kind == "push"
    assert yellow[0].reason and "has not moved" in yellow[0].reason
    assert steps[0].task("red").outcome == "done" and steps[0].observed[1] == steps[0].intended[1]
    assert all(s.observed is not None for s in steps) and not world.ended == "diverged"
    assert abs(data.qpos[model.joint("axe/root").qposadr[0] + 2]) < 0.01   # still standing on the floor


def test_faults_are_reported_with_step_and_entity_and_a_flipped_robot_holds(world):
    _play(world, [(NOOP, NOOP)])
    data, model = world.engine.data, world.scene.model
    adr = model.joint("red/root").qposadr[0]
    data.qpos[adr + 2:adr + 7] = [0.16, math.cos(math.pi / 4), math.sin(math.pi / 4), 0.0, 0.0]  # on its side
    log = model.joint("log/root").qposadr[0]
    data.qpos[log:log + 2] = [2.0, -0.75]  # beyond the east boundary wall
    steps = _play(world, [(NOOP, UP), (NOOP, UP)])
    kinds = {(k, e) for k, e, _ in steps[0].faults}
    assert {("flipped", "red"), ("out_of_grid", "log")} <= kinds
    held = steps[1].task("red")
    assert held.kind == "hold" and held.note == "held: robot disabled by a physics fault"
    assert steps[1].sim_time[1] - steps[1].sim_time[0] < 5.0  # no time limit spent on a disabled robot


class Scripted:
    """A `socialmdp.env.episode.Policy` playing a fixed list of actions (then no-ops)."""

    def __init__(self, name: str, actions: list[int]) -> None:
        self.name, self.belief, self._actions = name, None, list(actions)

    def act(self, situation) -> int:
        return self._actions[situation.t] if situation.t < len(self._actions) else NOOP

    def observe(self, other_action: int) -> None:
        pass


def test_the_report_lists_each_failed_command_with_what_came_next_and_the_faults():
    from socialmdp.env.episode import run_episode
    from socialmdp.env.recorders import PhysicalReportRecorder, TrajectoryRecorder
    from socialmdp.physical.report import summary

    scenario = paper_scenario(1, parse_layout(MAP, name="recovery"))
    world = MujocoWorld(scenario, Settings(physics=SETTINGS.physics, steps=4))
    _make_axe_immovable(world.scene.model)
    trajectory = TrajectoryRecorder()
    run_episode(scenario, (Scripted("yellow", [RIGHT] * 4), Scripted("red", [])), world,
                (trajectory, PhysicalReportRecorder(trajectory)))
    report = trajectory.trajectory.physical_report
    # steps 0 and 1 fail, step 2 holds (retry 2), step 3 fails again; red only waits
    assert [(r["t"], r["robot"]) for r in report["recoveries"]] == [(0, "yellow"), (1, "yellow"),
                                                                     (3, "yellow")]
    assert report["totals"]["reissued_unchanged"] == 0 and report["totals"]["failed_commands"] == 3
    assert report["recoveries"][0]["next"]["retry"] == 1 and report["recoveries"][-1]["next"] is None
    assert "failed command at step 0: yellow right; next: right (push (retry 1: re-centred first))" in \
        summary(report)
    world.close()
