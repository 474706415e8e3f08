"""`MujocoWorld`: the MuJoCo world as a PettingZoo parallel environment (scene, controllers, bridge, cells).

Each step: the robot kind's bridge turns both actions into controller tasks, `PhysicalWorld.execute` drives
MuJoCo until both finish or the step's time limit passes, and the scene is read back to legal cells
(`socialmdp.physical.episode.observed_state`), which are the observation. ``infos[agent]["poses"]`` holds
every robot's and object's ``[x, y, yaw]`` at the step's end; `last_physical` the step's typed
`socialmdp.trajectory.PhysicalStep`. A diverged simulation terminates the episode (the last good cells
stay). The robot kind and controller come from ``settings.physics.robot`` (`socialmdp.env.robots`).

Recovery (`socialmdp.physical.bridge`, module docstring): a failed or timed-out command is reported in its
step's record, the next decision is taken from the observed cells, and `Retries` makes sure that a command
that failed from the same cells is never re-issued unchanged (re-centred first, or held). Physics faults
(`socialmdp.physical.faults`: a robot flipped or stuck, an object off the grid) are detected at every step's
end and recorded with the step and the entity; a faulty robot holds from then on until the fault clears.
The episode goes on in every case except a diverged simulation.
"""

from __future__ import annotations

# ruff: noqa: I001  (gl must be imported before mujoco: it chooses MUJOCO_GL for render())
from socialmdp.video import gl  # noqa: F401

import time
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from socialmdp.env.episode import Policy, Recorder, run_episode
from socialmdp.env.recorders import PhysicalReportRecorder, TrajectoryRecorder
from socialmdp.env.robots import controller_kind, robot_kind
from socialmdp.env.world import SocialWorld
from socialmdp.physical.bridge import Recovery, Retries
from socialmdp.physical.episode import Frame, PhysicalTrajectory, PhysicalWorld, observed_state, pose_snapshot
from socialmdp.physical.faults import ROBOT_FAULTS, detect_faults
from socialmdp.planning.agent import SocialAgent, make_agents
from socialmdp.scenarios import Scenario
from socialmdp.settings import DEFAULT_SETTINGS, Settings
from socialmdp.env.grid_world import run_discrete
from socialmdp.trajectory import PhysicalStep, StepRecord, TaskRecord
from socialmdp.video.render import FrameRenderer
from socialmdp.world.layout import AGENTS
from socialmdp.world.transition import step


class MujocoWorld(SocialWorld):
    """The closed-loop physical world (see the module docstring and `socialmdp.env.world`).

    Attributes:
        scene: The compiled scene (built once; every reset makes fresh data).
        engine: The `PhysicalWorld` of the current episode (None before the first reset).
    """

    def __init__(self, scenario: Scenario, settings: Settings = DEFAULT_SETTINGS,
                 render_mode: str | None = None) -> None:
        super().__init__(scenario, settings, render_mode)
        kind = robot_kind(settings.physics.robot)
        self._kind = kind
        self._controller = controller_kind(settings.physics.robot)
        self.scene = kind.build_scene(self.layout, settings.physics)
        self.engine: PhysicalWorld | None = None
        self._renderer = None

    def _on_frame(self, frame: Frame) -> None:
        for listener in self.frame_listeners:
            listener(frame)

    def _start(self) -> tuple[int, ...]:
        physics = self.settings.physics
        self.engine = PhysicalWorld(self.scene, control_hz=physics.control_hz,
                                    frame_fps=self.settings.frame_fps, on_frame=self._on_frame,
                                    controller=self._controller)
        self._retries = Retries()
        self._disabled = (False, False)
        cells, _, _ = observed_state(self.scene, self.engine.data)
        return cells

    def _infos(self) -> dict[str, dict[str, Any]]:
        poses = None if self.engine is None or self.ended == "diverged" else \
            pose_snapshot(self.scene, self.engine.data)
        return {a: {"t": self.t, "poses": poses} for a in self.agents}

    def _transition(self, cells: tuple[int, ...], actions: tuple[int, int]) -> tuple[int, ...] | None:
        physics = self.settings.physics
        intended = step(self.layout, cells, actions)
        retries = self._retries.for_step(cells, actions)
        recovery = Recovery(retries, self._disabled)
        tasks = self._kind.tasks_for_step(self.scene, cells, actions, physics, recovery)
        wall = time.perf_counter()
        execution = self.engine.execute(tasks, physics.step_time_limit, self.t)
        wall = time.perf_counter() - wall
        faults = ()
        if execution.diverged:
            observed, disc, repaired, poses = None, None, (), None
        else:
            observed, disc, repaired = observed_state(self.scene, self.engine.data)
            poses = pose_snapshot(self.scene, self.engine.data)
            faults = detect_faults(self.scene, self.engine.data)
        self._retries.update(cells, actions, tuple(out.outcome for out in execution.outcomes))
        self._disabled = tuple(any(f.entity == robot and f.kind in ROBOT_FAULTS for f in faults)
                               for robot in AGENTS)
        records = tuple(
            TaskRecord(rt.robot, rt.kind, rt.action_name, rt.feasible, rt.note, rt.pushed,
                       rt.object_target_cell,
                       out.outcome, out.reason, out.task_index, out.seconds, retry)
            for rt, out, retry in zip(tasks, execution.outcomes, retries, strict=True))
        self.last_physical = PhysicalStep(
            intended=intended, observed=observed,
            uncertain=() if disc is None else tuple(disc.uncertain),
            offsets=() if disc is None else tuple(float(o) for o in disc.offsets),
            repaired=tuple(repaired), tasks=(records[0], records[1]),
            sim_time=(execution.sim_start, execution.sim_end), hit_time_limit=execution.hit_time_limit,
            diverged=execution.diverged, poses=poses, wall_seconds=wall,
            faults=tuple((f.kind, f.entity, f.detail) for f in faults))
        return observed

    def physical_record(self) -> dict[str, Any]:
        """The physical settings a trajectory records (``PhysicalTrajectory.physical``)."""
        engine = self.engine
        physics = self.settings.physics
        timestep = float(self.scene.model.opt.timestep)
        control_steps = max(1, round(1.0 / (physics.control_hz * timestep)))
        return {"cell_size": self.scene.cell_size, "timestep": timestep,
                "control_hz": 1.0 / (control_steps * timestep),
                "frame_fps": float(self.settings.frame_fps) if engine is None else engine.frame_fps,
                "step_time_limit": float(physics.step_time_limit), "hold_time": float(physics.hold_time),
                "infeasible": physics.infeasible, "robot": self._kind.name, "controller": self._controller}

    @property
    def frames(self) -> list[dict[str, Any]]:
        return [] if self.engine is None else self.engine.frames

    @property
    def sim_time(self) -> float:
        return 0.0 if self.engine is None else self.engine.sim_time

    def render(self) -> np.ndarray | None:
        """An RGB image ``[height, width, 3]`` of the simulation now, with ``settings.render``'s camera."""
        if self.render_mode is None or self.engine is None:
            return None
        if self._renderer is None:
            r = self.settings.render
            self._renderer = FrameRenderer(self.scene.model, width=r.width, height=r.height, camera=r.camera,
                                           preset=r.preset)
        return self._renderer.render(self.engine.data)

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None


def run_physical(scenario: Scenario, settings: Settings = DEFAULT_SETTINGS, *,
                 on_step: Callable[[StepRecord], None] | None = None,
                 agents: Sequence[SocialAgent | Policy] | None = None,
                 recorders: Sequence[Recorder] = ()) -> PhysicalTrajectory:
    """Runs a scenario in closed loop through MuJoCo: `socialmdp.env.run_episode` in a `MujocoWorld`.

    Args:
        scenario: What to run.
        settings: Planner, physics (``settings.physics``: cell size, control rate, time limit, infeasible
            moves, hold time, robot kind and controller, frames, the discrete comparison), frame rate
            (``settings.render.fps``), seed and episode length.
        on_step: Called with each finished step's `StepRecord` (its ``physical`` record filled).
        agents: Robots to use instead of the scenario's defaults (then no discrete comparison is run, since
            the same robots cannot start afresh).
        recorders: More recorders (e.g. a video), after the trajectory's and the report's.

    Returns:
        The `PhysicalTrajectory`, with its ``physical_report``.
    """
    world = MujocoWorld(scenario, settings)  # checks the robot kind and builds the scene first
    fresh = agents is None
    if agents is None:
        agents = make_agents(scenario.layout, scenario.yellow, scenario.red, scenario.levels,
                             settings.planner, settings.seed)
    discrete = run_discrete(scenario, settings) if settings.physics.compare_discrete and fresh else None
    trajectory = TrajectoryRecorder(on_step)
    run_episode(scenario, agents, world, (trajectory, PhysicalReportRecorder(trajectory, discrete),
                                          *recorders))
    return trajectory.trajectory
