"""A single robot pushing a single object: the small (robot cell, object cell) MDP.

Used to check that a landmark can be reached by some object, and by the planner for exact
single-agent values beyond its search horizon. State index ``s = robot * n_cells + object``.
"""

from __future__ import annotations

from functools import lru_cache
from typing import TYPE_CHECKING

import numpy as np

from socialmdp.world.grid import N_ACTIONS, neighbour_table

if TYPE_CHECKING:  # a type only: layout.py imports this module to check its landmarks
    from socialmdp.world.layout import Layout


@lru_cache(maxsize=64)
def push_transitions(layout: Layout) -> np.ndarray:
    """Int array ``[n_cells**2, N_ACTIONS]``: next (robot, object) state index for each action.

    Same rules as the joint transition with the other robot and other objects absent.
    States with the robot or the object on a wall, or both on one cell, map to themselves.
    """
    nc = layout.n_cells
    nb = neighbour_table(layout)
    robot, obj = np.divmod(np.arange(nc * nc), nc)
    out = np.empty((nc * nc, N_ACTIONS), dtype=np.int64)
    for a in range(N_ACTIONS):
        t = nb[robot, a]
        push = t == obj
        b = np.where(push, nb[obj, a], -1)
        ok = (t >= 0) & (~push | (b >= 0))
        new_r = np.where(ok, t, robot)
        new_o = np.where(ok & push, b, obj)
        out[:, a] = new_r * nc + new_o
    bad = layout.wall_mask[robot] | layout.wall_mask[obj] | (robot == obj)
    out[bad] = np.arange(nc * nc)[bad, None]
    out.setflags(write=False)
    return out


def reachable_states(layout: Layout, starts: np.ndarray) -> np.ndarray:
    """Bool array ``[n_cells, n_cells]`` (robot, object): states a lone robot reaches from ``starts``.

    Breadth-first search on `push_transitions` from the state indices ``starts``.
    """
    nc = layout.n_cells
    trans = push_transitions(layout)
    seen = np.zeros(nc * nc, dtype=bool)
    frontier = np.asarray(starts, dtype=np.int64)
    seen[frontier] = True
    while frontier.size:
        nxt = np.unique(trans[frontier].ravel())
        nxt = nxt[~seen[nxt]]
        seen[nxt] = True
        frontier = nxt
    return seen.reshape(nc, nc)


def pushable_cells(layout: Layout, object_index: int) -> np.ndarray:
    """Bool array ``[n_cells]``: cells the object can be pushed onto by either robot from the start."""
    o0 = layout.object_cells[object_index]
    starts = np.array([a * layout.n_cells + o0 for a in layout.agent_cells], dtype=np.int64)
    return reachable_states(layout, starts).any(axis=0)
