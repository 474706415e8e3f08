"""Typed per-step records of a MuJoCo step: what each robot was asked to do, how it ended, what was seen.

`MujocoWorld.step` makes one `PhysicalStep` per discrete step; the trajectory keeps it on its `StepRecord`
(``record.physical``) and writes it under ``steps[t]["physical"]`` (`PhysicalStep.to_dict`); the physical
report (`socialmdp.physical.report`) reads its fields. Cells are grid cell indices here and ``[row, col]``
pairs in the JSON. MuJoCo-free, so trajectories load without it.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

RowCol = Callable[[int], list[int]]
"""``rowcol(cell) -> [row, col]``."""


@dataclass(frozen=True)
class TaskRecord:
    """One robot's part of a step.

    Attributes:
        robot: ``"yellow"`` or ``"red"``.
        kind: ``"hold"``, ``"goto"`` or ``"push"``: the kind of its main task.
        action: Discrete action name.
        feasible: Whether the discrete transition carries the action out.
        note: Why the task is what it is (e.g. "held: move into a wall").
        pushed: Name of the object pushed (or tried), else None.
        object_target: Cell the pushed object should end in, for a feasible push; else None.
        outcome: ``"done"``, ``"failed"`` or ``"timeout"``.
        reason: The controller's failure reason or the time limit, "" when done.
        task_index: Index of the task that ended the sequence.
        seconds: Simulated seconds until the sequence ended.
        retry: How many times in a row this command from these cells had failed before (0: first try).
    """

    robot: str
    kind: str
    action: str
    feasible: bool
    note: str
    pushed: str | None
    object_target: int | None
    outcome: str
    reason: str
    task_index: int
    seconds: float
    retry: int = 0

    def to_dict(self, rowcol: RowCol) -> dict[str, Any]:
        return {"kind": self.kind, "action": self.action, "feasible": self.feasible, "note": self.note,
                "pushed": self.pushed,
                "object_target": None if self.object_target is None else rowcol(self.object_target),
                "outcome": self.outcome, "reason": self.reason, "task_index": self.task_index,
                "seconds": round(self.seconds, 6), "retry": self.retry}


@dataclass(frozen=True)
class PhysicalStep:
    """One discrete step carried out in MuJoCo.

    Attributes:
        intended: Cells ``(yellow, red, *objects)`` that the discrete transition predicts from the start.
        observed: Cells read back from MuJoCo (made legal), or None when the simulation diverged.
        uncertain: Entities whose raw reading lay far from a cell centre or on a wall.
        offsets: Per entity, distance of its raw reading from the nearest cell centre, in cells (empty when
            diverged).
        repaired: Entities moved off their nearest cell to make the state legal.
        tasks: ``(yellow, red)`` task records.
        sim_time: ``(start, end)`` simulated seconds of the step.
        hit_time_limit: Whether a task was still running when the step's time limit passed.
        diverged: Whether MuJoCo flagged a diverged state.
        poses: ``{entity: (x, y, yaw)}`` at the step's end, or None when diverged.
        wall_seconds: Wall seconds of the physics loop (planning excluded).
        faults: Physics faults at the step's end, ``(kind, entity, detail)`` each
            (`socialmdp.physical.faults`: ``"flipped"``, ``"stuck"``, ``"out_of_grid"``).
    """

    intended: tuple[int, ...]
    observed: tuple[int, ...] | None
    uncertain: tuple[str, ...]
    offsets: tuple[float, ...]
    repaired: tuple[str, ...]
    tasks: tuple[TaskRecord, TaskRecord]
    sim_time: tuple[float, float]
    hit_time_limit: bool
    diverged: bool
    poses: dict[str, list[float]] | None
    wall_seconds: float = 0.0
    faults: tuple[tuple[str, str, str], ...] = ()

    @property
    def matches(self) -> bool:
        """Whether MuJoCo ended the step where the discrete transition predicts."""
        return self.observed is not None and self.observed == self.intended

    def diverged_entities(self, entities: Sequence[str]) -> list[str]:
        """Names of the entities observed elsewhere than intended."""
        if self.observed is None:
            return []
        return [n for n, a, b in zip(entities, self.intended, self.observed, strict=True) if a != b]

    def task(self, robot: str) -> TaskRecord:
        """The task record of ``robot``."""
        return next(t for t in self.tasks if t.robot == robot)

    def to_dict(self, entities: Sequence[str], rowcol: RowCol) -> dict[str, Any]:
        """The JSON form (``steps[t]["physical"]`` of a trajectory)."""
        def cells(c: Sequence[int] | None) -> dict[str, list[int]] | None:
            return None if c is None else {n: rowcol(x) for n, x in zip(entities, c, strict=True)}

        return {
            "intended": cells(self.intended),
            "observed": cells(self.observed),
            "matches": self.matches,
            "diverged_entities": self.diverged_entities(entities),
            "uncertain": list(self.uncertain),
            "offsets": {n: round(o, 4) for n, o in zip(entities, self.offsets, strict=True)} if self.offsets
            else {},
            "repaired": list(self.repaired),
            "tasks": {t.robot: t.to_dict(rowcol) for t in self.tasks},
            "sim_time": [round(self.sim_time[0], 6), round(self.sim_time[1], 6)],
            "hit_time_limit": self.hit_time_limit,
            "diverged": self.diverged,
            "poses": self.poses,
            "faults": [{"kind": k, "entity": e, "detail": d} for k, e, d in self.faults],
        }
