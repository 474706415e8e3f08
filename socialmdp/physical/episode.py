"""The MuJoCo side of a closed-loop episode: the step executor, the frame clock, the physical trajectory.

`socialmdp.env.MujocoWorld` carries each discrete step out with a `PhysicalWorld` here:

1. `socialmdp.physical.bridge.tasks_for_step` (through the robot kind) turns each action into controller
   tasks;
2. `PhysicalWorld.execute` steps both controllers at a fixed control rate (MuJoCo stepped in between) until
   both task sequences are done or failed, or the step's time limit passes (a bounded loop on step counts,
   never on ``data.time``);
3. the scene is discretised back to cells (`observed_state`), which is the next step's start.

The episode loop itself is `socialmdp.env.run_episode`; `socialmdp.env.mujoco_world.run_physical` is a short
way to call it in a `socialmdp.env.MujocoWorld`.

A simulation that diverges (MuJoCo flags ``data.warning`` and resets the data) marks the step
(``PhysicalStep.diverged``), and the episode ends cleanly there: the reset data no longer shows the
episode, so the trajectory stops at the last good observed state and `PhysicalTrajectory.ended` says why.

Frames: `PhysicalWorld` calls ``on_frame(frame)`` with a `Frame` (model, data, frame index, simulated time,
discrete step index) at every ``1 / frame_fps`` seconds of simulated time, from the initial state at t = 0
on, across all steps (planning takes no simulated time). Frame ``k`` is taken at physics step
``round(k / (frame_fps * timestep))``, so its time is ``k / frame_fps`` within half a physics step (2 ms at
the 4 ms step); ``Frame.time`` is that physics step's exact time. Every frame's poses are kept in
`PhysicalTrajectory.frames` (see there for the format).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, fields
from fractions import Fraction
from typing import Any

import mujoco
import numpy as np

from controllers import Controller, Status, diverged, make_controller
from socialmdp.physical.bridge import RobotTask
from socialmdp.physical.defaults import DEFAULT_CONTROL_HZ, DEFAULT_FRAME_FPS
from socialmdp.physical.scene import Discretised, Scene, discretise
from socialmdp.trajectory import Trajectory
from socialmdp.world.layout import AGENTS, Layout

DEFAULT_CONTROLLER = "push"
"""Controller kind (``controllers.make_controller``) of a `PhysicalWorld` made without one."""
POSE_DECIMALS = 6
"""Decimals kept of recorded poses (metres, radians)."""


@dataclass(frozen=True)
class Frame:
    """One frame of a MuJoCo episode, as handed to ``on_frame`` (and to recorders' ``on_frame``).

    Attributes:
        model: The compiled model.
        data: The simulation state at the frame (read it, do not change it).
        index: Frame number, from 0 at the episode's start.
        time: Simulated seconds since the start (``index / fps`` within half a physics step).
        step: Index of the discrete step under way (0 for the initial frame).
    """

    model: mujoco.MjModel
    data: mujoco.MjData
    index: int
    time: float
    step: int


FrameCallback = Callable[[Frame], None]
"""``on_frame(frame)``."""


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
    poses = planar_poses(data.xpos[ids, :2], data.xquat[ids]).tolist()
    return dict(zip(scene.layout.entity_names, poses, strict=True))


def planar_poses(xy: np.ndarray, quat: np.ndarray) -> np.ndarray:
    """``[..., 3]`` poses ``[x, y, yaw]`` from positions ``[..., 2]`` and unit quaternions ``[..., 4]``.

    ``yaw = atan2(2 (w z + x y), 1 - 2 (y^2 + z^2))`` as in `yaw_of`; rounded to `POSE_DECIMALS`.
    """
    w, x, y, z = np.moveaxis(quat, -1, 0)                                # each [...]
    yaw = np.arctan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
    poses = np.concatenate([xy, yaw[..., None]], axis=-1)
    return np.round(poses, POSE_DECIMALS) + 0.0                          # + 0.0: no "-0.0" in the JSON


@functools.lru_cache(maxsize=16)
def _entity_body_ids(scene: Scene) -> np.ndarray:
    """Body ids ``[E]`` of the scene's robots and objects, in layout order (scenes hash by identity)."""
    return np.array([scene.model.body(scene.bodies[n]).id for n in scene.layout.entity_names])


def _valid_cell(layout: Layout, cell: int, taken: set[int]) -> bool:
    """Free and not taken: ``layout`` the robots' (`Layout`) or the objects' (`Layout.object_layout`)."""
    return not layout.blocked_mask[cell] and cell not in taken


def observed_state(scene: Scene, data: mujoco.MjData) -> tuple[tuple[int, ...], Discretised, tuple[str, ...]]:
    """The discrete state the robots see: `discretise`, made legal for the planner.

    The nearest-cell reading can put an entity on a blocked cell (a wall or a landmark) or two entities in
    one cell (an object shoved half onto a robot's cell). The planner needs a legal state, so entities are
    placed in order of their distance from their nearest centre, most certain first, each in its nearest
    cell if that is free and not taken, else in the nearest such cell to its position.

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
        moves_on = layout if i < len(AGENTS) else layout.object_layout      # objects off their margin
        if not _valid_cell(moves_on, cells[i], taken):
            xy = data.body(scene.bodies[layout.entity_names[i]]).xpos[:2]
            dist = np.linalg.norm(scene.cell_centers - xy, axis=1)
            for cand in np.argsort(dist, kind="stable"):
                if _valid_cell(moves_on, int(cand), taken):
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
                 record_frames: bool = True, controller: str = DEFAULT_CONTROLLER) -> None:
        """Makes fresh data at the scene's initial pose and takes frame 0.

        Args:
            scene: The scene to simulate.
            control_hz: Controller updates per simulated second (rounded to whole physics steps).
            frame_fps: Frames per simulated second; 0 takes no frames.
            on_frame: Called with a `Frame` at each frame.
            record_frames: Keep each frame's poses in `frames`.
            controller: ``controllers.make_controller`` kind of both robots' controllers.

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
            make_controller(controller, f"{agent}/") for agent in AGENTS)
        self.controller = controller
        self._ids = [c.actuator_ids(self.model) for c in self.controllers]
        self.on_frame = on_frame
        self.record_frames = record_frames
        self._frames: list[dict[str, Any]] = []
        self._raw_frames: list[tuple[int, float, int, np.ndarray, np.ndarray]] = []  # not yet in _frames
        self.frame_fps = float(frame_fps)
        dt = Fraction(self.timestep).limit_denominator(10**9)
        fps = Fraction(frame_fps).limit_denominator(10**6)
        per_frame = None if frame_fps == 0 else 1 / (fps * dt)  # physics steps per frame, exactly
        self._steps_per_frame = None if per_frame is None else (per_frame.numerator, per_frame.denominator)
        self.physics_steps = 0
        self._frame = 0
        self._next_frame_step = 0
        mujoco.mj_forward(self.model, self.data)
        self._maybe_frame(step_index=0)

    @property
    def frames(self) -> list[dict[str, Any]]:
        """Recorded frames, ``{"frame": k, "t": seconds, "step": index, "poses": pose_snapshot}``.

        A frame only copies its bodies' positions and quaternions (this runs 30 times per simulated
        second); they become poses here, all frames at once, with `planar_poses` as `pose_snapshot` does.
        """
        if self._raw_frames:
            raw, self._raw_frames = self._raw_frames, []
            poses = planar_poses(np.stack([r[3] for r in raw]), np.stack([r[4] for r in raw])).tolist()
            names = self.scene.layout.entity_names
            self._frames += [{"frame": k, "t": t, "step": step, "poses": dict(zip(names, p, strict=True))}
                             for (k, t, step, _, _), p in zip(raw, poses, strict=True)]
        return self._frames

    @property
    def sim_time(self) -> float:
        """Simulated seconds since the start (physics steps x timestep)."""
        return self.physics_steps * self.timestep

    def _frame_step(self, k: int) -> int:
        """Physics step of frame ``k``: ``round(k * steps_per_frame)``, halves rounded up, exactly.

        With ``steps_per_frame = p / q``: ``floor(k p / q + 1/2) = (2 k p + q) // (2 q)``, in integers.
        """
        p, q = self._steps_per_frame
        return (2 * k * p + q) // (2 * q)

    def _maybe_frame(self, step_index: int) -> None:
        if self._steps_per_frame is None or self.physics_steps != self._next_frame_step:
            return
        t = self.sim_time
        if self.record_frames:
            ids = _entity_body_ids(self.scene)
            self._raw_frames.append((self._frame, round(t, 9), step_index, self.data.xpos[ids, :2],
                                     self.data.xquat[ids]))  # fancy indexing copies
        if self.on_frame is not None:
            self.on_frame(Frame(self.model, self.data, self._frame, t, step_index))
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

    - ``steps[t]["physical"]``: per step (`socialmdp.trajectory.PhysicalStep.to_dict`), ``intended``
      (what ``step()`` predicts from the observed start)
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

    @classmethod
    def extend(cls, base: Trajectory, physical: dict[str, Any]) -> PhysicalTrajectory:
        """A physical trajectory with ``base``'s fields and the physical settings ``physical``."""
        return cls(**{f.name: getattr(base, f.name) for f in fields(base)}, physical=dict(physical))

    def to_dict(self, timings: bool = True) -> dict[str, Any]:
        d = super().to_dict(timings)
        physical = dict(self.physical, ended=self.ended)
        if timings:
            physical["wall_seconds"] = [round(s, 6) for s in self.wall_seconds]
        d["physical"] = physical
        d["frames"] = self.frames
        d["physical_report"] = self.physical_report
        return d
