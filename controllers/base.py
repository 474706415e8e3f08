"""The robot-agnostic controller interface: a task in, clipped actuator commands out, a time budget."""

from __future__ import annotations

import abc
import enum
from collections.abc import Sequence

import mujoco
import numpy as np

from controllers.tasks import Hold, Task

DIVERGENCE_WARNINGS = (
    mujoco.mjtWarning.mjWARN_BADQACC,
    mujoco.mjtWarning.mjWARN_BADQPOS,
    mujoco.mjtWarning.mjWARN_BADQVEL,
)
"""MuJoCo warnings meaning the simulation diverged (MuJoCo then resets the data, and time goes back to 0)."""
_DIVERGENCE_INDEX = tuple(int(w) for w in DIVERGENCE_WARNINGS)


def diverged(data: mujoco.MjData) -> bool:
    """Whether MuJoCo has flagged a diverged state in `data.warning` since the data was made or reset."""
    counts = data.warning.number.tolist()  # one read of all warning counters: this runs at every update
    return any(counts[i] > 0 for i in _DIVERGENCE_INDEX)


class Status(enum.Enum):
    """Where a controller is with its current task."""

    IDLE = "idle"
    RUNNING = "running"
    DONE = "done"
    FAILED = "failed"


class Controller(abc.ABC):
    """Drives a fixed set of actuators, named by a robot prefix, toward one task at a time.

    Usage, at 50-100 Hz with MuJoCo stepped in between::

        ctrl.set_goal(GoTo(1.0, 0.5))
        while not (ctrl.done or ctrl.failed):
            data.ctrl[ctrl.actuator_ids(model)] = ctrl.compute(model, data)
            mujoco.mj_step(model, data, nstep=10)

    Every controller holds (`Hold`) by outputting its safe command. Subclasses implement `_bind` (resolve
    names to ids), `_start` (prepare a task) and `_command` (the control law) for their other tasks; the base
    class owns the task status, the time budget and the one clip to the actuators' ctrlrange.
    Once a task is done or failed the controller outputs its safe command (`_rest_command`) until the next.

    Attributes:
        robot_prefix: Prefix of every element of the robot in the compiled model, e.g. "yellow/".
        default_timeout: Simulated seconds a task may take when it does not set its own timeout.
    """

    supported_tasks: tuple[type, ...] = (Hold,)

    def __init__(self, robot_prefix: str, actuator_names: Sequence[str], default_timeout: float) -> None:
        """Creates an unbound controller.

        Args:
            robot_prefix: Prefix of the robot's elements in the compiled model ("" for a lone robot).
            actuator_names: Actuator names without the prefix, in the order `compute` returns them.
            default_timeout: Simulated seconds per task when the task has no timeout of its own.
        """
        if not actuator_names:
            raise ValueError("a controller must own at least one actuator")
        if not default_timeout > 0.0:
            raise ValueError(f"default_timeout must be positive, got {default_timeout!r}")
        self.robot_prefix = robot_prefix
        self._actuator_names = tuple(robot_prefix + name for name in actuator_names)
        self.default_timeout = float(default_timeout)
        self._model: mujoco.MjModel | None = None
        self._ids = np.zeros(0, dtype=int)
        self._lo = np.zeros(0)
        self._hi = np.zeros(0)
        self.reset()

    # ----------------------------------------------------------------------------------------- public API
    def reset(self) -> None:
        """Forgets the task and any progress; the controller is idle and outputs its safe command."""
        self._task: Task | None = None
        self._status = Status.IDLE
        self._start_time: float | None = None
        self._deadline = 0.0
        self.failure_reason = ""

    def set_goal(self, task: Task) -> None:
        """Starts a new task, replacing any current one.

        Args:
            task: One of `supported_tasks`.

        Raises:
            TypeError: If this controller does not handle the task's kind.
        """
        if not isinstance(task, self.supported_tasks):
            names = ", ".join(t.__name__ for t in self.supported_tasks)
            raise TypeError(f"{type(self).__name__} handles {names}, not {type(task).__name__}")
        self.reset()
        self._task = task
        self._status = Status.RUNNING
        timeout = getattr(task, "timeout", None)
        self._deadline = float(timeout) if timeout is not None else self._default_timeout(task)

    def compute(self, model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
        """Computes the command for this controller's actuators from the current state.

        Args:
            model: The compiled model holding the robot.
            data: Its current data (after `mj_forward` or `mj_step`).

        Returns:
            ctrl, shape (len(actuator_names),), in `actuator_names` order, within each actuator's ctrlrange.
        """
        self._bind_if_needed(model)
        if self._status is Status.RUNNING:
            self._advance(model, data)
        if self._status is Status.RUNNING and isinstance(self._task, Hold):
            if self._elapsed(data) >= self._task.duration:
                self._finish()
            raw = self._rest_command(model, data)
        elif self._status is Status.RUNNING:
            raw = self._command(model, data)
        else:
            raw = self._rest_command(model, data)
        return np.minimum(np.maximum(raw, self._lo), self._hi)  # np.clip, at a third of its call cost

    def actuator_ids(self, model: mujoco.MjModel) -> np.ndarray:
        """Indices into `data.ctrl` of the actuators `compute` drives, in its order; shape (n,)."""
        self._bind_if_needed(model)
        return self._ids.copy()

    @property
    def actuator_names(self) -> tuple[str, ...]:
        """Full (prefixed) names of the actuators this controller drives."""
        return self._actuator_names

    @property
    def task(self) -> Task | None:
        """The current task, or None when idle."""
        return self._task

    @property
    def time_budget(self) -> float:
        """Simulated seconds the current task may take before it fails."""
        return self._deadline

    @property
    def status(self) -> Status:
        """Idle, running, done or failed."""
        return self._status

    @property
    def done(self) -> bool:
        """True once the current task has been achieved."""
        return self._status is Status.DONE

    @property
    def failed(self) -> bool:
        """True once the task has been given up (time budget, stall, divergence); see failure_reason."""
        return self._status is Status.FAILED

    # ------------------------------------------------------------------------------------ for subclasses
    def _finish(self) -> None:
        """Marks the current task done."""
        self._status = Status.DONE

    def _fail(self, reason: str) -> None:
        """Marks the current task failed, keeping a human-readable reason."""
        self._status = Status.FAILED
        self.failure_reason = reason

    def _elapsed(self, data: mujoco.MjData) -> float:
        """Simulated seconds since the current task started."""
        return 0.0 if self._start_time is None else data.time - self._start_time

    def _default_timeout(self, task: Task) -> float:
        """Time budget of a task that sets none, simulated s (`default_timeout` unless overridden)."""
        return self.default_timeout

    def _bind(self, model: mujoco.MjModel) -> None:  # noqa: B027 - optional hook
        """Resolves the robot's other named elements (bodies, joints) in a newly seen model."""

    @abc.abstractmethod
    def _start(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        """Prepares the current (non-Hold) task at its first `compute` (the state is known only then)."""

    @abc.abstractmethod
    def _command(self, model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
        """Returns the unclipped command for a running non-Hold task; may call `_finish` or `_fail`."""

    @abc.abstractmethod
    def _rest_command(self, model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
        """Returns the safe command when idle, done or failed (e.g. zero wheel velocity)."""

    # ------------------------------------------------------------------------------------------ internals
    def _bind_if_needed(self, model: mujoco.MjModel) -> None:
        if self._model is model:
            return
        ids = []
        for name in self._actuator_names:
            try:
                ids.append(model.actuator(name).id)
            except KeyError:
                raise KeyError(f"{type(self).__name__}: the model has no actuator named {name!r}") from None
        self._ids = np.asarray(ids, dtype=int)
        limited = model.actuator_ctrllimited[self._ids].astype(bool)
        ranges = model.actuator_ctrlrange[self._ids]
        self._lo = np.where(limited, ranges[:, 0], -np.inf)
        self._hi = np.where(limited, ranges[:, 1], np.inf)
        self._bind(model)
        self._model = model

    def _advance(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        """Starts the task on first sight, and ends it as failed on divergence or an exhausted time budget."""
        if diverged(data):
            self._fail("simulation diverged (data.warning set)")
            return
        if self._start_time is None:
            self._start_time = float(data.time)
            if not isinstance(self._task, Hold):
                self._start(model, data)
            return
        if data.time < self._start_time:
            self._fail("simulation time went backwards (MuJoCo reset the data after a divergence)")
        elif self._elapsed(data) > self._deadline:
            self._fail(f"time budget of {self._deadline:.1f} s exhausted")
