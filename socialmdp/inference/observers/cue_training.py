"""Randomised small layouts and the generated episodes the cue-based observer is trained on.

Layouts are drawn as ASCII maps (then parsed, so every check of `parse_layout` applies):
an open ``height x width`` floor (default 10 x 10, the test world's size, so that distance
cues keep their scale) with a few wall cells, both robots, all three objects away
from the border (so each can be pushed every way) and both landmarks. Episodes are the
paper's generator (`run_discrete`) on those layouts with random types: the paper's landmark
goals (`default_goals`: the tree's bucket, the construction site's axe and log), different or
the same physical goal with equal probability (as in the 72 scenarios), the 36 social-goal
pairs in shuffled rounds (every pair once per 36 episodes), both robots at the scenarios'
levels (`DEFAULT_LEVELS`), short episodes and a small planner horizon so that generating them
is cheap.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from socialmdp.inference.observers.observer import SOCIALS, Episode
from socialmdp.planning.nested import PlannerConfig
from socialmdp.rewards import AgentType, default_goals
from socialmdp.scenarios import DEFAULT_LEVELS, Scenario
from socialmdp.world.layout import Layout, parse_layout

ENTITY_SYMBOLS = ("Y", "R", "A", "L", "B", "C", "T")


def random_layout(rng: np.random.Generator, height: int = 7, width: int = 7, n_walls: int = 3,
                  name: str = "random") -> Layout:
    """One random layout (see the module docstring); redrawn until it parses.

    Args:
        rng: The random generator.
        height: Rows.
        width: Columns.
        n_walls: Wall cells.
        name: The layout's name.
    """
    if height < 5 or width < 5:
        raise ValueError(f"random layouts need at least 5 x 5 cells, got {height} x {width}")
    rows, cols = np.divmod(np.arange(height * width), width)
    interior = np.flatnonzero((rows > 0) & (rows < height - 1) & (cols > 0) & (cols < width - 1))
    for _ in range(100):
        grid = np.full(height * width, ".", dtype="<U1")
        objects = rng.choice(interior, size=3, replace=False)
        grid[objects] = ["A", "L", "B"]
        rest = rng.permutation(np.flatnonzero(grid == "."))
        grid[rest[:4]] = ["Y", "R", "C", "T"]
        grid[rest[4:4 + n_walls]] = "#"
        text = "\n".join("".join(grid[r * width:(r + 1) * width]) for r in range(height))
        try:
            return parse_layout(text, name=name)
        except ValueError:
            continue
    raise RuntimeError("no valid random layout in 100 draws")


@dataclass(frozen=True)
class TrainingSpec:
    """How the cue model's training episodes are generated.

    Attributes:
        n_episodes: Number of episodes (one fresh layout each).
        steps: Steps per episode.
        horizon: Planner horizon of the generating robots.
        size: ``(height, width)`` of the layouts.
        n_walls: Wall cells per layout.
        seed: Seed of everything random (layouts, types, robots' tie-breaking).
    """

    n_episodes: int = 36
    steps: int = 12
    horizon: int = 3
    size: tuple[int, int] = (10, 10)
    n_walls: int = 6
    seed: int = 0


def training_episodes(spec: TrainingSpec = TrainingSpec(), exclude: tuple[Layout, ...] = ()) -> list[Episode]:
    """Generate the training episodes of ``spec`` on layouts none of which equals one in ``exclude``.

    Args:
        spec: What to generate.
        exclude: Test layouts: a drawn layout whose map equals one of theirs is redrawn.

    Returns:
        ``spec.n_episodes`` episodes with their true types.
    """
    from socialmdp.env.grid_world import run_discrete

    rng = np.random.default_rng(spec.seed)
    banned = {lay.render() for lay in exclude}
    config = PlannerConfig(horizon=spec.horizon)
    pairs = [(x, y) for x in SOCIALS for y in SOCIALS]
    order = np.concatenate([rng.permutation(len(pairs)) for _ in range(-(-spec.n_episodes // len(pairs)))])
    out = []
    for i in range(spec.n_episodes):
        layout = random_layout(rng, *spec.size, n_walls=spec.n_walls, name=f"train{spec.seed}_{i:03d}")
        while layout.render() in banned:
            layout = random_layout(rng, *spec.size, n_walls=spec.n_walls, name=layout.name)
        goals = default_goals(layout)
        gy = goals[rng.integers(len(goals))]
        gr = gy if rng.random() < 0.5 else goals[rng.choice([j for j in range(len(goals)) if goals[j] != gy])]
        xy, xr = pairs[order[i]]
        scenario = Scenario(0, layout.name, layout, AgentType(gy, xy), AgentType(gr, xr), DEFAULT_LEVELS,
                            spec.steps)
        traj = run_discrete(scenario, config, seed=int(rng.integers(2**31)))
        out.append(Episode.from_trajectory(traj, layout))
    return out
