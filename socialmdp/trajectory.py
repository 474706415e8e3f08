"""Trajectories: what happened at each step, with beliefs, as a JSON document with a schema version."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from socialmdp.atomic import write_json_atomic
from socialmdp.env.records import PhysicalStep
from socialmdp.world.freezes import DEFAULT_K, Freeze
from socialmdp.world.grid import ACTIONS
from socialmdp.world.layout import AGENTS

if TYPE_CHECKING:
    from socialmdp.settings import Settings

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
        physical: What MuJoCo made of the step (`socialmdp.env.records.PhysicalStep`), None in the grid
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
            width=layout.width, settings=settings.record())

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
                "layout": {"name": self.layout_name, "map": self.layout_map.splitlines()},
                "entities": list(self.entities), "hypotheses": self.hypotheses, "steps": steps,
                "final_cells": {n: self.rowcol(c) for n, c in zip(self.entities, self.final_cells)},
                "ended": self.ended,
                "freezes": {"k": self.freeze_k, "runs": [f.to_dict() for f in self.freezes]}}

    def write(self, path: str | Path, timings: bool = True) -> Path:
        """Write the JSON atomically (temporary file in the same folder, then rename)."""
        return write_json_atomic(path, self.to_dict(timings))
