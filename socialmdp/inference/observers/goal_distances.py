"""How far a state is from a physical goal, for watching robots: each object's way and the work left.

A goal is a landmark L and its objects (the paper's tree: the water bucket; its construction site: the axe
and the log), each delivered on a free cell beside L (`socialmdp.rewards.PhysicalGoal`). Shapes: ``cells``
is ``[N, E]`` (``(yellow, red, *objects)`` per state), results are per state.

    way(o, L)      = D_adj[o, L]      the object's geodesic steps to beside L (0: delivered)
    work_left(k, g) = sum over the undelivered o of g of way(o, L)
                      + min over them of D_adj[k, o]      (robot k's steps to stand next to the nearest)

For a reach goal (no objects) the work left is robot k's way to beside L. For a goal of one object it is the
paper's agent-centric distance, and 0 once the object is delivered. This is the yardstick of the behaviour
signatures (docs/SIGNATURES.md); it is not r(g)'s d (`socialmdp.rewards.reward_distance`), a reward setting.
"""

from __future__ import annotations

import numpy as np

from socialmdp.rewards import PhysicalGoal
from socialmdp.world.grid import UNREACHABLE, distance_to_adjacent
from socialmdp.world.layout import AGENTS, Layout

N_ROBOTS = len(AGENTS)
"""Objects' columns in ``cells`` follow the two robots'."""


def object_columns(layout: Layout, goal: PhysicalGoal) -> np.ndarray:
    """Int ``[O_g]``: the columns of ``cells`` that hold the goal's objects."""
    return np.array([N_ROBOTS + layout.object_index(o) for o in goal.objects], dtype=np.int64)


def object_ways(layout: Layout, goal: PhysicalGoal, cells: np.ndarray) -> np.ndarray:
    """Int ``[N, O_g]``: each object of ``goal``'s way to beside its landmark in the states ``cells`` (on the
    cells objects may enter, `Layout.object_layout`)."""
    cells = np.asarray(cells, dtype=np.int64)
    target = layout.landmark_cell(goal.landmark)
    return distance_to_adjacent(layout.object_layout)[cells[:, object_columns(layout, goal)], target]


def work_left(layout: Layout, goal: PhysicalGoal, agent: int, cells: np.ndarray) -> np.ndarray:
    """Int ``[N]``: the work left to robot ``agent`` on ``goal`` in each state (module docstring)."""
    cells = np.asarray(cells, dtype=np.int64)
    adjacent = distance_to_adjacent(layout)
    robot = cells[:, agent]
    if not goal.objects:
        return adjacent[robot, layout.landmark_cell(goal.landmark)]
    ways = object_ways(layout, goal, cells)                                    # [N, O_g]
    open_ = ways > 0
    walk = adjacent[robot[:, None], cells[:, object_columns(layout, goal)]]    # [N, O_g]
    nearest = np.where(open_, walk, UNREACHABLE).min(axis=1)
    return np.where(open_, ways, 0).sum(axis=1) + np.where(open_.any(axis=1), nearest, 0)
