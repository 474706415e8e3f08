"""Plan step to controller tasks: the one place where a discrete action becomes a robot task.

For each robot, its discrete action at the observed state becomes a short sequence of controller tasks
(`controllers.tasks`), in world coordinates of the scene (see `socialmdp.physical.scene`):

- ``noop`` -> ``Hold(hold_time)``: stand still for a while, so that a waiting step is visible in a video.
- a move into a free cell -> ``GoTo`` the centre of the next cell (any heading).
- a move into a cell holding an object -> one ``Push`` of that object to the centre of the cell beyond,
  along the move's axis, released at the centre of the cell the object left: after delivering, the robot
  backs straight along the axis to that centre without turning (at contact it stands 0.11-0.25 m past it,
  since every robot-plus-object half extent along a push axis is under one cell), so it never sweeps the
  object or a wall beside it.
- a move the discrete rules say fails (into a wall or off the grid, a push against a wall, an object or a
  robot, a cell the other robot holds, or a contest that yellow wins): by default ``Hold`` (policy
  ``"hold"``): the plan's own model says the robot stays, so the robots do not bump into each other or into
  walls for nothing, and the physical run tests the moves that the discrete world carries out. With policy
  ``"attempt"`` the robot tries the move anyway (a ``GoTo`` or ``Push`` toward the blocked cell, whose
  centre may lie in a wall or off the grid) and physics decides; the controller then fails the task
  (a stalled push, an exhausted time budget) and the episode goes on from whatever state results.

Which moves go through is decided by `socialmdp.world.transition.step`, the one joint transition.

Recovery. A move or push that failed or timed out is reported, and the next decision is taken from the
observed state as always; if the planner then asks the same robot for the same action from the same
observed cells, the command is never re-issued unchanged. `Retries` counts, per robot, how many times in a
row that (cells, action) has failed, and ``tasks_for_step(..., retries=...)`` varies the command:

- retry 1, 3, 5, ...: first a ``GoTo`` to the centre of the robot's own cell facing the move's axis
  (re-centring a robot left off-centre or turned, the state the controllers start from), then the move;
- retry 2, 4, ...: ``Hold`` for a step (a robot or object in the way may move off), note ``"held: retry"``.

An object left between cells is read back into its nearest free cell (`episode.observed_state`, with the
entity listed as ``uncertain``); the next push of it re-aims its line at the next cell's centre (the push
primitive steers the object onto the line through the target), so it is re-centred by being pushed.
A robot with a physics fault (`socialmdp.physical.faults`: flipped or stuck) holds: it cannot drive.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from controllers.tasks import GoTo, Hold, Push, Task
from socialmdp.physical.defaults import DEFAULT_HOLD_TIME, INFEASIBLE_POLICIES
from socialmdp.physical.scene import Scene
from socialmdp.world.grid import ACTION_DELTAS, ACTIONS, NOOP
from socialmdp.world.layout import AGENTS, Layout
from socialmdp.world.transition import step


@dataclass(frozen=True)
class RobotTask:
    """What one robot does in one discrete step.

    Attributes:
        robot: ``"yellow"`` or ``"red"``.
        action: Its discrete action index (into ``ACTIONS``).
        kind: ``"hold"``, ``"goto"`` or ``"push"``: the kind of its main task.
        tasks: Controller tasks to run one after the other.
        feasible: Whether the discrete transition carries the action out (a ``noop`` is feasible).
        pushed: Name of the object the robot pushes (or tries to push), else None.
        target_cell: Cell the robot should end in, as the discrete transition predicts.
        object_target_cell: Cell the pushed object should end in, for a feasible push; else None.
        note: Why the task is what it is, for reports (e.g. "held: move into a wall").
    """

    robot: str
    action: int
    kind: str
    tasks: tuple[Task, ...]
    feasible: bool
    pushed: str | None
    target_cell: int
    object_target_cell: int | None
    note: str

    @property
    def action_name(self) -> str:
        return ACTIONS[self.action]


@dataclass(frozen=True)
class Recovery:
    """What the recovery rules (module docstring) ask of one step's commands.

    Attributes:
        retries: Per robot ``(yellow, red)``, how many times in a row this command from these cells failed.
        disabled: Per robot, whether a physics fault (flipped, stuck) keeps it from driving.
    """

    retries: tuple[int, int] = (0, 0)
    disabled: tuple[bool, bool] = (False, False)


NO_RECOVERY = Recovery()
"""A first attempt by two working robots."""


@dataclass
class Retries:
    """How many times in a row each robot's command from one observed state has failed (see the module).

    `update` after each step with its start cells, actions and outcomes; `for_step` gives the counts that
    `tasks_for_step` takes for the next step. A success, another action or other cells reset a robot's count
    (a retry's hold is no success: the count goes on, so the plain command is not tried again from there).
    """

    _last: list[tuple[tuple[int, ...], int] | None] = field(default_factory=lambda: [None, None])
    _count: list[int] = field(default_factory=lambda: [0, 0])

    def for_step(self, cells: tuple[int, ...], actions: tuple[int, int]) -> tuple[int, int]:
        """Retries of each robot's command if the step starts in ``cells`` with ``actions``."""
        key = tuple(int(c) for c in cells)
        out = [self._count[k] if self._last[k] == (key, int(a)) else 0 for k, a in enumerate(actions)]
        return out[0], out[1]

    def update(self, cells: tuple[int, ...], actions: tuple[int, int], outcomes: tuple[str, str]) -> None:
        """Record a step: ``outcomes[k]`` is ``"done"``, ``"failed"`` or ``"timeout"``."""
        counts = self.for_step(cells, actions)
        key = tuple(int(c) for c in cells)
        for k, (a, outcome) in enumerate(zip(actions, outcomes, strict=True)):
            held = counts[k] > 0 and counts[k] % 2 == 0  # a retry hold did not carry the move out either
            failed = (outcome != "done" or held) and int(a) != NOOP
            self._last[k] = (key, int(a)) if failed else None
            self._count[k] = counts[k] + 1 if failed else 0


def offset_center(scene: Scene, cell: int, action: int, cells: int = 1) -> tuple[float, float]:
    """World ``(x, y)`` of the point ``cells`` cells from ``cell``'s centre in the direction of ``action``.

    Unlike `socialmdp.physical.scene.cell_center` this works for points on walls or off the grid (the
    target of an attempted infeasible move).
    """
    x, y = scene.cell_centers[int(cell)]
    dx, dy = move_axis(action)
    return float(x + dx * cells * scene.cell_size), float(y + dy * cells * scene.cell_size)


def move_axis(action: int) -> tuple[float, float]:
    """Unit world direction ``(dx, dy)`` of a move: "up" (row - 1) is +y, "right" (col + 1) is +x."""
    d_row, d_col = (int(v) for v in ACTION_DELTAS[action])
    return float(d_col), float(-d_row)


def _blocked_reason(scene: Scene, cells: tuple[int, ...], k: int, action: int) -> str:
    """A short human-readable reason why robot ``k``'s move fails in the discrete world."""
    layout = scene.layout
    r, c = layout.rowcol(cells[k])
    d_row, d_col = (int(v) for v in ACTION_DELTAS[action])

    def free_cell(row: int, col: int) -> str | None:
        if not (0 <= row < layout.height and 0 <= col < layout.width):
            return "off the grid"
        cell = layout.cell(row, col)
        if layout.walls[cell]:
            return "a wall"
        if cell in layout.landmark_cells:
            return f"the {layout.landmarks[layout.landmark_cells.index(cell)].replace('_', ' ')}"
        return None

    where = free_cell(r + d_row, c + d_col)
    if where is not None:
        return f"move into {where}"
    target = layout.cell(r + d_row, c + d_col)
    if target == cells[1 - k]:
        return "move into the other robot's cell"
    objects = cells[2:]
    if target in objects:
        name = layout.objects[objects.index(target)]
        where = free_cell(r + 2 * d_row, c + 2 * d_col)
        if where is not None:
            return f"push of the {name} into {where}"
        beyond = layout.cell(r + 2 * d_row, c + 2 * d_col)
        if beyond in objects:
            return f"push of the {name} into the {layout.objects[objects.index(beyond)]}"
        if beyond in cells[:2]:
            return f"push of the {name} into a robot"
    return "contested cell: yellow has priority"


def tasks_for_step(
    scene: Scene,
    cells: tuple[int, ...],
    actions: tuple[int, int],
    *,
    infeasible: str = "hold",
    hold_time: float = DEFAULT_HOLD_TIME,
    timeout: float | None = None,
    retries: tuple[int, int] = (0, 0),
    disabled: tuple[bool, bool] = (False, False),
) -> tuple[RobotTask, RobotTask]:
    """Map a joint action at a discrete state to one `RobotTask` per robot.

    Args:
        scene: The scene (layout, cell centres, body names).
        cells: Observed state ``(yellow, red, *objects)``.
        actions: ``(yellow, red)`` action indices.
        infeasible: ``"hold"`` or ``"attempt"``: what a robot does with a move the discrete rules say fails.
        hold_time: Simulated seconds of a ``Hold``.
        timeout: Time budget given to every ``GoTo`` and ``Push`` (None: the controllers' defaults).
        retries: Per robot, how many times in a row this command from these cells has failed (`Retries`).
        disabled: Per robot, whether a physics fault (flipped, stuck) keeps it from driving: it holds.

    Returns:
        ``(yellow_task, red_task)``.

    Raises:
        ValueError: naming the value, for an unknown policy or an action out of range.
    """
    cells = _checked_step(scene.layout, cells, actions, infeasible)
    nxt = step(scene.layout, cells, (int(actions[0]), int(actions[1])))
    y, r = (_robot_task(scene, cells, nxt, k, int(actions[k]), infeasible=infeasible, hold_time=hold_time,
                        timeout=timeout, retry=retries[k], disabled=disabled[k]) for k in range(len(AGENTS)))
    return y, r


def _checked_step(layout: Layout, cells: tuple[int, ...], actions: tuple[int, int],
                  infeasible: str) -> tuple[int, ...]:
    """``cells`` as ints, once the policy, the state's length and both actions are known to be valid.

    Raises:
        ValueError: naming the bad value.
    """
    if infeasible not in INFEASIBLE_POLICIES:
        raise ValueError(f"infeasible={infeasible!r} is not one of {INFEASIBLE_POLICIES}")
    cells = tuple(int(c) for c in cells)
    if len(cells) != layout.n_entities:
        raise ValueError(f"cells must hold {layout.n_entities} entries {layout.entity_names}, got {cells}")
    for a in actions:
        if not 0 <= int(a) < len(ACTIONS):
            raise ValueError(f"action {a} is not in 0..{len(ACTIONS) - 1} ({ACTIONS})")
    return cells


def _robot_task(scene: Scene, cells: tuple[int, ...], nxt: tuple[int, ...], k: int, action: int, *,
                infeasible: str, hold_time: float, timeout: float | None, retry: int,
                disabled: bool) -> RobotTask:
    """Robot ``k``'s task for ``action`` from ``cells``, the discrete transition giving ``nxt``
    (the arguments as in `tasks_for_step`, ``retry`` and ``disabled`` this robot's)."""
    agent, here, layout = AGENTS[k], cells[k], scene.layout
    hold = (Hold(hold_time),)
    if action == NOOP:
        return RobotTask(agent, action, "hold", hold, True, None, here, None, "noop")
    feasible = nxt[k] != here
    if disabled or (retry > 0 and retry % 2 == 0):
        why = "robot disabled by a physics fault" if disabled else \
            f"retry {retry} of a move that failed from this state"
        return RobotTask(agent, action, "hold", hold, feasible, None, here, None, f"held: {why}")
    r, c = layout.rowcol(here)
    d_row, d_col = (int(v) for v in ACTION_DELTAS[action])
    on_grid = 0 <= r + d_row < layout.height and 0 <= c + d_col < layout.width
    target = layout.cell(r + d_row, c + d_col) if on_grid else -1
    objects = cells[2:]
    pushed = layout.objects[objects.index(target)] if target in objects else None
    if not feasible:
        reason = _blocked_reason(scene, cells, k, action)
        if infeasible == "hold":
            return RobotTask(agent, action, "hold", hold, False, pushed, here, None, f"held: {reason}")
        note = f"attempted: {reason}"
    else:
        note = "push" if pushed is not None else "move"
    recentre: tuple[Task, ...] = ()
    if retry > 0:  # odd retry: re-centre on the own cell, facing the move, then try again
        dx, dy = move_axis(action)
        cx, cy = scene.cell_centers[here]
        recentre = (GoTo(float(cx), float(cy), heading=math.atan2(dy, dx), timeout=timeout),)
        note += f" (retry {retry}: re-centred first)"
    goal_cell = target if feasible else here
    if pushed is None:
        x, y = offset_center(scene, here, action)
        return RobotTask(agent, action, "goto", (*recentre, GoTo(x, y, timeout=timeout)), feasible, None,
                         goal_cell, None, note)
    ox, oy = offset_center(scene, here, action, cells=2)
    release = offset_center(scene, here, action) if feasible else None
    tasks = (*recentre, Push(scene.bodies[pushed], ox, oy, move_axis(action), timeout=timeout,
                             release=release))
    obj_cell = nxt[2 + layout.objects.index(pushed)] if feasible else None
    return RobotTask(agent, action, "push", tasks, feasible, pushed, goal_cell, obj_cell, note)

