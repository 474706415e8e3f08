"""Seeded arrangements in the paper's template: its 11 x 11 lattice, landmarks and cones fixed, robots and
objects placed as the paper's 29 arrangements place them.

The frame is the paper's (``scenarios/data/paper/arrangements``): the construction site at (1, 1), the tree
at (1, 9), cones at (3, 2) and (3, 8). Robots start on the bottom rows (``ROBOT_ROWS``: the paper's start on
rows 7-10), objects on the middle rows (``OBJECT_ROWS``, columns 1-9: the paper's on rows 3-9), never
beside a landmark (already delivered) and never on a cone (with ``object_margin``, never onto the outer
rows and columns either, as the paper's videos show: `PAPER_OBJECT_MARGIN`). A draw is kept only when
each robot alone can bring each object to each landmark and walk to each
(`random_layouts.every_goal_reachable`).

Arrangement ``i`` of seed ``S`` depends on ``(S, i)`` only.
"""

from __future__ import annotations

import numpy as np

from socialmdp.world.layout import FLOOR, Layout, parse_layout
from socialmdp.world.random_layouts import every_goal_reachable

SIZE = 11
FRAME = {(1, 1): "C", (1, 9): "T", (3, 2): "#", (3, 8): "#"}
"""The paper's fixed cells: landmarks and cones, ``(row, column): symbol``."""
PAPER_OBJECT_MARGIN = 1
"""The paper's objects never stand on the lattice's outer rows and columns (0 and 10): in none of its 144
videos, though robots walk there and objects stand on the ring inside it (`Layout.object_margin`). Measured
as a rule of the world and **not the default** (the arrangements load with 0): it reproduces the published
runs better but makes the 144 videos take longer than issue 28's 15 minutes, a trade left to the issues'
owner (docs/research/2026-12-24-paper-world-object-ring.md)."""
ROBOT_ROWS = (8, 9, 10)
OBJECT_ROWS = (4, 5, 6, 7, 8)
OBJECT_COLUMNS = tuple(range(1, 10))


def _draw(rng: np.random.Generator) -> str | None:
    """One draw of the template's robots and objects as an ASCII map, None when an object fell on a robot
    (the object rows overlap the robot rows: such a draw is drawn again)."""
    grid = np.full((SIZE, SIZE), FLOOR, dtype="<U1")
    for (r, c), symbol in FRAME.items():
        grid[r, c] = symbol
    robot_cells = [(r, c) for r in ROBOT_ROWS for c in range(SIZE)]
    object_cells = [(r, c) for r in OBJECT_ROWS for c in OBJECT_COLUMNS if grid[r, c] == FLOOR]
    for symbol, (r, c) in zip("YR", (robot_cells[i] for i in rng.choice(len(robot_cells), 2, replace=False))):
        grid[r, c] = symbol
    picks = rng.choice(len(object_cells), 3, replace=False)
    if any(grid[object_cells[i]] in "YR" for i in picks):
        return None
    for symbol, (r, c) in zip("ALB", (object_cells[i] for i in picks)):
        grid[r, c] = symbol
    return "\n".join("".join(row) for row in grid)


def template_arrangement(seed: int, index: int = 0, max_draws: int = 1000, object_margin: int = 0) -> Layout:
    """Arrangement ``index`` of ``seed`` in the paper's template, named ``template-<seed>-<index>``, its
    objects kept ``object_margin`` cells off the edge (`PAPER_OBJECT_MARGIN` as the videos show).

    Raises:
        ValueError: a negative seed or index.
        RuntimeError: no valid draw in ``max_draws``.
    """
    if seed < 0 or index < 0:
        raise ValueError(f"seed and index must be >= 0, got seed={seed}, index={index}")
    rng = np.random.default_rng(np.random.SeedSequence([seed, index, SIZE]))
    name = f"template-{seed}-{index}"
    for _ in range(max_draws):
        text = _draw(rng)
        if text is None:
            continue
        layout = parse_layout(text, name=name, object_margin=object_margin)
        if every_goal_reachable(layout):
            return layout
    raise RuntimeError(f"no valid arrangement for seed {seed}, index {index} in {max_draws} draws")


def template_arrangements(n: int, seed: int = 0) -> list[Layout]:
    """``n`` arrangements of ``seed`` (`template_arrangement` with index 0..n-1)."""
    if n < 0:
        raise ValueError(f"the number of arrangements must be >= 0, got {n}")
    return [template_arrangement(seed, i) for i in range(n)]
