"""Plan step to controller task: each discrete action becomes the right Hold, GoTo or Push."""

import math

import pytest

from controllers.tasks import GoTo, Hold, Push
from socialmdp.physical.bridge import DEFAULT_HOLD_TIME, Retries, tasks_for_step
from socialmdp.physical.scene import build_scene
from socialmdp.world.grid import DOWN, LEFT, NOOP, RIGHT, UP
from socialmdp.world.layout import parse_layout

# Yellow at (1, 0) with the axe to its right; the log at (0, 1); a wall at (2, 1); red at (1, 3).
MAP = """
.L...
YA.R.
.#..T
..C..
"""
CELL = 0.5


@pytest.fixture(scope="module")
def scene():
    return build_scene(parse_layout(MAP, name="bridge"), CELL)


def centre(row: int, col: int, height: int = 4, width: int = 5) -> tuple[float, float]:
    """Cell centre from the scene's documented formula, written out again here."""
    return (col + 0.5 - width / 2) * CELL, (height / 2 - row - 0.5) * CELL


def cells_of(scene, yellow, red):
    lay = scene.layout
    return (lay.cell(*yellow), lay.cell(*red), *lay.object_cells)


def test_noop_holds_for_the_hold_time(scene):
    y, r = tasks_for_step(scene, scene.layout.initial_cells(), (NOOP, NOOP), hold_time=2.5)
    for rt in (y, r):
        assert rt.kind == "hold" and rt.feasible and rt.tasks == (Hold(2.5),)
        assert rt.target_cell == scene.layout.initial_cells()[0 if rt.robot == "yellow" else 1]
    y, _ = tasks_for_step(scene, scene.layout.initial_cells(), (NOOP, NOOP))
    assert y.tasks == (Hold(DEFAULT_HOLD_TIME),)


@pytest.mark.parametrize(("action", "target"),
                         [(UP, (0, 3)), (DOWN, (2, 3)), (RIGHT, (1, 4)), (LEFT, (1, 2))])
def test_move_into_a_free_cell_goes_to_its_centre(scene, action, target):
    cells = scene.layout.initial_cells()
    _, red = tasks_for_step(scene, cells, (NOOP, action))
    assert red.kind == "goto" and red.feasible and red.pushed is None
    (task,) = red.tasks
    assert isinstance(task, GoTo)
    assert (task.x, task.y) == pytest.approx(centre(*target))
    assert red.target_cell == scene.layout.cell(*target)


def test_move_into_an_object_is_one_push_released_at_the_cell_it_left(scene):
    lay = scene.layout
    yellow, _ = tasks_for_step(scene, lay.initial_cells(), (RIGHT, NOOP))
    assert yellow.kind == "push" and yellow.feasible and yellow.pushed == "axe"
    (push,) = yellow.tasks  # no tidy-up move: the push itself backs the robot to the cell centre
    assert isinstance(push, Push) and push.body == "axe/base"
    assert (push.target_x, push.target_y) == pytest.approx(centre(1, 2))
    assert push.axis == pytest.approx((1.0, 0.0))
    assert push.release == pytest.approx(centre(1, 1))
    assert yellow.target_cell == lay.cell(1, 1) and yellow.object_target_cell == lay.cell(1, 2)


def test_push_up_is_along_plus_y(scene):
    lay = scene.layout
    cells = (lay.cell(2, 2), lay.cell(1, 3), lay.cell(3, 3), lay.cell(1, 2))  # the log just above yellow
    yellow, _ = tasks_for_step(scene, cells, (UP, NOOP))
    assert yellow.kind == "push" and yellow.pushed == "log"
    push = yellow.tasks[0]
    assert push.axis == pytest.approx((0.0, 1.0))
    assert (push.target_x, push.target_y) == pytest.approx(centre(0, 2))


@pytest.mark.parametrize(("yellow_at", "action", "reason"), [
    ((1, 0), LEFT, "move into off the grid"),
    ((1, 1), DOWN, "move into a wall"),
])
def test_infeasible_move_holds_by_default_and_is_attempted_on_request(scene, yellow_at, action, reason):
    lay = scene.layout
    cells = (lay.cell(*yellow_at), lay.cell(1, 3), lay.cell(3, 3), lay.cell(0, 1))
    held, _ = tasks_for_step(scene, cells, (action, NOOP))
    assert held.kind == "hold" and not held.feasible and held.tasks == (Hold(DEFAULT_HOLD_TIME),)
    assert held.note == f"held: {reason}" and held.target_cell == cells[0]
    tried, _ = tasks_for_step(scene, cells, (action, NOOP), infeasible="attempt")
    assert tried.kind == "goto" and not tried.feasible and tried.note == f"attempted: {reason}"
    (task,) = tried.tasks
    r, c = yellow_at
    dr, dc = {LEFT: (0, -1), DOWN: (1, 0)}[action]
    assert (task.x, task.y) == pytest.approx(centre(r + dr, c + dc))  # a wall's centre or off the grid
    assert tried.target_cell == cells[0]


def test_push_into_the_boundary_is_held_or_attempted_without_release(scene):
    lay = scene.layout
    cells = (lay.cell(2, 0), lay.cell(1, 3), lay.cell(3, 3), lay.cell(3, 0))  # log at (3, 0), below yellow
    held, _ = tasks_for_step(scene, cells, (DOWN, NOOP))
    assert held.kind == "hold" and held.pushed == "log"
    assert held.note == "held: push of the log into off the grid"
    tried, _ = tasks_for_step(scene, cells, (DOWN, NOOP), infeasible="attempt")
    assert tried.kind == "push" and not tried.feasible and tried.object_target_cell is None
    (push,) = tried.tasks
    assert push.axis == pytest.approx((0.0, -1.0)) and push.release is None
    assert (push.target_x, push.target_y) == pytest.approx(centre(4, 0))


def test_contested_cell_goes_to_yellow_and_red_holds(scene):
    lay = scene.layout
    cells = (lay.cell(0, 2), lay.cell(0, 4), lay.cell(3, 3), lay.cell(2, 0))
    yellow, red = tasks_for_step(scene, cells, (RIGHT, LEFT))  # both want (0, 3)
    assert yellow.kind == "goto" and yellow.feasible and yellow.target_cell == lay.cell(0, 3)
    assert red.kind == "hold" and not red.feasible
    assert red.note == "held: contested cell: yellow has priority"


def test_move_into_the_other_robot_is_held(scene):
    lay = scene.layout
    cells = (lay.cell(0, 2), lay.cell(0, 3), lay.cell(3, 3), lay.cell(2, 0))
    yellow, _ = tasks_for_step(scene, cells, (RIGHT, NOOP))
    assert yellow.kind == "hold" and yellow.note == "held: move into the other robot's cell"


def test_bad_arguments_are_named(scene):
    cells = scene.layout.initial_cells()
    with pytest.raises(ValueError, match="infeasible='try'"):
        tasks_for_step(scene, cells, (NOOP, NOOP), infeasible="try")
    with pytest.raises(ValueError, match="action 7"):
        tasks_for_step(scene, cells, (7, NOOP))
    with pytest.raises(ValueError, match="cells must hold 4"):
        tasks_for_step(scene, cells[:3], (NOOP, NOOP))
    assert math.isfinite(DEFAULT_HOLD_TIME)


def test_retries_count_one_robots_failures_in_a_row_from_the_same_state():
    retries = Retries()
    cells, other = (1, 2, 3, 4), (1, 2, 3, 5)
    assert retries.for_step(cells, (RIGHT, UP)) == (0, 0)
    retries.update(cells, (RIGHT, UP), ("timeout", "done"))
    assert retries.for_step(cells, (RIGHT, UP)) == (1, 0)
    assert retries.for_step(cells, (LEFT, UP)) == (0, 0)  # another action is a new command
    assert retries.for_step(other, (RIGHT, UP)) == (0, 0)  # so is another state
    retries.update(cells, (RIGHT, UP), ("failed", "done"))
    assert retries.for_step(cells, (RIGHT, UP)) == (2, 0)
    retries.update(cells, (RIGHT, UP), ("done", "done"))  # retry 2 holds: no success, the count goes on
    assert retries.for_step(cells, (RIGHT, UP)) == (3, 0)
    retries.update(cells, (RIGHT, UP), ("done", "done"))  # retry 3 re-centres and moves: done resets
    assert retries.for_step(cells, (RIGHT, UP)) == (0, 0)
    retries.update(cells, (NOOP, UP), ("timeout", "done"))  # a noop never counts as failed
    assert retries.for_step(cells, (NOOP, UP)) == (0, 0)


def test_a_failed_command_is_never_reissued_unchanged(scene):
    lay = scene.layout
    cells = lay.initial_cells()
    commands = [tasks_for_step(scene, cells, (RIGHT, NOOP), retries=(n, 0))[0] for n in range(5)]
    for before, after in zip(commands, commands[1:]):
        assert before.tasks != after.tasks
    first, recentre, held = commands[:3]
    assert first.note == "push" and len(first.tasks) == 1
    goto, push = recentre.tasks
    assert isinstance(goto, GoTo) and (goto.x, goto.y) == pytest.approx(centre(1, 0))
    assert goto.heading == pytest.approx(0.0)  # facing the push, +x
    assert push == first.tasks[0] and "retry 1" in recentre.note
    assert held.kind == "hold" and held.feasible and held.target_cell == cells[0]
    assert held.note == "held: retry 2 of a move that failed from this state"
    assert commands[3].tasks == recentre.tasks


def test_a_disabled_robot_holds(scene):
    cells = scene.layout.initial_cells()
    _, red = tasks_for_step(scene, cells, (NOOP, UP), disabled=(False, True))
    assert red.kind == "hold" and red.note == "held: robot disabled by a physics fault"
