"""Trajectories: what happened at each step, with beliefs, as a JSON document with a schema version."""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from socialmdp.atomic import write_json_atomic
from socialmdp.planning.agent import hypothesis_space
from socialmdp.planning.nested import PlannerConfig
from socialmdp.rewards import default_goals
from socialmdp.world.grid import ACTIONS
from socialmdp.world.layout import AGENTS

SCHEMA_VERSION = 1


@dataclass
class StepRecord:
    """One discrete step.

    Attributes:
        t: Step index.
        cells: State before the actions, ``(yellow, red, *objects)``.
        actions: ``(yellow, red)`` action indices.
        beliefs: Per robot name, its posterior after seeing this step's actions: ``{"social":
            {goal: p}, "goal": {label: p}, "joint": [p per hypothesis]}``, or None at level 0.
        seconds: Per robot, the seconds its decision took (graph building excluded).
        graph_seconds: Seconds spent building the shared state graph.
        graph_states: Size of that graph.
        extra: Mode-specific data (the physical loop adds observed cells, poses, reports).
    """

    t: int
    cells: tuple[int, ...]
    actions: tuple[int, int]
    beliefs: dict[str, dict | None]
    seconds: tuple[float, float]
    graph_seconds: float = 0.0
    graph_states: int = 0
    extra: dict[str, Any] = field(default_factory=dict)

    @classmethod
    def make(cls, t: int, cells, decision, agents) -> StepRecord:
        beliefs = {}
        for agent in agents:
            b = agent.belief
            beliefs[agent.name] = None if b is None else {
                "social": b.social_marginal(), "goal": b.goal_marginal(),
                "joint": [round(float(p), 10) for p in b.probs]}
        return cls(t, tuple(int(c) for c in cells), decision.actions, beliefs, decision.seconds,
                   decision.graph_seconds, decision.graph_states)


@dataclass
class Trajectory:
    """A whole episode: the scenario, settings, and one `StepRecord` per step."""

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

    @classmethod
    def start(cls, scenario, config: PlannerConfig, seed: int) -> Trajectory:
        layout = scenario.layout
        hyps = hypothesis_space(default_goals(layout))
        return cls(
            scenario={"number": scenario.number, "name": scenario.name,
                      "yellow": {"goal": scenario.yellow.goal.label, "social": scenario.yellow.social.value,
                                 "level": scenario.levels[0]},
                      "red": {"goal": scenario.red.goal.label, "social": scenario.red.social.value,
                              "level": scenario.levels[1]},
                      "steps": scenario.steps},
            config={"solver": config.solver, "horizon": config.horizon, "tau": config.tau,
                    "params": asdict(config.params)},
            seed=seed, layout_name=layout.name, layout_map=layout.render(),
            entities=layout.entity_names, hypotheses=[f"{h.goal.label}|{h.social.value}" for h in hyps],
            width=layout.width)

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
            d.update(s.extra)
            steps.append(d)
        return {"schema_version": SCHEMA_VERSION, "scenario": self.scenario, "config": self.config,
                "seed": self.seed, "layout": {"name": self.layout_name, "map": self.layout_map.splitlines()},
                "entities": list(self.entities), "hypotheses": self.hypotheses, "steps": steps,
                "final_cells": {n: self.rowcol(c) for n, c in zip(self.entities, self.final_cells)}}

    def write(self, path: str | Path, timings: bool = True) -> Path:
        """Write the JSON atomically (temporary file in the same folder, then rename)."""
        return write_json_atomic(path, self.to_dict(timings))
