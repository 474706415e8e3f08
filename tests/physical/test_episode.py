"""Closed-loop physical episodes: bounded steps, failed tasks, replanning, frames, divergence, determinism."""

import copy
from dataclasses import replace

import mujoco
import numpy as np
import pytest

from socialmdp.env.episode import Recorder
from socialmdp.env.mujoco_world import run_physical
from socialmdp.physical.bridge import tasks_for_step
from socialmdp.physical.episode import PhysicalWorld, observed_state, pose_snapshot
from socialmdp.physical.report import goal_reached, physical_report, summary
from socialmdp.physical.scene import build_scene
from socialmdp.planning.agent import make_agents
from socialmdp.planning.nested import PlannerConfig
from socialmdp.rewards import AgentType, PhysicalGoal
from socialmdp.scenarios import Scenario
from socialmdp.settings import PhysicsSettings, Settings
from socialmdp.world.grid import ACTIONS, NOOP, RIGHT, UP
from socialmdp.world.layout import parse_layout

CONFIG = PlannerConfig(horizon=4)


def settings(seed: int = 0, frames: bool = True, **physics) -> Settings:
    return Settings(planner=CONFIG, physics=PhysicsSettings(frames=frames, **physics), seed=seed)

# Yellow stands left of the axe, which touches the east boundary: pushing right cannot succeed. (The log
# is there so that the construction site is reachable by some object, as a layout requires.)
WALL_MAP = """
....T
...YA
RL...
C....
"""
# Yellow stands left of the axe with the tree two cells beyond: a level-0 yellow pushes at once.
PUSH_MAP = """
.....
YA.T.
....R
C....
"""

# Yellow one push from bringing the axe beside the tree; red too far to get in the way.
GOAL_MAP = """
.....
YA.T.
.....
C...R
"""


def scenario_of(text: str, name: str, steps: int) -> Scenario:
    layout = parse_layout(text, name=name)
    return Scenario(0, name, layout, AgentType(PhysicalGoal("tree", "axe")),
                    AgentType(PhysicalGoal("construction_site", "axe")), levels=(0, 0), steps=steps)


class ScriptedAgent:
    """A robot whose first actions are given; after them it plans as the wrapped `SocialAgent` does."""

    def __init__(self, agent, script):
        self.agent, self.script = agent, list(script)

    @property
    def name(self):
        return self.agent.name

    @property
    def belief(self):
        return self.agent.belief

    def act(self, situation):
        planner = situation.planner(self.agent.config)
        if self.script:
            self.agent.act(planner)  # plans and keeps the prediction observe() scores against
            return self.script.pop(0)
        return self.agent.act(planner)

    def observe(self, other_action):
        self.agent.observe(other_action)


def test_a_push_into_the_boundary_fails_within_the_step_and_the_robots_replan():
    sc = scenario_of(WALL_MAP, "wall", steps=2)
    inner = make_agents(sc.layout, sc.yellow, sc.red, sc.levels, CONFIG, seed=0)
    agents = (ScriptedAgent(inner[0], [RIGHT]), ScriptedAgent(inner[1], [NOOP]))
    limit = 15.0
    traj = run_physical(sc, settings(frames=False, infeasible="attempt", step_time_limit=limit),
                        agents=agents)
    assert len(traj.steps) == 2 and traj.ended == "steps"
    first = traj.to_dict()["steps"][0]["physical"]
    yellow = first["tasks"]["yellow"]
    assert yellow["kind"] == "push" and not yellow["feasible"]
    assert yellow["outcome"] == "failed", yellow  # the controller gave up: not a timeout of the step
    assert yellow["reason"] and yellow["seconds"] < limit
    assert first["sim_time"][1] - first["sim_time"][0] < limit
    assert not first["hit_time_limit"]
    assert first["observed"]["axe"] == [1, 4]  # the axe stayed against the wall
    # Closed loop: step 1 starts from what step 0 observed, and its actions come from planning there.
    assert traj.steps[1].cells == tuple(sc.layout.cell(*first["observed"][n]) for n in sc.layout.entity_names)
    assert not agents[0].script  # step 1's actions came from the planner
    blocked = traj.physical_report["blocked_pushes"]
    assert [(b["t"], b["robot"], b["result"]) for b in blocked] == [(0, "yellow", "stayed")]
    assert "blocked push at step 0: yellow" in summary(traj.physical_report)
    assert traj.physical_report["totals"]["held_moves"] == 0


def test_by_default_a_move_the_rules_say_fails_is_held_and_counted():
    sc = scenario_of(WALL_MAP, "wall", steps=1)
    inner = make_agents(sc.layout, sc.yellow, sc.red, sc.levels, CONFIG, seed=0)
    agents = (ScriptedAgent(inner[0], [RIGHT]), ScriptedAgent(inner[1], [NOOP]))
    traj = run_physical(sc, settings(frames=False), agents=agents)
    yellow = traj.steps[0].physical.task("yellow")
    assert (yellow.kind, yellow.outcome, yellow.note) == (
        "hold", "done", "held: push of the axe into off the grid")
    assert traj.physical_report["totals"]["held_moves"] == 1
    assert traj.physical_report["blocked_pushes"] == [] and traj.steps[0].physical.matches


def test_a_step_that_runs_out_of_time_ends_as_timeout_at_the_limit():
    scene = build_scene(parse_layout(PUSH_MAP, name="push"))
    world = PhysicalWorld(scene, frame_fps=0)
    cells = scene.layout.initial_cells()
    tasks = tasks_for_step(scene, cells, (RIGHT, UP))
    execution = world.execute(tasks, time_limit=0.5, step_index=0)
    assert [o.outcome for o in execution.outcomes] == ["timeout", "timeout"]
    assert execution.hit_time_limit and "0.5 s" in execution.outcomes[0].reason
    assert execution.sim_end == pytest.approx(0.5, abs=world.control_steps * world.timestep)
    assert not execution.diverged


@pytest.mark.parametrize("fps", [30.0, 25.0])
def test_on_frame_is_called_at_evenly_spaced_sim_times_across_steps(fps):
    scene = build_scene(parse_layout(PUSH_MAP, name="push"))
    calls = []
    world = PhysicalWorld(scene, frame_fps=fps,
                          on_frame=lambda f: calls.append((f.time, f.step, float(f.data.time),
                                                           f.model is scene.model)))
    assert calls == [(0.0, 0, 0.0, True)]  # the initial frame
    cells = scene.layout.initial_cells()
    world.execute(tasks_for_step(scene, cells, (NOOP, NOOP), hold_time=1.0), time_limit=5.0, step_index=0)
    world.execute(tasks_for_step(scene, cells, (NOOP, UP)), time_limit=1.3, step_index=1)
    times = np.array([c[0] for c in calls])
    dt = world.timestep
    assert world.sim_time - 1 / fps - dt / 2 <= times[-1] <= world.sim_time  # no frame missing at the end
    k = np.arange(len(times))
    assert np.all(np.abs(times - k / fps) <= dt / 2 + 1e-12)  # on the ideal clock to half a physics step
    assert np.all(np.abs(np.diff(times) - 1 / fps) <= dt + 1e-12)
    assert np.allclose(times, [c[2] for c in calls])  # the data is at that time
    steps = [c[1] for c in calls]
    assert steps == sorted(steps) and set(steps) == {0, 1}
    assert [f["t"] for f in world.frames] == pytest.approx(list(times))
    assert world.frames[-1]["poses"].keys() == set(scene.layout.entity_names)


def test_recorded_frames_hold_the_poses_a_snapshot_gives_at_that_frame_read_at_any_time():
    scene = build_scene(parse_layout(PUSH_MAP, name="push"))
    snapshots = []
    world = PhysicalWorld(scene, on_frame=lambda f: snapshots.append(pose_snapshot(scene, f.data)))
    cells = scene.layout.initial_cells()
    world.execute(tasks_for_step(scene, cells, (NOOP, UP)), time_limit=1.0, step_index=0)
    early = [dict(f) for f in world.frames]  # read mid-episode: poses made from the raw copies so far
    world.execute(tasks_for_step(scene, cells, (UP, NOOP)), time_limit=1.0, step_index=1)
    frames = world.frames
    assert len(frames) == len(snapshots) > len(early) > 1
    assert frames[:len(early)] == early
    assert [f["poses"] for f in frames] == snapshots
    assert snapshots[0] != snapshots[-1]  # the robots moved: the copies are not views of the live data


def test_a_diverging_simulation_ends_the_episode_cleanly():
    sc = scenario_of(PUSH_MAP, "push", steps=3)

    class BlowUp(Recorder):
        def on_frame(self, frame):
            if frame.step == 1 and frame.time > 0:
                frame.data.qvel[:] = np.nan  # MuJoCo flags this as a bad state at the next step and resets

    traj = run_physical(sc, settings(compare_discrete=False), recorders=(BlowUp(),))
    assert traj.ended == "diverged" and len(traj.steps) == 2
    last = traj.to_dict()["steps"][1]["physical"]
    assert last["diverged"] and last["observed"] is None
    assert {o["outcome"] for o in last["tasks"].values()} <= {"failed", "done"}
    assert traj.final_cells == traj.steps[1].cells  # the last good observed state
    assert traj.physical_report["totals"]["diverged_step"] == 1
    assert max(f["step"] for f in traj.frames) == 1


def test_same_seed_same_trajectory():
    sc = scenario_of(PUSH_MAP, "push", steps=3)
    frames = []

    class Sums(Recorder):
        def on_frame(self, frame):
            frames.append(qpos_sum(frame.data))

    one = run_physical(sc, settings(seed=3), recorders=(Sums(),))
    two = run_physical(sc, settings(seed=3))
    assert one.to_dict(timings=False) == two.to_dict(timings=False)
    first = one.to_dict()["steps"][0]["physical"]
    assert ACTIONS[one.steps[0].actions[0]] == "right" and first["tasks"]["yellow"]["kind"] == "push"
    assert one.physical_report["pushes"][0]["result"] == "delivered"
    assert one.frames[0]["t"] == 0.0 and len(frames) == len(one.frames)
    d = one.to_dict(timings=False)
    assert d["frames"] and d["physical_report"] and d["physical"]["ended"] == "steps"
    assert d["steps"][0]["physical"]["poses"].keys() == set(sc.layout.entity_names)


def qpos_sum(data: mujoco.MjData) -> float:
    return float(data.qpos.sum())


def test_observed_state_makes_an_illegal_reading_legal():
    layout = parse_layout(WALL_MAP.replace("RL...", "RL#.."), name="walled")
    scene = build_scene(layout)
    data = mujoco.MjData(scene.model)
    mujoco.mj_forward(scene.model, data)
    wall = layout.cell(2, 2)
    x, y = scene.cell_centers[wall]
    qadr = scene.model.joint("axe/root").qposadr[0]
    data.qpos[qadr:qadr + 2] = (x + 0.05, y + 0.02)  # the axe read back on the wall cell
    mujoco.mj_forward(scene.model, data)
    cells, disc, repaired = observed_state(scene, data)
    assert disc.cells[2] == wall and layout.objects == ("axe", "log") and "axe" in disc.uncertain
    assert repaired == ("axe",)
    assert cells[2] != wall and not layout.walls[cells[2]] and len(set(cells)) == len(cells)
    assert cells[2] == layout.cell(2, 3)  # the free floor cell nearest the axe's position
    assert pose_snapshot(scene, data)["axe"][:2] == pytest.approx([x + 0.05, y + 0.02])


def test_observed_state_takes_an_entity_off_a_landmark_cell():
    layout = parse_layout(WALL_MAP, name="landmark")
    scene = build_scene(layout)
    data = mujoco.MjData(scene.model)
    mujoco.mj_forward(scene.model, data)
    tree = layout.landmark_cell("tree")  # (0, 4), above the axe
    x, y = scene.cell_centers[tree]
    qadr = scene.model.joint("axe/root").qposadr[0]
    data.qpos[qadr:qadr + 2] = (x - 0.06, y)  # the axe read back on the tree's cell, a little to its west
    mujoco.mj_forward(scene.model, data)
    cells, disc, repaired = observed_state(scene, data)
    assert disc.cells[2] == tree and "axe" in disc.uncertain and repaired == ("axe",)
    assert cells[2] == layout.cell(0, 3)  # the free cell nearest the axe's position
    assert not layout.blocked_mask[list(cells)].any() and len(set(cells)) == len(cells)


def test_report_goals_in_both_runs_and_push_results():
    sc = scenario_of(GOAL_MAP, "goal", steps=2)
    traj = run_physical(sc, settings(seed=3, frames=False))
    report = traj.physical_report
    assert [(p["t"], p["robot"], p["from"], p["intended"], p["result"]) for p in report["pushes"]] == [
        (0, "yellow", [1, 1], [1, 2], "delivered")]
    goal = report["goals"]["yellow"]
    assert goal["goal"] == "axe->tree"
    assert goal["physical"] == {"reached": True, "first_step": 0, "at_end": True}
    assert goal["discrete"] == goal["physical"]
    assert report["goals"]["red"]["physical"]["reached"] is False
    text = summary(report)
    assert "yellow goal axe->tree: physical reached after step 0; discrete reached after step 0" in text

    def with_axe_observed_at(cell):
        wrong = copy.deepcopy(traj)
        p = wrong.steps[0].physical
        observed = list(p.observed)
        observed[sc.layout.entity_names.index("axe")] = sc.layout.cell(*cell)
        wrong.steps[0].physical = replace(p, observed=tuple(observed))
        return physical_report(wrong, sc)

    partial = with_axe_observed_at([2, 2])
    assert partial["pushes"][0]["result"] == "partial"
    assert partial["divergences"] == [{"t": 0, "entities": {"axe": {"intended": [1, 2], "observed": [2, 2]}}}]
    assert partial["totals"]["match_rate"] == 0.5 and partial["totals"]["push_success_rate"] == 0.0
    assert "partial push at step 0: yellow pushed the axe from (1, 1) toward (1, 2)" in summary(partial)
    assert with_axe_observed_at([1, 1])["pushes"][0]["result"] == "failed"


def test_a_goal_is_reached_when_every_object_it_names_stands_beside_its_landmark():
    layout = parse_layout(".C...\n.....\nYAL.R\n...B.\n....T", name="beside")
    site, tree = PhysicalGoal.of_landmark("construction_site"), PhysicalGoal.of_landmark("tree")
    start = layout.initial_cells()  # yellow, red, axe, log, bucket

    def cells(**moved):
        out = list(start)
        for name, (r, c) in moved.items():
            out[layout.entity_names.index(name)] = layout.cell(r, c)
        return tuple(out)

    assert not goal_reached(layout, site, 0, start)
    assert not goal_reached(layout, site, 0, cells(axe=(1, 1)))  # the axe beside, the log not yet
    assert goal_reached(layout, site, 0, cells(axe=(1, 1), log=(0, 2)))
    assert not goal_reached(layout, site, 0, cells(axe=(1, 1), log=(1, 2)))  # diagonal is not beside
    assert goal_reached(layout, tree, 1, cells(bucket=(3, 4)))
    assert goal_reached(layout, PhysicalGoal("tree"), 1, cells(red=(4, 3)))  # a reach goal: the robot
    assert not goal_reached(layout, PhysicalGoal("tree"), 0, cells(red=(4, 3)))
