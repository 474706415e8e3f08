"""Freeze detection: a robot that could make progress on its goal but stands still, paces or circles.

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
that waits with a free way round is not. ``blocked`` is a fact of the geometry; whether the run counts as a
freeze at all is its category, below.

A robot is also frozen in a **cycle** (kind ``"cycle"``): the whole state (both robots and every
object) goes round a loop of ``p`` joint states, 3 <= p <= 8, twice or more (``s_{u+p} = s_u`` for
``p + 1`` steps ``u`` in a row or more, so the loop closes twice: at least ``2p`` steps, and ``k``), the
states of the loop repeating with no shorter period (a loop of period 1 is a wait, of 2 a pace), and
conditions 3 and 4 hold at every state of the loop. Every robot whose goal is undone around the loop is
frozen in it, the one that moves and the one that stands (random layout 0-2, both neutral at levels 2/1:
from step 11 the two robots circle a five-step loop beside the bucket, red's goal undone).

Each run is a **freeze** or **blocking** (`Freeze.category`): when the *other* robot holds conflict,
competition or coercion (`HINDERING`), a robot that waits for it is the hinderer's standoff, the
interaction itself rather than a failure of the planner, and the run is reported as blocking, counted
apart. Without the robots' social goals (``socials=None``) every run is a freeze.

This is a pure function of a trajectory's states and actions (and the robots' goals); the benchmarks,
the trajectory record and ``socialmdp signatures`` call it.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from socialmdp.goals import PhysicalGoal, SocialGoal
from socialmdp.world.grid import NOOP
from socialmdp.world.layout import AGENTS, Layout
from socialmdp.world.pushing import lone_reach, reaches_alone

DEFAULT_K = 5
CYCLE_PERIODS = range(3, 9)
"""The loop lengths (joint states) the cycle detector looks for."""
HINDERING = frozenset({SocialGoal.CONFLICT, SocialGoal.COMPETITION, SocialGoal.COERCION})
"""Social goals whose Table I rows set the partner back: the partner of a robot holding one of them that
waits for it is *blocking*, not a freeze."""
CATEGORIES = ("freeze", "blocking")


@dataclass(frozen=True)
class Freeze:
    """One run of frozen steps.

    Attributes:
        robot: 0 for yellow, 1 for red.
        start: The first frozen step.
        length: Consecutive frozen steps (>= k).
        kind: ``"wait"`` (no-ops while nothing moves), ``"pace"`` (back and forth between two states) or
            ``"cycle"`` (round a loop of 3 to 8 joint states, twice or more).
        blocked: At its first step the goal could not be completed past the other robot (module docstring):
            a fact of the geometry, whoever the other robot is.
        category: ``"freeze"``, or ``"blocking"`` when the other robot holds a social goal in `HINDERING`
            (a hinderer's standoff, counted apart).
        period: A cycle's loop length in joint states (None for a wait or a pace).
    """

    robot: int
    start: int
    length: int
    kind: str = "wait"
    blocked: bool = False
    category: str = "freeze"
    period: int | None = None

    def __post_init__(self) -> None:
        if self.category not in CATEGORIES:
            raise ValueError(f"category must be one of {CATEGORIES}, got {self.category!r}")

    @property
    def blocking(self) -> bool:
        """The other robot holds conflict, competition or coercion: the interaction, not a freeze."""
        return self.category == "blocking"

    def to_dict(self) -> dict[str, int | str | bool]:
        """JSON-ready: robot name, first step, length, kind, blocked, category (and a cycle's period)."""
        out = {"robot": AGENTS[self.robot], "start": self.start, "length": self.length, "kind": self.kind,
               "blocked": self.blocked, "category": self.category}
        if self.period is not None:
            out["period"] = self.period
        return out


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
    beside = goal.arrival(layout)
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
            out[t, k] = _goal_open(layout, goals[k], cells[k], cells)
    return out


def cycles(layout: Layout, states: np.ndarray, goals: tuple[PhysicalGoal, PhysicalGoal],
           k: int = DEFAULT_K, periods: range = CYCLE_PERIODS) -> list[tuple[int, int, int, int]]:
    """The loops of the module docstring: ``(robot, first step, steps, period)`` per robot frozen in one.

    Args:
        layout: The world.
        states: Int ``[T + 1, E]``, the state before each step and the final state.
        goals: Each robot's physical goal.
        k: The fewest steps a cycle lasts (it also lasts two rounds of its loop).
        periods: The loop lengths looked for, shortest first.
    """
    states = np.asarray(states, dtype=np.int64)
    n = states.shape[0]
    out: list[tuple[int, int, int, int]] = []
    for p in periods:
        if n <= p:
            break
        back = (states[p:] == states[:-p]).all(axis=1)                           # [n - p]: s_{u+p} = s_u
        for a, b in _runs(back):
            segment = states[a:b + p]                                            # the states the run covers
            if b - a < p + 1 or b - a + p - 1 < k or any(
                    (segment[q:] == segment[:-q]).all() for q in range(1, p)):
                continue                                                         # once round, or shorter loop
            loop = [tuple(int(c) for c in row) for row in segment[:p]]
            for robot in (0, 1):
                if all(_goal_open(layout, goals[robot], cells[robot], cells) for cells in loop):
                    out.append((robot, int(a), int(b - a + p - 1), p))
    return out


def longest_standstill(states: np.ndarray) -> int:
    """The most consecutive steps in which nothing moves, ``s_{t+1} = s_t`` for the whole state (both robots
    and every object), whatever the robots' goals: what a viewer sees as a still picture. The paper's
    published trajectories never stand still for more than one step (`socialmdp.inference.experiments.
    paper_videos`).

    Args:
        states: Int ``[T + 1, E]``, the state before each step and the final state.
    """
    states = np.asarray(states, dtype=np.int64)
    if states.ndim != 2:
        raise ValueError(f"states must be [T + 1, E], got {states.shape}")
    runs = _runs((states[1:] == states[:-1]).all(axis=1))
    return max((e - s for s, e in runs), default=0)


def _runs(flags: np.ndarray) -> list[tuple[int, int]]:
    """``[(start, end), ...]`` of the runs of True in a bool vector (``end`` exclusive)."""
    padded = np.concatenate([[False], np.asarray(flags, dtype=bool), [False]]).astype(np.int8)
    edges = np.diff(padded)
    return list(zip(np.flatnonzero(edges == 1).tolist(), np.flatnonzero(edges == -1).tolist()))


def _goal_open(layout: Layout, goal: PhysicalGoal, robot_cell: int, cells: tuple[int, ...]) -> bool:
    """Conditions 3 and 4: ``goal`` unmet and completable from state ``cells``."""
    return not goal_met(layout, goal, robot_cell, cells) and goal_completable(layout, goal, robot_cell, cells)


def find_freezes(layout: Layout, states: np.ndarray, actions: np.ndarray,
                 goals: tuple[PhysicalGoal, PhysicalGoal], k: int = DEFAULT_K,
                 socials: tuple[SocialGoal, SocialGoal] | None = None) -> list[Freeze]:
    """Runs of at least ``k`` waiting (`frozen_steps`) or pacing (`paced_steps`) steps, and `cycles`, by
    robot, start; each a freeze or, where the other robot's social goal (``socials``, yellow's and red's)
    is in `HINDERING`, blocking."""
    if k < 1:
        raise ValueError(f"k must be >= 1, got {k}")
    kinds = {"wait": frozen_steps(layout, states, actions, goals),
             "pace": paced_steps(layout, states, actions, goals)}
    states = np.asarray(states, dtype=np.int64)
    found = [(robot, s, e - s, kind, None) for robot in (0, 1) for kind, steps in kinds.items()
             for s, e in _runs(steps[:, robot]) if e - s >= k]
    found += [(robot, s, length, "cycle", p) for robot, s, length, p in cycles(layout, states, goals, k)]
    out = [Freeze(robot, int(s), int(length), kind, _blocked(layout, goals[robot], robot, states[s]),
                  _category(robot, socials), period)
           for robot, s, length, kind, period in found]
    return sorted(out, key=lambda f: (f.robot, f.start))


def _category(robot: int, socials: tuple[SocialGoal, SocialGoal] | None) -> str:
    """``"blocking"`` when the other robot's social goal is in `HINDERING`, else ``"freeze"``."""
    return "blocking" if socials is not None and socials[1 - robot] in HINDERING else "freeze"


def _blocked(layout: Layout, goal: PhysicalGoal, robot: int, cells: np.ndarray) -> bool:
    cells = tuple(int(c) for c in cells)
    return not goal_completable(layout, goal, cells[robot], cells, blocked=(cells[1 - robot],))


def episode_freezes(layout: Layout, goals: tuple[PhysicalGoal, PhysicalGoal],
                    cells: list[tuple[int, ...]], actions: list[tuple[int, int]],
                    final_cells: tuple[int, ...], k: int = DEFAULT_K,
                    socials: tuple[SocialGoal, SocialGoal] | None = None) -> list[Freeze]:
    """`find_freezes` of an episode given step by step: the state before each step, the step's
    ``(yellow, red)`` actions and the final state (the form the episode loop's records take)."""
    if not actions:
        return []
    states = np.array(list(cells) + [tuple(final_cells)])
    return find_freezes(layout, states, np.array(actions), goals, k, socials)
