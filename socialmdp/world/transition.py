"""The joint transition: both robots act at once; moving into an object pushes it one cell.

This is the one transition function of the package: the planner, the simulator's discrete
reference and the tests all call `step_batch` (or `step`, its one-state form, or `step_all`,
every joint action at once, which the planner's graph uses).

Rules, applied to both robots simultaneously and independently of their order:

1. ``noop`` keeps a robot where it is.
2. A move is *individually valid* when its target cell is on the grid, not a wall, and not
   the other robot's current cell (no swaps, no following into a cell being vacated).
   If an object stands on the target, the move is a push: it is valid only when the cell
   beyond (same direction) is one objects may enter (`Layout.object_layout`: on the grid, not a
   wall, not within the layout's object margin), and holds no object and no robot.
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

from socialmdp.world.grid import N_ACTIONS, NOOP, neighbour_tables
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
    tables = neighbour_tables(layout)
    moves = [_own_move(tables, cells, actions[:, k], k) for k in (0, 1)]
    return _resolve(cells, *(np.stack(part) for part in zip(*moves)))


def step_all(layout: Layout, cells: np.ndarray) -> np.ndarray:
    """Every joint action from many states: ``out[s, a_y, a_r] = step_batch(cells[s], (a_y, a_r))``.

    The same rules as `step_batch`, cheaper: a robot's own move (rule 2) does not depend on the other's
    action, so it is worked out once per state and own action and only rules 3-4 run per joint action.

    Args:
        layout: The world.
        cells: Int array ``[N, E]`` of states.

    Returns:
        Int array ``[N, A, A, E]`` of next states.
    """
    cells = np.asarray(cells, dtype=np.int64)
    if cells.ndim != 2 or cells.shape[1] != layout.n_entities:
        raise ValueError(f"cells must have shape [N, {layout.n_entities}], got {cells.shape}")
    tables = neighbour_tables(layout)
    n, a = cells.shape[0], N_ACTIONS
    each = np.repeat(cells, a, axis=0)                                   # [N*A, E], own action fastest
    own = np.tile(np.arange(a), n)
    parts = []
    for k in (0, 1):
        move = [x.reshape(n, a) for x in _own_move(tables, each, own, k)]
        # yellow's own action is the middle axis of [N, A_y, A_r], red's the last
        shape = (n, a, 1) if k == 0 else (n, 1, a)
        parts.append([np.broadcast_to(x.reshape(shape), (n, a, a)).ravel() for x in move])
    joint = np.repeat(cells, a * a, axis=0)
    out = _resolve(joint, *(np.stack(part) for part in zip(*parts)))
    return out.reshape(n, a, a, cells.shape[1])


def _own_move(tables: tuple[np.ndarray, np.ndarray], cells: np.ndarray, action: np.ndarray,
              k: int) -> tuple[np.ndarray, ...]:
    """Rule 2 for robot ``k`` taking ``action [N]`` in ``cells [N, E]``, whatever the other does; ``tables``
    the neighbour tables of the robots' layout and of the objects' (`Layout.object_layout`).

    Returns:
        ``(target, beyond, pushed, valid)``, each ``[N]``: the cell it moves to (-1 off the grid or
        into a wall), the cell its pushed object would go to (-1 if none), that object's index (-1 if
        none), and whether the move is individually valid.
    """
    here, other = cells[:, k], cells[:, 1 - k]
    objs = cells[:, 2:]                                                  # [N, O]
    nb, nb_obj = tables
    t = nb[here, action]
    hit = (objs == t[:, None]) & (t[:, None] >= 0)                       # [N, O]
    has_obj = hit.any(axis=1)
    pushed = np.where(has_obj, hit.argmax(axis=1), -1)
    b = np.where(has_obj & (t >= 0), nb_obj[np.clip(t, 0, None), action], -1)
    b_free = (b >= 0) & ~(objs == b[:, None]).any(axis=1) & (b != here) & (b != other)
    valid = (action != NOOP) & (t >= 0) & (t != other) & (~has_obj | b_free)
    return t, b, pushed, valid


def _resolve(cells: np.ndarray, target: np.ndarray, beyond: np.ndarray, pushed: np.ndarray,
             valid: np.ndarray) -> np.ndarray:
    """Rules 3-4: both robots' individually valid moves ``[2, N]`` (`_own_move`), conflicts to yellow,
    carried out on ``cells [N, E]``."""
    rows = np.arange(cells.shape[0])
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
