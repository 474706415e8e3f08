"""Trajectories: what happened at each step, with beliefs, as a JSON document with a schema version.

A step of a MuJoCo episode carries its typed `PhysicalStep`: what each robot was asked to do (`TaskRecord`),
how it ended, what was seen. `MujocoWorld.step` makes one per discrete step; the trajectory keeps it on its
`StepRecord` (``record.physical``) and writes it under ``steps[t]["physical"]`` (`PhysicalStep.to_dict`); the
physical report (`socialmdp.physical.report`) reads its fields. Cells are grid cell indices here and
``[row, col]`` pairs in the JSON. MuJoCo-free, so trajectories load without it; below the World interface
(`socialmdp.env`) and the bridge (`socialmdp.physical`), which both write them.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from socialmdp.atomic import write_json_atomic
from socialmdp.world.freezes import DEFAULT_K, Freeze
from socialmdp.world.grid import ACTIONS
from socialmdp.world.layout import AGENTS

if TYPE_CHECKING:
    from socialmdp.settings import Settings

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


SCHEMA_VERSION = 1


@dataclass
class StepRecord:
    """One discrete step.

    Attributes:
        t: Step index.
        cells: State before the actions, ``(yellow, red, *objects)``.
        actions: ``(yellow, red)`` action indices.
        beliefs: Per robot name, its posterior after seeing this step's actions: ``{"social":
            {goal: p}, "goal": {label: p}, "joint": [p per hypothesis]}`` (and ``"inert"``, the posterior
            that the other has stopped, when the planner entertains it), or None at level 0.
        seconds: Per robot, the seconds its decision took (graph building excluded).
        graph_seconds: Seconds spent building the shared state graph.
        graph_states: Size of that graph.
        physical: What MuJoCo made of the step (`socialmdp.trajectory.PhysicalStep`), None in the grid
            world.
    """

    t: int
    cells: tuple[int, ...]
    actions: tuple[int, int]
    beliefs: dict[str, dict | None]
    seconds: tuple[float, float]
    graph_seconds: float = 0.0
    graph_states: int = 0
    physical: PhysicalStep | None = None

    @classmethod
    def make(cls, t: int, cells, decision, agents, physical: PhysicalStep | None = None) -> StepRecord:
        """The record of step ``t``: ``decision`` (a `socialmdp.env.episode.Decision`) taken at ``cells``
        by ``agents`` (anything with ``name`` and ``belief``), after their beliefs were updated."""
        beliefs = {}
        for agent in agents:
            b = agent.belief
            beliefs[agent.name] = None if b is None else {
                "social": b.social_marginal(), "goal": b.goal_marginal(),
                "joint": [round(float(p), 10) for p in b.probs]}
            if b is not None and b.inert is not None:
                beliefs[agent.name]["inert"] = round(float(b.inert), 10)
        return cls(t, tuple(int(c) for c in cells), decision.actions, beliefs, decision.seconds,
                   decision.graph_seconds, decision.graph_states, physical)


@dataclass
class Trajectory:
    """A whole episode: the scenario, settings, and one `StepRecord` per step.

    In the JSON: ``config`` is the planner's `PlannerConfig` (every field), ``settings`` every setting
    (`socialmdp.settings.Settings.record`: planner, physics, render, seed and the episode length ``steps``,
    None for the scenario's), ``hypotheses`` the types the robots' beliefs range over, ``freezes`` the
    runs of at least ``k`` (``freeze_k``, default `socialmdp.world.freezes.DEFAULT_K`) steps in which a
    robot with an open, reachable goal got nowhere (`socialmdp.world.freezes`; robot, first step, length,
    kind: wait, pace or cycle; category: freeze, or blocking when the other robot holds conflict,
    competition or coercion).
    """

    scenario: dict[str, Any]
    config: dict[str, Any]
    seed: int
    layout_name: str
    layout_map: str
    entities: tuple[str, ...]
    hypotheses: list[str]
    steps: list[StepRecord] = field(default_factory=list)
    final_cells: tuple[int, ...] = ()
    width: int = 0
    settings: dict[str, Any] = field(default_factory=dict)
    freezes: list[Freeze] = field(default_factory=list)
    freeze_k: int = DEFAULT_K
    ended: str = "steps"
    layout_object_margin: int = 0

    @classmethod
    def start(cls, scenario, settings: Settings, agents: Sequence[Any]) -> Trajectory:
        """An empty trajectory of ``scenario`` under ``settings``; its hypotheses are those the agents'
        beliefs range over (the first agent with a belief; none when no agent keeps one)."""
        layout = scenario.layout
        config = settings.planner
        beliefs = [a.belief for a in agents if getattr(a, "belief", None) is not None]
        hyps = beliefs[0].hypotheses if beliefs else []
        return cls(
            scenario={"number": scenario.number, "name": scenario.name,
                      "yellow": {"goal": scenario.yellow.goal.label, "social": scenario.yellow.social.value,
                                 "level": scenario.levels[0]},
                      "red": {"goal": scenario.red.goal.label, "social": scenario.red.social.value,
                              "level": scenario.levels[1]},
                      "steps": scenario.steps},
            config=asdict(config),
            seed=settings.seed, layout_name=layout.name, layout_map=layout.render(),
            entities=layout.entity_names, hypotheses=[f"{h.goal.label}|{h.social.value}" for h in hyps],
            width=layout.width, settings=settings.record(), layout_object_margin=layout.object_margin)

    def rowcol(self, cell: int) -> list[int]:
        return list(divmod(int(cell), self.width))

    def to_dict(self, timings: bool = True) -> dict[str, Any]:
        steps = []
        for s in self.steps:
            d = {"t": s.t,
                 "cells": {name: self.rowcol(c) for name, c in zip(self.entities, s.cells)},
                 "actions": {name: ACTIONS[a] for name, a in zip(AGENTS, s.actions)},
                 "beliefs": s.beliefs, "graph_states": s.graph_states}
            if timings:
                d["seconds"] = {name: round(x, 6) for name, x in zip(AGENTS, s.seconds)}
                d["graph_seconds"] = round(s.graph_seconds, 6)
            if s.physical is not None:
                d["physical"] = s.physical.to_dict(self.entities, self.rowcol)
            steps.append(d)
        return {"schema_version": SCHEMA_VERSION, "scenario": self.scenario, "config": self.config,
                "settings": self.settings, "seed": self.seed,
                "layout": {"name": self.layout_name, "map": self.layout_map.splitlines(),
                           "object_margin": self.layout_object_margin},
                "entities": list(self.entities), "hypotheses": self.hypotheses, "steps": steps,
                "final_cells": {n: self.rowcol(c) for n, c in zip(self.entities, self.final_cells)},
                "ended": self.ended,
                "freezes": {"k": self.freeze_k, "runs": [f.to_dict() for f in self.freezes]}}

    def write(self, path: str | Path, timings: bool = True) -> Path:
        """Write the JSON atomically (temporary file in the same folder, then rename)."""
        return write_json_atomic(path, self.to_dict(timings))
