"""Small layouts for the physical push bench: one per hard case, each a scripted sequence of joint moves.

`run_script` plays a script through the real bridge (`tasks_for_step`) and `PhysicalWorld`, step by step, and
returns what each step left: the observed cells, the poses, the task outcomes. The tests in
``test_push_layouts.py`` assert the object's final cell and pose for each case.

Map legend as in `socialmdp.world.layout`; a script is a list of ``(yellow move, red move)`` names.
"""

from __future__ import annotations

from dataclasses import dataclass

from socialmdp.physical.bridge import tasks_for_step
from socialmdp.physical.episode import PhysicalWorld, observed_state, pose_snapshot
from socialmdp.physical.scene import Scene, build_scene, discretise
from socialmdp.world.grid import action_index
from socialmdp.world.layout import parse_layout
from socialmdp.world.transition import step

STEP_TIME_LIMIT = 25.0
"""Simulated seconds each step may take (the episodes' default)."""


@dataclass(frozen=True)
class Case:
    """One hard case: a map, the moves that exercise it, and where the pushed object must end.

    Attributes:
        name: A label (the test id).
        text: The map.
        script: ``(yellow move, red move)`` per step.
        what: What the case exercises.
        ends: ``(object, row, col)``: the pushed object's final cell, written out by hand.
    """

    name: str
    text: str
    script: tuple[tuple[str, str], ...]
    what: str
    ends: tuple[str, int, int]


CASES = (
    Case("along_wall", """
#######
.YA...T
.......
R......
""", (("right", "noop"),) * 3, "axe under the boundary wall, pushed three cells along it", ("axe", 1, 5)),
    Case("log_along_inner_wall", """
.......
.YL....
.####..
R.....T
""", (("right", "noop"),) * 3, "log above an internal wall, pushed along it", ("log", 1, 5)),
    Case("away_from_wall", """
......T
.......
...B...
...Y...
#######
R......
""", (("up", "noop"), ("up", "noop")), "robot backed against a wall pushes the bucket away from it",
        ("bucket", 0, 3)),
    Case("gap_across", """
...#...
.YA....
...#...
R..#..T
""", (("right", "noop"),) * 3, "axe pushed end-on into and out of a one-cell gap in a wall", ("axe", 1, 5)),
    Case("gap_broadside", """
..Y....
..A....
##.####
.......
R.....T
""", (("down", "noop"),) * 3, "axe pushed broadside (0.05 m to spare each side) through a one-cell gap",
        ("axe", 4, 2)),
    Case("bucket_along_wall_into_corridor", """
..........
..#.#.....
..#.#.....
..#.......
..#B......
...Y....R.
.T........
""", (("up", "noop"),) * 3, "bucket pushed up along a wall into a one-cell-wide corridor between walls",
        ("bucket", 1, 3)),
    Case("corner", """
T......
....YL.
.......
.......
R......
""", (("right", "noop"), ("up", "noop"), ("right", "noop"), ("down", "noop"), ("down", "noop"),
      ("down", "noop")),
        "log pushed against the boundary; the robot drives into the corner, pushes it out and down the wall "
        "into the far corner", ("log", 4, 6)),
    Case("beside_other_robot", """
.......
.YB....
..R....
......T
""", (("right", "noop"), ("right", "noop"), ("right", "noop")),
        "bucket pushed past the other robot standing in the next row", ("bucket", 1, 5)),
    Case("turn_beside_wall_then_push", """
......
..T...
....#.
...A.Y
......
R.....
""", (("down", "noop"), ("left", "noop"), ("up", "noop"), ("left", "noop"), ("left", "noop")),
        "robot arrives below a wall cell, turns in the cell under it and pushes the axe round it",
        ("axe", 3, 1)),
)
"""The bench's cases, by name."""


@dataclass(frozen=True)
class StepResult:
    """What one scripted step left."""

    t: int
    intended: tuple[int, ...]
    observed: tuple[int, ...]
    matches: bool
    outcomes: tuple[str, str]
    reasons: tuple[str, str]
    poses: dict[str, list[float]]
    offsets_m: dict[str, float]


def case(name: str) -> Case:
    """The case of that name."""
    return next(c for c in CASES if c.name == name)


def run_script(c: Case) -> tuple[Scene, list[StepResult]]:
    """Plays a case's script through the bridge and the physics; returns the scene and every step's result."""
    layout = parse_layout(c.text, name=c.name)
    scene = build_scene(layout)
    world = PhysicalWorld(scene, frame_fps=0)
    cells, _, _ = observed_state(scene, world.data)
    results = []
    for t, (a, b) in enumerate(c.script):
        actions = (action_index(a), action_index(b))
        intended = step(layout, cells, actions)
        execution = world.execute(tasks_for_step(scene, cells, actions), STEP_TIME_LIMIT, t)
        observed, _, _ = observed_state(scene, world.data)
        disc = discretise(scene, world.data)
        results.append(StepResult(
            t, intended, observed, observed == intended,
            tuple(o.outcome for o in execution.outcomes), tuple(o.reason for o in execution.outcomes),
            pose_snapshot(scene, world.data),
            {n: o * scene.cell_size for n, o in zip(layout.entity_names, disc.offsets, strict=True)}))
        cells = observed
    return scene, results
