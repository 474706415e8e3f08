"""The physical push bench: each hard case of `push_layouts` run in MuJoCo; its object's final cell and pose.

Tolerances (documented in controllers/README.md): a delivered object's origin ends within the push gains'
``target_tolerance`` (0.05 m) of its cell centre and keeps its yaw within `YAW_TOLERANCE` of the grid; the
pushing robot ends within `ROBOT_TOLERANCE` of the centre of the cell the object left, with no tidy-up move.
"""

from __future__ import annotations

import math

import pytest

from controllers import make_controller
from tests.physical.push_layouts import CASES, run_script

YAW_TOLERANCE = 0.1
"""Largest |yaw| of a pushed object after the case, radians."""
ROBOT_TOLERANCE = 0.03
"""Largest distance of a robot from its cell centre after any step, metres."""
TARGET_TOLERANCE = make_controller("push", "yellow/").push_gains.target_tolerance


@pytest.fixture(scope="module", params=CASES, ids=[c.name for c in CASES])
def played(request):
    case = request.param
    scene, results = run_script(case)
    return case, scene, results


def test_every_step_ends_as_the_discrete_transition_says(played):
    case, scene, results = played
    for r in results:
        assert r.outcomes == ("done", "done"), (case.name, r.t, r.reasons)
        assert r.matches, (case.name, r.t, scene.layout.render(r.observed))


def test_the_object_ends_centred_on_its_cell_and_square(played):
    case, scene, results = played
    obj, row, col = case.ends
    layout, last = scene.layout, results[-1]
    assert last.observed[layout.entity_names.index(obj)] == layout.cell(row, col)
    x, y, yaw = last.poses[obj]
    cx, cy = scene.cell_centers[layout.cell(row, col)]
    assert math.hypot(x - cx, y - cy) <= TARGET_TOLERANCE
    assert abs(yaw) <= YAW_TOLERANCE


def test_robots_end_every_step_on_a_cell_centre(played):
    case, _, results = played
    for r in results:
        for robot in ("yellow", "red"):
            assert r.offsets_m[robot] <= ROBOT_TOLERANCE, (case.name, r.t, robot)
