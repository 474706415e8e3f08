"""Static grid geometry: the five actions, the neighbour table and geodesic (BFS) distances."""

from __future__ import annotations

from functools import lru_cache
from typing import TYPE_CHECKING

import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import shortest_path

if TYPE_CHECKING:  # a type only: layout.py imports this module to check its landmarks
    from socialmdp.world.layout import Layout


ACTIONS = ("noop", "up", "down", "left", "right")
NOOP, UP, DOWN, LEFT, RIGHT = range(5)
N_ACTIONS = len(ACTIONS)
# (d_row, d_col) per action, aligned with ACTIONS.
ACTION_DELTAS = np.array([(0, 0), (-1, 0), (1, 0), (0, -1), (0, 1)], dtype=np.int64)
# Distance reported between cells that no path joins: large but safe to add a few of.
UNREACHABLE = 10_000


def action_index(name: str) -> int:
    if name not in ACTIONS:
        raise ValueError(f"unknown action {name!r} (known: {list(ACTIONS)})")
    return ACTIONS.index(name)


@lru_cache(maxsize=64)
def neighbour_table(layout: Layout) -> np.ndarray:
    """Int array ``[n_cells, N_ACTIONS]``: the cell each action leads to, -1 off the grid or into a
    blocked cell (a wall or a landmark, `Layout.blocked_mask`).

    ``NOOP`` maps a free cell to itself; the moves are `free_neighbours`. Blocked cells map everything
    to -1.
    """
    target = np.empty((layout.n_cells, N_ACTIONS), dtype=np.int64)
    target[:, NOOP] = np.arange(layout.n_cells)
    target[:, 1:] = free_neighbours(layout)
    target[layout.blocked_mask] = -1
    target.setflags(write=False)
    return target


def neighbour_tables(layout: Layout) -> tuple[np.ndarray, np.ndarray]:
    """`neighbour_table` of the robots' layout and of the objects' (`Layout.object_layout`): where a robot's
    move leads, and where a push sends the object."""
    return neighbour_table(layout), neighbour_table(layout.object_layout)


@lru_cache(maxsize=64)
def distance_matrix(layout: Layout) -> np.ndarray:
    """Int array ``[n_cells, n_cells]`` of geodesic distances through floor cells (BFS, 4-connected).

    Walls are impassable; pairs with no path hold `UNREACHABLE`. Robots and objects are
    ignored: this is the static geometry the reward's distance is measured on.
    """
    nb = neighbour_table(layout)
    src = np.repeat(np.arange(layout.n_cells), N_ACTIONS - 1)
    dst = nb[:, 1:].ravel()
    keep = dst >= 0
    graph = csr_matrix((np.ones(keep.sum()), (src[keep], dst[keep])),
                       shape=(layout.n_cells, layout.n_cells))
    d = shortest_path(graph, method="D", unweighted=True, directed=True)
    d = np.where(np.isfinite(d), d, UNREACHABLE).astype(np.int64)
    d.setflags(write=False)
    return d


@lru_cache(maxsize=64)
def free_neighbours(layout: Layout) -> np.ndarray:
    """Int array ``[n_cells, 4]``: each cell's free neighbours (up, down, left, right), -1 off the grid or
    blocked; unlike `neighbour_table` also for a blocked cell (a landmark's neighbours)."""
    rows, cols = np.divmod(np.arange(layout.n_cells), layout.width)
    r = rows[:, None] + ACTION_DELTAS[None, 1:, 0]
    c = cols[:, None] + ACTION_DELTAS[None, 1:, 1]
    inside = (r >= 0) & (r < layout.height) & (c >= 0) & (c < layout.width)
    target = np.where(inside, r * layout.width + c, 0)
    out = np.where(inside & ~layout.blocked_mask[target], target, -1)
    out.setflags(write=False)
    return out


@lru_cache(maxsize=64)
def distance_to_adjacent(layout: Layout) -> np.ndarray:
    """Int array ``[n_cells, n_cells]``: ``D_adj[a, o]`` = steps from ``a`` to a cell next to ``o``.

    ``D_adj[a, o] = min over free neighbours n of o of D[a, n]``; 0 when ``a`` already neighbours ``o``.
    ``o`` may be blocked itself: ``D_adj[o, L]`` with L a landmark's cell is the object's way to where
    it is delivered, ``D_adj[a, o]`` the agent-to-object part of the agent-centric goal distance.
    """
    d = distance_matrix(layout)
    nb = free_neighbours(layout)                             # [o, 4]
    cand = np.where(nb[None, :, :] >= 0, d[:, np.clip(nb, 0, None)], UNREACHABLE)  # [a, o, 4]
    out = cand.min(axis=2)
    out.setflags(write=False)
    return out
