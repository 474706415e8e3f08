"""Seeded random 10x10 layouts: short internal walls, two landmarks, three objects, two robots.

A layout is drawn as an ASCII map and parsed (so every check of `parse_layout` applies), then
kept only if **every goal is reachable by each robot alone**: for each object and each landmark,
a lone robot (the other robot absent) can bring that object onto that landmark from that robot's
start, pushing the other objects from where they lie, and each robot can walk to each landmark
(`world.pushing.lone_reach`; a search that passes its budget undecided rejects the draw). The
first generator ignored the other objects, and drew layouts whose object sat wedged behind another
from the start (seed 0: layouts 19 and 26; 5, 34 and 49 are redrawn too, their search undecided);
layouts whose first draw passes the new check are unchanged. Walls are short straight segments (2-4
cells, horizontal or vertical), the kind of internal wall that makes robots go round; entities start on
distinct floor cells.

Layout ``i`` of seed ``S`` depends on ``(S, i)`` only, so ``random_layouts(50, S)[:10]`` equals
``random_layouts(10, S)``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from socialmdp.world.layout import (
    AGENT_SYMBOLS,
    LANDMARK_SYMBOLS,
    OBJECT_SYMBOLS,
    WALL,
    Layout,
    parse_layout,
)
from socialmdp.world.pushing import lone_reach

SIZE = 10
ENTITIES = ("Y", "R", "A", "L", "B", "C", "T")


@dataclass(frozen=True)
class WallSpec:
    """How walls are drawn.

    Attributes:
        segments: ``(min, max)`` number of wall segments per layout.
        length: ``(min, max)`` cells per segment.
    """

    segments: tuple[int, int] = (3, 6)
    length: tuple[int, int] = (2, 4)

    def __post_init__(self) -> None:
        for name, (lo, hi) in (("segments", self.segments), ("length", self.length)):
            if not 0 <= lo <= hi:
                raise ValueError(f"WallSpec.{name} must be (min, max) with 0 <= min <= max, got {(lo, hi)}")


def layout_map(layout: Layout) -> str:
    """The ASCII map of a layout's start (the inverse of `parse_layout`)."""
    grid = [WALL if w else "." for w in layout.walls]
    tables = (AGENT_SYMBOLS, OBJECT_SYMBOLS, LANDMARK_SYMBOLS)
    symbol = {name: s for table in tables for s, name in table.items()}
    for name, c in zip(layout.landmarks + layout.entity_names,
                       layout.landmark_cells + layout.initial_cells()):
        grid[c] = symbol[name]
    return "\n".join("".join(grid[r * layout.width:(r + 1) * layout.width]) for r in range(layout.height))


def every_goal_reachable(layout: Layout) -> bool:
    """True when each robot alone can bring each object to each landmark and walk to each landmark, the
    other objects in the way where they start (proved within `lone_reach`'s budget)."""
    objects = tuple(layout.object_cells)
    return all(lone_reach(layout, robot, objects, obj, landmark) is True
               for robot in layout.agent_cells for landmark in layout.landmark_cells
               for obj in (None, *range(len(objects))))


def _draw_map(rng: np.random.Generator, walls: WallSpec) -> str:
    grid = np.full((SIZE, SIZE), ".", dtype="<U1")
    for _ in range(rng.integers(walls.segments[0], walls.segments[1] + 1)):
        length = int(rng.integers(walls.length[0], walls.length[1] + 1))
        if rng.random() < 0.5:
            r, c = rng.integers(0, SIZE), rng.integers(0, SIZE - length + 1)
            grid[r, c:c + length] = WALL
        else:
            r, c = rng.integers(0, SIZE - length + 1), rng.integers(0, SIZE)
            grid[r:r + length, c] = WALL
    floor = np.flatnonzero(grid.ravel() == ".")
    cells = rng.choice(floor, size=len(ENTITIES), replace=False)
    flat = grid.ravel()
    flat[cells] = ENTITIES
    return "\n".join("".join(row) for row in flat.reshape(SIZE, SIZE))


def random_layout(seed: int, index: int = 0, walls: WallSpec = WallSpec(), max_draws: int = 1000) -> Layout:
    """Layout ``index`` of ``seed``: redrawn from its own generator until every goal is reachable.

    Args:
        seed: The seed of the family.
        index: Which member (layouts of one seed differ by index).
        walls: How walls are drawn.
        max_draws: Give up (RuntimeError) after this many invalid draws.

    Returns:
        A `Layout` named ``random-<seed>-<index>``.
    """
    if seed < 0 or index < 0:
        raise ValueError(f"seed and index must be >= 0, got seed={seed}, index={index}")
    rng = np.random.default_rng(np.random.SeedSequence([seed, index]))
    name = f"random-{seed}-{index}"
    for _ in range(max_draws):
        try:
            layout = parse_layout(_draw_map(rng, walls), name=name)
        except ValueError:
            continue
        if every_goal_reachable(layout):
            return layout
    raise RuntimeError(f"no valid layout for seed {seed}, index {index} in {max_draws} draws")


def random_layouts(n: int, seed: int = 0, walls: WallSpec = WallSpec()) -> list[Layout]:
    """``n`` layouts of ``seed`` (`random_layout` with index 0..n-1)."""
    if n < 0:
        raise ValueError(f"the number of layouts must be >= 0, got {n}")
    return [random_layout(seed, i, walls) for i in range(n)]
