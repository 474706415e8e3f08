"""Freeze detection: a robot that could make progress on its goal but stands still while nothing moves.

A robot is **frozen** over steps ``t .. t+k-1`` when, at each of them,

1. it chose no-op,
2. nothing moved: the state after the step equals the state before it (so the other robot
   waited, or bumped, too),
3. its physical goal is unmet: its object is not on its landmark (for a "reach" goal: the robot is
   not on the landmark). A delivered object counts as done whoever stands next to it, although the
   agent-centric reward still pays its owner more for standing beside it: a viewer sees the goal done.
4. its goal is reachable in the world as it is: alone (the other robot absent), it could still
   bring its object onto its landmark, pushing the other objects from where they lie, or walk to the
   landmark (`world.pushing.lone_reach`; a search that passes its budget undecided counts as
   reachable, so the budget never hides a freeze). An object wedged by another, for good, is no freeze.

A run of at least ``k`` such steps is one `Freeze` of kind ``"wait"``. A robot that **paces** is
frozen too (kind ``"pace"``): it moves at step ``t`` but only back and forth, the whole state
returning to what it was two steps before (``s_{t+1} = s_{t-1}`` or ``s_{t+2} = s_t``, with
``s_{t+1} != s_t``), no object moving, and conditions 3 and 4 hold. To a viewer it is the same
robot that gets nowhere with its goal undone (scenario 38: yellow steps left and right beside red
for 20 steps); the no-op rule alone would miss it.

A freeze is **blocked** when, at its first step, the goal could not be completed with the other robot
standing where it stands (its cell a wall, condition 4 otherwise unchanged; undecided is not blocked):
every way to the goal passes through the other robot, so the frozen robot can only wait for it to move.
A standoff with a blocker (a competitor or conflicter holding the cell a push needs) is blocked; a robot
that waits with a free way round is not, and that is the planner's freeze proper.

This is a pure function of a trajectory's states and actions; the benchmarks and the trajectory
record call it.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from socialmdp.rewards import PhysicalGoal
from socialmdp.world.grid import NOOP
from socialmdp.world.layout import AGENTS, Layout
from socialmdp.world.pushing import lone_reach, reaches_alone

DEFAULT_K = 5


@dataclass(frozen=True)
class Freeze:
    """One run of frozen steps.

    Attributes:
        robot: 0 for yellow, 1 for red.
        start: The first frozen step.
        length: Consecutive frozen steps (>= k).
        kind: ``"wait"`` (no-ops while nothing moves) or ``"pace"`` (back and forth between two states).
        blocked: At its first step the goal could not be completed past the other robot (module docstring).
    """

    robot: int
    start: int
    length: int
    kind: str = "wait"
    blocked: bool = False

    def to_dict(self) -> dict[str, int | str | bool]:
        """JSON-ready: robot name, first step, length, kind, blocked."""
        return {"robot": AGENTS[self.robot], "start": self.start, "length": self.length, "kind": self.kind,
                "blocked": self.blocked}


def goal_reachable(layout: Layout, goal: PhysicalGoal, robot_cell: int, cells: tuple[int, ...],
                   blocked: tuple[int, ...] = ()) -> bool:
    """Can a lone robot at ``robot_cell`` still complete ``goal`` from state ``cells`` with the other
    objects absent (walls also on the ``blocked`` cells)? The agent's near-tie rule asks this; the freeze
    conditions ask `goal_completable`, which keeps the other objects in the way."""
    layout = layout.with_walls(blocked) if blocked else layout
    target = layout.landmark_cell(goal.landmark)
    return all(reaches_alone(layout, int(robot_cell), None if part.obj is None else
                             int(cells[2 + layout.object_index(part.obj)]), target)
               for part in goal.parts if not goal_met(layout, part, robot_cell, cells))


def goal_met(layout: Layout, goal: PhysicalGoal, robot_cell: int, cells: tuple[int, ...]) -> bool:
    """Condition 3's opposite: ``goal``'s objects are beside its landmark (a "reach" goal: the robot is)."""
    beside = layout.beside(layout.landmark_cell(goal.landmark))
    if not goal.objects:
        return int(robot_cell) in beside
    return all(int(cells[2 + layout.object_index(o)]) in beside for o in goal.objects)


@lru_cache(maxsize=4096)
def goal_completable(layout: Layout, goal: PhysicalGoal, robot_cell: int, cells: tuple[int, ...],
                     blocked: tuple[int, ...] = ()) -> bool:
    """Condition 4: can a lone robot at ``robot_cell`` still complete ``goal`` from state ``cells``, pushing
    the other objects from where they lie (walls also on the ``blocked`` cells)? Undecided counts as yes."""
    layout = layout.with_walls(blocked) if blocked else layout
    objects = tuple(int(c) for c in cells[2:])
    target = layout.landmark_cell(goal.landmark)
    return all(lone_reach(layout, int(robot_cell), objects,
                          None if part.obj is None else layout.object_index(part.obj), target) is not False
               for part in goal.parts if not goal_met(layout, part, robot_cell, cells))


def frozen_steps(layout: Layout, states: np.ndarray, actions: np.ndarray,
                 goals: tuple[PhysicalGoal, PhysicalGoal]) -> np.ndarray:
    """Bool ``[T, 2]``: steps at which each robot meets the four conditions of the module docstring.

    Args:
        layout: The world.
        states: Int ``[T + 1, E]``, the state before each step and the final state.
        actions: Int ``[T, 2]``, the ``(yellow, red)`` actions of each step.
        goals: Each robot's physical goal.
    """
    states, actions = _checked(states, actions)
    before = states[:-1]
    still = (states[1:] == before).all(axis=1)                                  # [T]
    waits = (actions == NOOP) & still[:, None]                                   # [T, 2]
    return _open_goal(layout, states, goals, waits)


def paced_steps(layout: Layout, states: np.ndarray, actions: np.ndarray,
                goals: tuple[PhysicalGoal, PhysicalGoal]) -> np.ndarray:
    """Bool ``[T, 2]``: steps at which each robot paces (the module docstring), same arguments as
    `frozen_steps`."""
    states, actions = _checked(states, actions)
    T = actions.shape[0]
    def same(a: np.ndarray, b: np.ndarray) -> np.ndarray:
        return (states[a] == states[b]).all(axis=1)

    t = np.arange(T)
    back = np.zeros(T, dtype=bool)
    back[1:] = same(t[1:] + 1, t[1:] - 1)                                        # s_{t+1} = s_{t-1}
    ahead = np.zeros(T, dtype=bool)
    ahead[:-1] = same(t[:-1] + 2, t[:-1])                                        # s_{t+2} = s_t
    objects_still = (states[1:, 2:] == states[:-1, 2:]).all(axis=1)
    cycle = (back | ahead) & ~same(t + 1, t) & objects_still                     # [T]
    moved = states[1:, :2] != states[:-1, :2]                                    # [T, 2]
    return _open_goal(layout, states, goals, cycle[:, None] & moved)


def _checked(states: np.ndarray, actions: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    states = np.asarray(states, dtype=np.int64)
    actions = np.asarray(actions, dtype=np.int64)
    if states.ndim != 2 or actions.ndim != 2 or states.shape[0] != actions.shape[0] + 1:
        raise ValueError(f"states must be [T + 1, E] and actions [T, 2], "
                         f"got {states.shape} and {actions.shape}")
    return states, actions


def _open_goal(layout: Layout, states: np.ndarray, goals: tuple[PhysicalGoal, PhysicalGoal],
               candidate: np.ndarray) -> np.ndarray:
    """``candidate [T, 2]`` where, before the step, the robot's goal is unmet and completable
    (conditions 3 and 4)."""
    before = states[:-1]
    out = np.zeros(candidate.shape, dtype=bool)
    for k in (0, 1):
        for t in np.flatnonzero(candidate[:, k]):
            cells = tuple(int(c) for c in before[t])
            out[t, k] = (not goal_met(layout, goals[k], cells[k], cells)
                         and goal_completable(layout, goals[k], cells[k], cells))
    return out


def find_freezes(layout: Layout, states: np.ndarray, actions: np.ndarray,
                 goals: tuple[PhysicalGoal, PhysicalGoal], k: int = DEFAULT_K) -> list[Freeze]:
    """Runs of at least ``k`` waiting (`frozen_steps`) or pacing (`paced_steps`) steps, by robot, start."""
    if k < 1:
        raise ValueError(f"k must be >= 1, got {k}")
    kinds = {"wait": frozen_steps(layout, states, actions, goals),
             "pace": paced_steps(layout, states, actions, goals)}
    out = []
    for robot in (0, 1):
        for kind, steps in kinds.items():
            padded = np.concatenate([[False], steps[:, robot], [False]]).astype(np.int8)
            edges = np.diff(padded)
            starts, ends = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)
            out += [Freeze(robot, int(s), int(e - s), kind, _blocked(layout, goals[robot], robot, states[s]))
                    for s, e in zip(starts, ends) if e - s >= k]
    return sorted(out, key=lambda f: (f.robot, f.start))


def _blocked(layout: Layout, goal: PhysicalGoal, robot: int, cells: np.ndarray) -> bool:
    cells = tuple(int(c) for c in cells)
    return not goal_completable(layout, goal, cells[robot], cells, blocked=(cells[1 - robot],))


def episode_freezes(layout: Layout, goals: tuple[PhysicalGoal, PhysicalGoal],
                    cells: list[tuple[int, ...]], actions: list[tuple[int, int]],
                    final_cells: tuple[int, ...], k: int = DEFAULT_K) -> list[Freeze]:
    """`find_freezes` of an episode given step by step: the state before each step, the step's
    ``(yellow, red)`` actions and the final state (the form the episode loop's records take)."""
    if not actions:
        return []
    states = np.array(list(cells) + [tuple(final_cells)])
    return find_freezes(layout, states, np.array(actions), goals, k)
