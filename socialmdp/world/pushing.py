"""A single robot pushing a single object: the small (robot cell, object cell) MDP.

Used to check that a landmark can be reached by some object, and by the planner for exact
single-agent values beyond its search horizon. State index ``s = robot * n_cells + object``.
`delivery_steps` gives its shortest deliveries; `lone_reach` asks the same robot's question with
the other objects in the way (the freeze detector and the random layouts).
"""

from __future__ import annotations

import heapq
from functools import lru_cache
from typing import TYPE_CHECKING

import numpy as np

from socialmdp.world.grid import (
    N_ACTIONS,
    UNREACHABLE,
    distance_matrix,
    distance_to_adjacent,
    neighbour_tables,
)

if TYPE_CHECKING:  # a type only: layout.py imports this module to check its landmarks
    from socialmdp.world.layout import Layout


@lru_cache(maxsize=64)
def push_transitions(layout: Layout) -> np.ndarray:
    """Int array ``[n_cells**2, N_ACTIONS]``: next (robot, object) state index for each action.

    Same rules as the joint transition with the other robot and other objects absent: the pushed object
    moves on `Layout.object_layout`. States with the robot or the object on a blocked cell (for the object:
    blocked in its layout), or both on one cell, map to themselves.
    """
    nc = layout.n_cells
    nb, nb_obj = neighbour_tables(layout)
    robot, obj = np.divmod(np.arange(nc * nc), nc)
    out = np.empty((nc * nc, N_ACTIONS), dtype=np.int64)
    for a in range(N_ACTIONS):
        t = nb[robot, a]
        push = t == obj
        b = np.where(push, nb_obj[obj, a], -1)
        ok = (t >= 0) & (~push | (b >= 0))
        new_r = np.where(ok, t, robot)
        new_o = np.where(ok & push, b, obj)
        out[:, a] = new_r * nc + new_o
    bad = layout.blocked_mask[robot] | layout.object_layout.blocked_mask[obj] | (robot == obj)
    out[bad] = np.arange(nc * nc)[bad, None]
    out.setflags(write=False)
    return out


def push_pair_transitions(layout: Layout) -> np.ndarray:
    """Int32 array ``[n_cells**3, N_ACTIONS]``: next (robot, object 1, object 2) state index for each action,
    ``s = (robot * n_cells + o1) * n_cells + o2``: one robot pushing either of two objects, one at a time
    (no chain pushes: an object does not enter the other's cell). States with an entity on a blocked cell,
    or two on one cell, map to themselves. For a goal of two objects measured by one d
    (`RewardParams.goal_distance`).

    Built on the grid ``[robot, o1, o2]`` from 1-D pieces: a move changes the robot's digit of ``s`` alone,
    and a push happens only on the slab where the robot's target holds an object, one (robot, object) row
    of ``n_cells`` states per robot cell (1.8 million states on the paper's lattice, int32 to halve the
    table the solve gathers from).
    """
    nc = layout.n_cells
    nb, nb_obj = neighbour_tables(layout)
    cell = np.arange(nc)
    out = np.empty((N_ACTIONS, nc, nc, nc), dtype=np.int32)
    for a in range(N_ACTIONS):
        t = nb[:, a]                                     # [robot] the robot's target cell, -1: stays
        out[a] = (np.where(t >= 0, t, cell) * nc * nc)[:, None, None] + (cell * nc)[:, None] + cell
        rr = np.flatnonzero(t >= 0)
        tt, bb = t[rr], nb_obj[t[rr], a]                 # the pushed object's cell and where it goes
        free = (bb >= 0)[:, None] & (bb[:, None] != cell)         # [robot, the other object's cell]
        moved, held = (tt * nc * nc)[:, None], (rr * nc * nc)[:, None]
        b, t_ = bb[:, None], tt[:, None]
        out[a, rr, tt, :] = np.where(free, moved + b * nc + cell, held + t_ * nc + cell)    # pushes o1
        out[a, rr, :, tt] = np.where(free, moved + cell * nc + b, held + cell * nc + t_)    # pushes o2
    out = np.ascontiguousarray(out.reshape(N_ACTIONS, nc ** 3).T)
    blocked, off = layout.blocked_mask, layout.object_layout.blocked_mask
    r3, o1, o2 = cell[:, None, None], cell[None, :, None], cell[None, None, :]
    bad = (blocked[r3] | off[o1] | off[o2] | (r3 == o1) | (r3 == o2) | (o1 == o2)).ravel()
    out[bad] = np.flatnonzero(bad)[:, None]
    out.setflags(write=False)
    return out


def reachable_states(layout: Layout, starts: np.ndarray) -> np.ndarray:
    """Bool array ``[n_cells, n_cells]`` (robot, object): states a lone robot reaches from ``starts``.

    Breadth-first search on `push_transitions` from the state indices ``starts``, each layer marked in a
    mask of the ``n_cells ** 2`` states (a tenth of the time of sorting each layer's successors to
    deduplicate them, on the 11 x 11 lattice).
    """
    nc = layout.n_cells
    trans = push_transitions(layout)
    seen = np.zeros(nc * nc, dtype=bool)
    marked = np.zeros(nc * nc, dtype=bool)
    frontier = np.asarray(starts, dtype=np.int64)
    seen[frontier] = True
    while frontier.size:
        marked[trans[frontier].ravel()] = True
        marked &= ~seen
        frontier = np.flatnonzero(marked)
        seen[frontier] = True
        marked[frontier] = False
    return seen.reshape(nc, nc)


def pushable_cells(layout: Layout, object_index: int) -> np.ndarray:
    """Bool array ``[n_cells]``: cells the object can be pushed onto by either robot from the start."""
    o0 = layout.object_cells[object_index]
    starts = np.array([a * layout.n_cells + o0 for a in layout.agent_cells], dtype=np.int64)
    return reachable_states(layout, starts).any(axis=0)


@lru_cache(maxsize=4096)
def object_reach(layout: Layout, robot: int, obj: int) -> np.ndarray:
    """Bool ``[n_cells]``: where a lone robot at ``robot`` can push the object at ``obj``, the other
    objects absent (`reachable_states` from one state). Cached: the freeze record and the agent's
    near-tie rule ask the same question step after step."""
    out = reachable_states(layout, np.array([robot * layout.n_cells + obj])).any(axis=0)
    out.setflags(write=False)
    return out


def arrival_cells(layout: Layout, target: int) -> np.ndarray:
    """Int array of the cells where something has arrived at ``target``: the cell itself when it can be
    entered, else (a landmark's cell, never entered) the free cells beside it. An object's are those of
    ``layout.object_layout``."""
    if not layout.blocked_mask[target]:
        return np.array([target], dtype=np.int64)
    return np.array(layout.beside(target), dtype=np.int64)


@lru_cache(maxsize=64)
def arrival_distance(layout: Layout) -> np.ndarray:
    """Int array ``[n_cells, n_cells]``: ``[x, target]`` the geodesic way from ``x`` to where it has arrived
    at ``target`` (`arrival_cells`): onto a free target, beside a blocked one."""
    out = np.where(layout.blocked_mask[None, :], distance_to_adjacent(layout), distance_matrix(layout))
    out.setflags(write=False)
    return out


def _mover(layout: Layout, obj: int | None) -> Layout:
    """The layout of what must arrive: the robot's (``obj`` None), or the object's (`object_layout`)."""
    return layout if obj is None else layout.object_layout


def reaches_alone(layout: Layout, robot: int, obj: int | None, target: int) -> bool:
    """Can a lone robot at ``robot`` bring the object at cell ``obj`` beside ``target`` (``obj=None``: walk
    there), the other objects absent?"""
    if obj is None:
        return bool(arrival_distance(layout)[robot, target] < UNREACHABLE)
    return bool(object_reach(layout, robot, obj)[arrival_cells(layout.object_layout, target)].any())


def lone_reach(layout: Layout, robot: int, objects: tuple[int, ...], obj: int | None, target: int,
               budget: int = 50_000) -> bool | None:
    """Can a lone robot bring object ``obj`` beside ``target`` (or, with ``obj=None``, walk there), pushing
    the other objects from where they lie?

    The question `reachable_states` answers with the other objects absent, asked with them present. Other
    objects can only get in the way (a push moves one object, never a row), so two cheap checks settle
    most cases: unreachable with them absent means unreachable, reachable with them as walls means
    reachable. Otherwise a best-first search on the state (robot cell, every object's cell), with the
    joint transition's rules for one robot, ordered by the object's geodesic distance to ``target`` plus
    the robot's steps to stand next to it.

    Args:
        layout: The world.
        robot: The robot's cell.
        objects: Every object's cell, in layout order.
        obj: Index into ``objects`` of the object to deliver, or None for the robot itself.
        target: The landmark cell to bring it beside.
        budget: States the search may expand before it gives up.

    Returns:
        True or False when settled; None when the search passed ``budget`` states undecided.
    """
    moving = None if obj is None else objects[obj]
    if (robot if obj is None else moving) in arrival_cells(_mover(layout, obj), target):
        return True
    if not reaches_alone(layout, robot, moving, target):
        return False
    others = tuple(c for k, c in enumerate(objects) if k != obj)
    if reaches_alone(layout.with_walls(others), robot, moving, target):
        return True
    return _search(layout, robot, objects, obj, target, budget)


def _search(layout: Layout, robot: int, objects: tuple[int, ...], obj: int | None, target: int,
            budget: int) -> bool | None:
    """`lone_reach`'s best-first search once the cheap checks leave the question open."""
    nb, nb_obj = neighbour_tables(layout)
    adjacent = distance_to_adjacent(layout)
    moves_on = _mover(layout, obj)
    way = arrival_distance(moves_on)[:, target]
    arrived = {int(c) for c in arrival_cells(moves_on, target)}

    def h(state: tuple[int, ...]) -> int:
        if obj is None:
            return int(way[state[0]])
        return int(way[state[1 + obj]] + adjacent[state[0], state[1 + obj]])

    start = (robot, *objects)
    seen = {start}
    heap = [(h(start), 0, start)]
    count = 0
    while heap:
        _, _, state = heapq.heappop(heap)
        if (state[0] if obj is None else state[1 + obj]) in arrived:
            return True
        count += 1
        if count > budget:
            return None
        cells = state[1:]
        for a in range(1, N_ACTIONS):
            t = int(nb[state[0], a])
            if t < 0:
                continue
            if t in cells:
                k = cells.index(t)
                b = int(nb_obj[t, a])
                if b < 0 or b in cells:
                    continue
                nxt = (t, *cells[:k], b, *cells[k + 1:])
            else:
                nxt = (t, *cells)
            if nxt not in seen:
                seen.add(nxt)
                heapq.heappush(heap, (h(nxt), len(seen), nxt))
    return False


@lru_cache(maxsize=256)
def delivery_steps(layout: Layout, target: int) -> np.ndarray:
    """Int array ``[n_cells, n_cells]`` (robot, object): the fewest steps in which a lone robot brings the
    object to ``target`` (`arrival_cells`: beside a landmark) and stands beside it, moves and pushes alike;
    `UNREACHABLE` where it never can
    (an object in a corner, say).

    Breadth-first search backwards from the delivered states on `push_transitions`. Where the object can
    follow its free geodesic with the robot behind it, this is the robot's steps to stand beside the
    object plus the object's free distance; it is more where the robot must walk round to push the other
    way, or the route runs along a wall it cannot get behind.
    """
    nc = layout.n_cells
    trans = push_transitions(layout)
    robot, obj = np.divmod(np.arange(nc * nc), nc)
    done = (np.isin(obj, arrival_cells(layout.object_layout, target))
            & (distance_to_adjacent(layout)[robot, obj] == 0)
            & ~layout.blocked_mask[robot] & (robot != obj))
    dist = np.where(done, 0, UNREACHABLE).astype(np.int64)
    while True:
        nxt = np.minimum(dist, dist[trans[:, 1:]].min(axis=1) + 1)
        nxt[done] = 0
        if np.array_equal(nxt, dist):
            break
        dist = nxt
    dist = np.minimum(dist, UNREACHABLE).reshape(nc, nc)
    dist.setflags(write=False)
    return dist
