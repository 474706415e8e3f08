"""The joint transition: both robots act at once; moving into an object pushes it one cell.

This is the one transition function of the package: the planner, the simulator's discrete
reference and the tests all call `step_batch` (or `step`, its one-state form).

Rules, applied to both robots simultaneously and independently of their order:

1. ``noop`` keeps a robot where it is.
2. A move is *individually valid* when its target cell is on the grid, not a wall, and not
   the other robot's current cell (no swaps, no following into a cell being vacated).
   If an object stands on the target, the move is a push: it is valid only when the cell
   beyond (same direction) is on the grid, not a wall, holds no object and no robot.
3. Two individually valid moves *conflict* when they claim a common cell: the same target
   (including the same object to push), or one robot's target is the cell the other's
   object is pushed into, or both push objects into the same cell. In a conflict yellow's
   move goes through and red's fails. (Letting both fail is the symmetric rule, but two
   deterministic planners then bump into each other forever: each expects the other to
   yield. A fixed priority keeps the transition deterministic and breaks the deadlock.)
4. A failed move leaves the robot (and any object it pushed against) where it was.
"""

from __future__ import annotations

import numpy as np

from socialmdp.world.grid import NOOP, neighbour_table
from socialmdp.world.layout import Layout


def step_batch(layout: Layout, cells: np.ndarray, actions: np.ndarray) -> np.ndarray:
    """Apply joint actions to many states at once.

    Args:
        layout: The world.
        cells: Int array ``[N, E]``, per state the cells of ``(yellow, red, *objects)``.
        actions: Int array ``[N, 2]``, the actions of ``(yellow, red)``.

    Returns:
        Int array ``[N, E]`` of next states.
    """
    cells = np.asarray(cells, dtype=np.int64)
    actions = np.asarray(actions, dtype=np.int64)
    if cells.ndim != 2 or cells.shape[1] != layout.n_entities:
        raise ValueError(f"cells must have shape [N, {layout.n_entities}], got {cells.shape}")
    if actions.shape != (cells.shape[0], 2):
        raise ValueError(f"actions must have shape [{cells.shape[0]}, 2], got {actions.shape}")
    nb = neighbour_table(layout)
    n = cells.shape[0]
    rows = np.arange(n)
    objs = cells[:, 2:]                                                  # [N, O]

    target = np.empty((2, n), dtype=np.int64)
    beyond = np.full((2, n), -1, dtype=np.int64)
    pushed = np.full((2, n), -1, dtype=np.int64)                         # object index or -1
    valid = np.zeros((2, n), dtype=bool)
    for k in (0, 1):
        here, other = cells[:, k], cells[:, 1 - k]
        t = nb[here, actions[:, k]]
        target[k] = t
        hit = (objs == t[:, None]) & (t[:, None] >= 0)                   # [N, O]
        has_obj = hit.any(axis=1)
        pushed[k] = np.where(has_obj, hit.argmax(axis=1), -1)
        b = np.where(has_obj & (t >= 0), nb[np.clip(t, 0, None), actions[:, k]], -1)
        beyond[k] = b
        b_free = (b >= 0) & ~(objs == b[:, None]).any(axis=1) & (b != here) & (b != other)
        valid[k] = (actions[:, k] != NOOP) & (t >= 0) & (t != other) & (~has_obj | b_free)

    push0, push1 = pushed[0] >= 0, pushed[1] >= 0
    conflict = valid[0] & valid[1] & (
        (target[0] == target[1])
        | (push0 & (beyond[0] == target[1]))
        | (push1 & (beyond[1] == target[0]))
        | (push0 & push1 & (beyond[0] == beyond[1])))
    ok = valid.copy()
    ok[1] &= ~conflict                                                   # yellow has priority

    out = cells.copy()
    for k in (0, 1):
        out[:, k] = np.where(ok[k], target[k], cells[:, k])
        moved = ok[k] & (pushed[k] >= 0)
        out[rows[moved], 2 + pushed[k][moved]] = beyond[k][moved]
    return out


def step(layout: Layout, cells: tuple[int, ...], actions: tuple[int, int]) -> tuple[int, ...]:
    """One state, one joint action: `step_batch` on a batch of one."""
    nxt = step_batch(layout, np.asarray([cells]), np.asarray([actions]))
    return tuple(int(c) for c in nxt[0])
