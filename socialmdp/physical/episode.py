"""Closed-loop physical episodes: plan from the observed cells, drive MuJoCo, discretise, plan again.

Each discrete step of `run_physical`:

1. both robots `decide` (``socialmdp.simulate``) from the current *observed* discrete state;
2. `socialmdp.physical.bridge.tasks_for_step` turns each action into controller tasks;
3. `PhysicalWorld.execute` steps both controllers at a fixed control rate (MuJoCo stepped in between) until
   both task sequences are done or failed, or the step's time limit passes (a bounded loop on step counts,
   never on ``data.time``);
4. the scene is discretised back to cells (`observed_state`), the robots `observe` each other's actions, and
   that observed state is the next step's start.

A simulation that diverges (MuJoCo flags ``data.warning`` and resets the data) marks the step
(``extra["physical"]["diverged"]``), and the episode ends cleanly there: the reset data no longer shows the
episode, so the trajectory stops at the last good observed state and `PhysicalTrajectory.ended` says why.

Frames: `PhysicalWorld` calls ``on_frame(model, data, sim_time, step_index)`` at every ``1 / frame_fps``
seconds of simulated time, from the initial state at t = 0 on, across all steps (planning takes no
simulated time). Frame ``k`` is taken at physics step ``round(k / (frame_fps * timestep))``, so its time is
``k / frame_fps`` within half a physics step (1 ms at the 2 ms step); ``sim_time`` is that physics step's
exact time. Every frame's poses are kept in `PhysicalTrajectory.frames` (see there for the format).
"""

from __future__ import annotations

import functools
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, fields
from fractions import Fraction
from typing import Any

import mujoco
import numpy as np

from controllers import Controller, Status, diverged, make_controller
from socialmdp.physical.bridge import DEFAULT_HOLD_TIME, RobotTask, tasks_for_step
from socialmdp.physical.scene import DEFAULT_CELL_SIZE, Discretised, Scene, build_scene, discretise
from socialmdp.planning.agent import SocialAgent, make_agents
from socialmdp.planning.nested import PlannerConfig
from socialmdp.scenarios import Scenario
from socialmdp.simulate import decide, observe
from socialmdp.trajectory import StepRecord, Trajectory
from socialmdp.world.layout import AGENTS, Layout
from socialmdp.world.transition import step

DEFAULT_CONTROL_HZ = 50.0
"""Controller updates per simulated second."""
DEFAULT_STEP_TIME_LIMIT = 25.0
"""Simulated seconds one discrete step may take before its unfinished tasks end as ``timeout``."""
DEFAULT_FRAME_FPS = 30.0
"""Frames per simulated second handed to ``on_frame`` and recorded in `PhysicalTrajectory.frames`."""
CONTROLLER_KIND = "push"
"""Controller kind (``controllers.make_controller``) driving each robot: it handles Hold, GoTo and Push."""
DEFAULT_PLANNER_CONFIG = PlannerConfig()
"""Planner settings when none are given (frozen, so one shared instance is safe)."""
POSE_DECIMALS = 6
"""Decimals kept of recorded poses (metres, radians)."""

FrameCallback = Callable[[mujoco.MjModel, mujoco.MjData, float, int], None]
"""``on_frame(model, data, sim_time, step_index)``."""


def yaw_of(quat: Sequence[float]) -> float:
    """Heading about world z of a unit quaternion ``(w, x, y, z)``, radians in (-pi, pi]."""
    w, x, y, z = (float(q) for q in quat)
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def pose_snapshot(scene: Scene, data: mujoco.MjData) -> dict[str, list[float]]:
    """Planar pose ``[x, y, yaw]`` of every robot and object, keyed by entity name (layout order).

    Reads ``data.xpos`` and ``data.xquat`` of each ``<entity>/base`` (what a renderer shows), rounded to
    `POSE_DECIMALS`. Metres and radians, world frame (see `socialmdp.physical.scene`).
    """
    ids = _entity_body_ids(scene)
    xy = data.xpos[ids, :2]                                              # [E, 2]
    w, x, y, z = data.xquat[ids].T                                       # each [E]
    yaw = np.arctan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))  # as in `yaw_of`
    poses = np.round(np.column_stack([xy, yaw]), POSE_DECIMALS) + 0.0    # + 0.0: no "-0.0" in the JSON
    return dict(zip(scene.layout.entity_names, poses.tolist(), strict=True))


@functools.lru_cache(maxsize=16)
def _entity_body_ids(scene: Scene) -> np.ndarray:
    """Body ids ``[E]`` of the scene's robots and objects, in layout order (scenes hash by identity)."""
    return np.array([scene.model.body(scene.bodies[n]).id for n in scene.layout.entity_names])


def _valid_cell(layout: Layout, cell: int, taken: set[int]) -> bool:
    return not layout.walls[cell] and cell not in taken


def observed_state(scene: Scene, data: mujoco.MjData) -> tuple[tuple[int, ...], Discretised, tuple[str, ...]]:
    """The discrete state the robots see: `discretise`, made legal for the planner.

    The nearest-cell reading can put an entity on a wall cell or two entities in one cell (an object
    shoved half onto a robot's cell). The planner needs a legal state, so entities are placed in order of
    their distance from their nearest centre, most certain first, each in its nearest cell if that is floor
    and free, else in the nearest free floor cell to its position.

    Returns:
        ``(cells, discretised, repaired)``: the legal cells ``(yellow, red, *objects)``, the raw reading, and
        the names of entities moved off their nearest cell to make the state legal.
    """
    layout = scene.layout
    disc = discretise(scene, data)
    order = sorted(range(len(disc.cells)), key=lambda i: disc.offsets[i])
    cells = list(disc.cells)
    taken: set[int] = set()
    repaired = []
    for i in order:
        if not _valid_cell(layout, cells[i], taken):
            xy = data.body(scene.bodies[layout.entity_names[i]]).xpos[:2]
            dist = np.linalg.norm(scene.cell_centers - xy, axis=1)
            for cand in np.argsort(dist, kind="stable"):
                if _valid_cell(layout, int(cand), taken):
                    cells[i] = int(cand)
                    break
            repaired.append(layout.entity_names[i])
        taken.add(cells[i])
    return tuple(cells), disc, tuple(sorted(repaired, key=layout.entity_names.index))


@dataclass(frozen=True)
class TaskOutcome:
    """How one robot's tasks of one step ended.

    Attributes:
        outcome: ``"done"`` (every task done), ``"failed"`` (a controller gave up: stall, its own time
            budget, divergence) or ``"timeout"`` (still running when the step's time limit passed).
        reason: The controller's failure reason or the time limit, "" when done.
        task_index: Index of the task that ended the sequence (the last one when done).
        seconds: Simulated seconds until the sequence ended (the step's length for a timeout).
    """

    outcome: str
    reason: str
    task_index: int
    seconds: float


@dataclass(frozen=True)
class StepExecution:
    """One discrete step in MuJoCo.

    Attributes:
        outcomes: Per robot ``(yellow, red)``.
        sim_start: Simulated time at the step's start, seconds since the episode's start.
        sim_end: Simulated time at its end.
        control_steps: Controller updates made.
        diverged: Whether MuJoCo flagged a diverged state (the data has been reset).
    """

    outcomes: tuple[TaskOutcome, TaskOutcome]
    sim_start: float
    sim_end: float
    control_steps: int
    diverged: bool

    @property
    def hit_time_limit(self) -> bool:
        return any(o.outcome == "timeout" for o in self.outcomes)


class PhysicalWorld:
    """The MuJoCo side of an episode: one scene, its data, a controller per robot, and the frame clock.

    Attributes:
        scene: The scene.
        model: ``scene.model``.
        data: The simulation state, stepped in place.
        controllers: ``(yellow, red)`` controllers.
        control_steps: Physics steps per controller update.
        physics_steps: Physics steps made since the start (the clock; ``data.time`` resets on divergence).
        frames: Recorded frames, ``{"frame": k, "t": seconds, "step": index, "poses": pose_snapshot}``.
    """

    def __init__(self, scene: Scene, *, control_hz: float = DEFAULT_CONTROL_HZ,
                 frame_fps: float = DEFAULT_FRAME_FPS, on_frame: FrameCallback | None = None,
                 record_frames: bool = True) -> None:
        """Makes fresh data at the scene's initial pose and takes frame 0.

        Args:
            scene: The scene to simulate.
            control_hz: Controller updates per simulated second (rounded to whole physics steps).
            frame_fps: Frames per simulated second; 0 takes no frames.
            on_frame: Called with ``(model, data, sim_time, step_index)`` at each frame.
            record_frames: Keep each frame's poses in `frames`.

        Raises:
            ValueError: naming the value, for a non-positive control rate or a negative frame rate.
        """
        if not (math.isfinite(control_hz) and control_hz > 0):
            raise ValueError(f"control_hz={control_hz!r} must be a positive number")
        if not (math.isfinite(frame_fps) and frame_fps >= 0):
            raise ValueError(f"frame_fps={frame_fps!r} must be a number >= 0")
        self.scene = scene
        self.model = scene.model
        self.data = mujoco.MjData(self.model)
        self.timestep = float(self.model.opt.timestep)
        self.control_steps = max(1, round(1.0 / (control_hz * self.timestep)))
        self.controllers: tuple[Controller, Controller] = tuple(
            make_controller(CONTROLLER_KIND, f"{agent}/") for agent in AGENTS)
        self._ids = [c.actuator_ids(self.model) for c in self.controllers]
        self.on_frame = on_frame
        self.record_frames = record_frames
        self.frames: list[dict[str, Any]] = []
        self.frame_fps = float(frame_fps)
        dt = Fraction(self.timestep).limit_denominator(10**9)
        fps = Fraction(frame_fps).limit_denominator(10**6)
        self._steps_per_frame = None if frame_fps == 0 else 1 / (fps * dt)
        self.physics_steps = 0
        self._frame = 0
        self._next_frame_step = 0
        mujoco.mj_forward(self.model, self.data)
        self._maybe_frame(step_index=0)

    @property
    def sim_time(self) -> float:
        """Simulated seconds since the start (physics steps x timestep)."""
        return self.physics_steps * self.timestep

    def _frame_step(self, k: int) -> int:
        """Physics step of frame ``k``: ``round(k * steps_per_frame)``, halves rounded up, exactly."""
        return math.floor(k * self._steps_per_frame + Fraction(1, 2))

    def _maybe_frame(self, step_index: int) -> None:
        if self._steps_per_frame is None or self.physics_steps != self._next_frame_step:
            return
        t = self.sim_time
        if self.record_frames:
            self.frames.append({"frame": self._frame, "t": round(t, 9), "step": step_index,
                                "poses": pose_snapshot(self.scene, self.data)})
        if self.on_frame is not None:
            self.on_frame(self.model, self.data, t, step_index)
        self._frame += 1
        self._next_frame_step = self._frame_step(self._frame)

    def advance(self, nsteps: int, step_index: int) -> bool:
        """Steps MuJoCo ``nsteps`` physics steps, stopping at frame times; returns True if it diverged.

        A diverged state makes MuJoCo reset the data, so ``data.time`` falls behind the step count: that
        cheap test runs after every stretch (before a frame could show the reset data), and
        `controllers.diverged` (``data.warning``) once per call.
        """
        target = self.physics_steps + nsteps
        while self.physics_steps < target:
            stop = target if self._steps_per_frame is None else min(target, self._next_frame_step)
            mujoco.mj_step(self.model, self.data, nstep=stop - self.physics_steps)
            self.physics_steps = stop
            if self.data.time < (stop - 0.5) * self.timestep:
                return True
            self._maybe_frame(step_index)
        return diverged(self.data)

    def execute(self, robot_tasks: Sequence[RobotTask], time_limit: float, step_index: int) -> StepExecution:
        """Runs each robot's task sequence until both end or ``time_limit`` simulated seconds pass.

        Args:
            robot_tasks: ``(yellow, red)`` from `socialmdp.physical.bridge.tasks_for_step`.
            time_limit: Simulated seconds the step may take.
            step_index: Discrete step index, passed on to ``on_frame``.

        Returns:
            Per robot outcome, the step's time span and whether the simulation diverged.
        """
        if not (math.isfinite(time_limit) and time_limit > 0):
            raise ValueError(f"time_limit={time_limit!r} must be a positive number of seconds")
        start_steps = self.physics_steps
        max_updates = math.ceil(time_limit / (self.control_steps * self.timestep) - 1e-9)
        index = [0, 0]
        ended: list[TaskOutcome | None] = [None, None]
        for k, rt in enumerate(robot_tasks):
            self.controllers[k].set_goal(rt.tasks[0])
        updates = 0
        has_diverged = False

        def seconds() -> float:
            return (self.physics_steps - start_steps) * self.timestep

        def settle(start_next: bool) -> None:
            """End the sequences whose controller is done with the last task or failed; start next tasks."""
            for k, (ctrl, rt) in enumerate(zip(self.controllers, robot_tasks, strict=True)):
                if ended[k] is not None:
                    continue
                if ctrl.status is Status.DONE and index[k] + 1 < len(rt.tasks):
                    if start_next:
                        index[k] += 1
                        ctrl.set_goal(rt.tasks[index[k]])
                elif ctrl.status is Status.DONE:
                    ended[k] = TaskOutcome("done", "", index[k], seconds())
                elif ctrl.status is Status.FAILED:
                    ended[k] = TaskOutcome("failed", ctrl.failure_reason, index[k], seconds())

        while updates < max_updates:
            settle(start_next=True)
            if all(e is not None for e in ended):
                break
            for ctrl, ids in zip(self.controllers, self._ids, strict=True):
                self.data.ctrl[ids] = ctrl.compute(self.model, self.data)
            updates += 1
            if self.advance(self.control_steps, step_index):
                has_diverged = True
                break
        if not has_diverged:
            settle(start_next=False)  # a task that ended in the last update before the limit
        for k in range(2):
            if ended[k] is not None:
                continue
            if has_diverged:
                ended[k] = TaskOutcome("failed", "simulation diverged (data.warning set)", index[k],
                                       seconds())
            else:
                ended[k] = TaskOutcome("timeout", f"step time limit of {time_limit:g} s reached",
                                       index[k], seconds())
        for ctrl, ids in zip(self.controllers, self._ids, strict=True):  # rest until the next step
            ctrl.reset()
            self.data.ctrl[ids] = ctrl.compute(self.model, self.data)
        return StepExecution((ended[0], ended[1]), start_steps * self.timestep, self.sim_time, updates,
                             has_diverged)


@dataclass
class PhysicalTrajectory(Trajectory):
    """A `Trajectory` of a physical episode, with its frames, settings and report.

    In the JSON (`to_dict`), on top of the discrete fields:

    - ``steps[t]["physical"]``: per step, ``intended`` (what ``step()`` predicts from the observed start)
      and ``observed`` cells (``{entity: [row, col]}``), ``matches``, ``diverged_entities``, the raw
      reading's ``uncertain`` entities and ``offsets`` (cells), ``repaired`` entities (moved to make the
      state legal), per robot ``tasks`` (``kind``, ``action``, ``feasible``, ``note``, ``pushed``,
      ``outcome`` done/failed/timeout, ``reason``, ``task_index``, ``seconds``), ``sim_time``
      ``[start, end]``, ``hit_time_limit``, ``diverged`` and ``poses`` at the step's end
      (``{entity: [x, y, yaw]}``).
    - ``physical``: the settings (cell size, timestep, control rate, frame rate, time limit, policies),
      how the episode ``ended`` (``"steps"`` or ``"diverged"``) and its total ``sim_time``; with timings,
      also ``wall_seconds`` per step of the physics loop (planning excluded).
    - ``frames``: one entry per frame, ``{"frame": k, "t": sim seconds, "step": discrete step index,
      "poses": {entity: [x, y, yaw]}}``, evenly spaced at ``1 / frame_fps``.
    - ``physical_report``: `socialmdp.physical.report.physical_report` of the episode.

    Attributes:
        frames: The frames, as above.
        physical: The settings and end state, as above.
        physical_report: The report (None until made).
        wall_seconds: Per step, wall seconds of the physics loop (not in the JSON without timings).
        ended: ``"steps"`` (ran every step) or ``"diverged"``.
    """

    frames: list[dict[str, Any]] = field(default_factory=list)
    physical: dict[str, Any] = field(default_factory=dict)
    physical_report: dict[str, Any] | None = None
    wall_seconds: list[float] = field(default_factory=list)
    ended: str = "steps"

    def to_dict(self, timings: bool = True) -> dict[str, Any]:
        d = super().to_dict(timings)
        physical = dict(self.physical, ended=self.ended)
        if timings:
            physical["wall_seconds"] = [round(s, 6) for s in self.wall_seconds]
        d["physical"] = physical
        d["frames"] = self.frames
        d["physical_report"] = self.physical_report
        return d


def _rowcols(layout: Layout, cells: Sequence[int]) -> dict[str, list[int]]:
    return {name: list(layout.rowcol(c)) for name, c in zip(layout.entity_names, cells, strict=True)}


def _step_extra(layout: Layout, tasks: Sequence[RobotTask], execution: StepExecution,
                intended: tuple[int, ...], observed: tuple[int, ...] | None, disc: Discretised | None,
                repaired: tuple[str, ...], poses: dict[str, list[float]] | None) -> dict[str, Any]:
    """The ``extra["physical"]`` record of one step (see `PhysicalTrajectory`)."""
    robots = {}
    for rt, out in zip(tasks, execution.outcomes, strict=True):
        robots[rt.robot] = {"kind": rt.kind, "action": rt.action_name, "feasible": rt.feasible,
                            "note": rt.note, "pushed": rt.pushed,
                            "object_target": None if rt.object_target_cell is None
                            else list(layout.rowcol(rt.object_target_cell)),
                            "outcome": out.outcome, "reason": out.reason, "task_index": out.task_index,
                            "seconds": round(out.seconds, 6)}
    rec: dict[str, Any] = {
        "intended": _rowcols(layout, intended),
        "observed": None if observed is None else _rowcols(layout, observed),
        "matches": observed is not None and tuple(observed) == tuple(intended),
        "diverged_entities": [] if observed is None else
        [n for n, a, b in zip(layout.entity_names, intended, observed, strict=True) if a != b],
        "uncertain": [] if disc is None else list(disc.uncertain),
        "offsets": {} if disc is None else
        {n: round(o, 4) for n, o in zip(layout.entity_names, disc.offsets, strict=True)},
        "repaired": list(repaired),
        "tasks": robots,
        "sim_time": [round(execution.sim_start, 6), round(execution.sim_end, 6)],
        "hit_time_limit": execution.hit_time_limit,
        "diverged": execution.diverged,
        "poses": poses,
    }
    return rec


def run_physical(
    scenario: Scenario,
    config: PlannerConfig = DEFAULT_PLANNER_CONFIG,
    seed: int = 0,
    steps: int | None = None,
    on_step: Callable[[StepRecord], None] | None = None,
    *,
    cell_size: float = DEFAULT_CELL_SIZE,
    control_hz: float = DEFAULT_CONTROL_HZ,
    step_time_limit: float = DEFAULT_STEP_TIME_LIMIT,
    frame_fps: float = DEFAULT_FRAME_FPS,
    on_frame: FrameCallback | None = None,
    agents: tuple[SocialAgent, SocialAgent] | None = None,
    infeasible: str = "hold",
    hold_time: float = DEFAULT_HOLD_TIME,
    compare_discrete: bool = True,
) -> PhysicalTrajectory:
    """Run a scenario in closed loop through MuJoCo (see the module docstring).

    Args:
        scenario: What to run.
        config: Planner settings.
        seed: Seeds both robots' generators (MuJoCo itself is deterministic).
        steps: Episode length in discrete steps (default: the scenario's).
        on_step: Called with each finished step's `StepRecord` (its ``extra["physical"]`` filled).
        cell_size: Edge of a grid cell, metres.
        control_hz: Controller updates per simulated second.
        step_time_limit: Simulated seconds a discrete step may take; unfinished tasks end as ``timeout``.
        frame_fps: Frames per simulated second for ``on_frame`` and `PhysicalTrajectory.frames`; 0 for none.
        on_frame: ``on_frame(model, data, sim_time, step_index)`` at every frame, from t = 0 on.
        agents: Robots to use instead of the scenario's defaults (then no discrete comparison is run, since
            the same robots cannot start afresh).
        infeasible: ``"hold"`` or ``"attempt"``: what a robot does with a move the discrete rules say fails
            (`socialmdp.physical.bridge`).
        hold_time: Simulated seconds a ``noop`` stands still.
        compare_discrete: Also run `run_discrete` with the same seed for the report's goal comparison.

    Returns:
        The `PhysicalTrajectory`, with its ``physical_report``.
    """
    from socialmdp.physical.report import physical_report
    from socialmdp.simulate import run_discrete

    layout = scenario.layout
    fresh_agents = agents is None
    if agents is None:
        agents = make_agents(layout, scenario.yellow, scenario.red, scenario.levels, config, seed)
    scene = build_scene(layout, cell_size)
    world = PhysicalWorld(scene, control_hz=control_hz, frame_fps=frame_fps, on_frame=on_frame)
    base = Trajectory.start(scenario, config, seed)
    traj = PhysicalTrajectory(**{f.name: getattr(base, f.name) for f in fields(base)})
    traj.physical = {"cell_size": scene.cell_size, "timestep": world.timestep,
                     "control_hz": 1.0 / (world.control_steps * world.timestep),
                     "frame_fps": world.frame_fps, "step_time_limit": float(step_time_limit),
                     "hold_time": float(hold_time), "infeasible": infeasible,
                     "controller": CONTROLLER_KIND}
    traj.frames = world.frames
    cells, _, _ = observed_state(scene, world.data)
    n_steps = scenario.steps if steps is None else steps
    for t in range(n_steps):
        decision = decide(agents, layout, cells, config)
        intended = step(layout, cells, decision.actions)
        tasks = tasks_for_step(scene, cells, decision.actions, infeasible=infeasible, hold_time=hold_time)
        wall = time.perf_counter()
        execution = world.execute(tasks, step_time_limit, t)
        traj.wall_seconds.append(time.perf_counter() - wall)
        if execution.diverged:
            observed, disc, repaired, poses = None, None, (), None
        else:
            observed, disc, repaired = observed_state(scene, world.data)
            poses = pose_snapshot(scene, world.data)
        observe(agents, decision.actions)
        record = StepRecord.make(t, cells, decision, agents)
        record.extra["physical"] = _step_extra(layout, tasks, execution, intended, observed, disc, repaired,
                                               poses)
        traj.steps.append(record)
        if on_step is not None:
            on_step(record)
        if observed is None:
            traj.ended = "diverged"
            break
        cells = observed
    traj.final_cells = cells
    traj.physical["sim_time"] = round(world.sim_time, 6)
    discrete = None
    if compare_discrete and fresh_agents:
        discrete = run_discrete(scenario, config, seed=seed, steps=n_steps)
    traj.physical_report = physical_report(traj, scenario, discrete)
    return traj
