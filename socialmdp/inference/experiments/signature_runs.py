"""The runs the signature rules judge: cases (the paper's scenarios, or seeded ones on random layouts), each
with its neutral counterparts, run discretely through the run store (`socialmdp.run_store`)."""

from __future__ import annotations

import json
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np

from socialmdp.atomic import write_text_atomic
from socialmdp.inference.experiments.signatures import RunKey, Verdict, runs_needed, verdicts
from socialmdp.inference.observers.observer import Episode
from socialmdp.planning.nested import PlannerConfig
from socialmdp.rewards import SOCIAL_GOALS, AgentType, SocialGoal, default_goals
from socialmdp.run_store import RunStore
from socialmdp.scenarios import Scenario
from socialmdp.settings import Settings
from socialmdp.world.layout import Layout

RUNS = "runs"
"""The run store's folder inside a signatures folder."""
PARTNERS = ("drawn", "same")
"""How red's social goal is chosen in `random_cases`."""


def key_scenario(key: RunKey, steps: int, until_done: bool = True) -> Scenario:
    """The scenario a run key stands for: its layout, types and levels, at most ``steps`` steps."""
    return Scenario(0, "", key.layout, key.yellow, key.red, key.levels, steps, until_done)


def run_all(keys: Sequence[RunKey], config: PlannerConfig, seed: int, steps: int, out: Path,
            workers: int = 1, until_done: bool = True,
            progress: Callable[[str], None] | None = None) -> dict[RunKey, Episode]:
    """The episode of every run, from the run store under ``out/runs`` or run now (``workers`` processes).

    A run ends when both robots' goals are met (``until_done``, as the paper's episodes do), at most
    ``steps`` steps; ``until_done=False`` runs every step."""
    settings = Settings(planner=config, seed=seed)
    docs = RunStore(out / RUNS, progress).runs([(key_scenario(k, steps, until_done), settings) for k in keys],
                                             workers)
    return {k: Episode.from_json(doc) for k, doc in zip(keys, docs, strict=True)}


def judge_cases(cases: Sequence[tuple[str, RunKey]], config: PlannerConfig, seed: int, steps: int, out: Path,
                workers: int = 1, until_done: bool = True, progress: Callable[[str], None] | None = None
                ) -> tuple[list[Verdict], dict[RunKey, Episode]]:
    """Every case and its neutral counterparts run (`run_all`, stored under ``out``; ending when both goals
    are met unless ``until_done`` is False) and each social robot judged: ``(verdicts, episodes by run)``."""
    episodes = run_all(runs_needed(k for _, k in cases), config, seed, steps, out, workers, until_done,
                       progress)
    return verdicts(cases, episodes, config.params), episodes


def paper_cases(scenarios: Sequence[Scenario]) -> list[tuple[str, RunKey]]:
    """Each scenario as a case labelled by its two-digit number."""
    return [(f"{s.number:02d}", RunKey(s.layout, s.yellow, s.red, s.levels)) for s in scenarios]


def export_scenarios(scenarios: Sequence[Scenario], config: PlannerConfig, seed: int, steps: int,
                     out: Path) -> Path:
    """Copy each paper scenario's run to ``out/scenarios/scenario_NN.json`` with its number, so that
    ``socialmdp evaluate --trajectories out/scenarios`` scores the very trajectories judged here."""
    folder = out / "scenarios"
    store = RunStore(out / RUNS)
    settings = Settings(planner=config, seed=seed)
    for s in scenarios:
        data = store.run(key_scenario(RunKey(s.layout, s.yellow, s.red, s.levels), steps), settings)
        data["scenario"]["number"], data["scenario"]["name"] = s.number, s.name
        write_text_atomic(folder / f"scenario_{s.number:02d}.json", json.dumps(data))
    return folder


def random_cases(layouts: Sequence[Layout], per_layout: int, levels: tuple[int, int],
                 seed: int = 0, partners: str = "drawn") -> list[tuple[str, RunKey]]:
    """``per_layout`` seeded cases on each layout, the interactions spread evenly over them.

    Case ``c`` of layout ``i`` gives yellow interaction ``(per_layout * i + c) mod 5`` and red one drawn
    from the six social goals (``partners="same"``: red holds yellow's interaction, so that, e.g., every
    exchanger has an exchanging partner; the draws are the same, so the goals do not change); the goals are
    the paper's landmark goals (`default_goals`: the tree's bucket, the construction site's axe and log) and
    alternate between different (yellow a drawn landmark's, red another's) and the same (both a drawn
    landmark's), as in the paper's two halves.
    """
    if partners not in PARTNERS:
        raise ValueError(f"partners must be one of {PARTNERS}, got {partners!r}")
    rng = np.random.default_rng(seed)
    interactions = [s for s in SOCIAL_GOALS if s is not SocialGoal.NONE]
    out = []
    for i, layout in enumerate(layouts):
        for c in range(per_layout):
            ys = interactions[(per_layout * i + c) % len(interactions)]
            rs = SOCIAL_GOALS[int(rng.integers(len(SOCIAL_GOALS)))]
            rs = ys if partners == "same" else rs
            goals = default_goals(layout)
            x, y = (int(v) for v in rng.integers(len(goals), size=2))
            gy = goals[x]
            gr = gy if c % 2 or len(goals) < 2 else goals[(x + 1 + y % (len(goals) - 1)) % len(goals)]
            out.append((f"{layout.name}/{c}", RunKey(layout, AgentType(gy, ys), AgentType(gr, rs), levels)))
    return out
