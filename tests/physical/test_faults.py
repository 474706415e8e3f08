"""Physics faults are named per entity: a flipped robot, a robot on an object, an object off the grid."""

import math

import mujoco
import pytest

from socialmdp.physical.faults import Fault, detect_faults


def _place(scene, data, entity: str, xyz, quat=(1.0, 0.0, 0.0, 0.0)) -> None:
    adr = scene.model.joint(f"{entity}/root").qposadr[0]
    data.qpos[adr:adr + 7] = [*xyz, *quat]


@pytest.fixture
def default(scene_of, fresh_data):
    scene = scene_of("default")
    return scene, fresh_data(scene)


def test_the_start_of_every_layout_has_no_fault(scene, fresh_data):
    assert detect_faults(scene, fresh_data(scene)) == ()


def test_a_robot_on_its_side_is_flipped(default):
    scene, data = default
    x, y = scene.cell_centers[scene.layout.agent_cells[1]]
    _place(scene, data, "red", (x, y, 0.16), (math.cos(math.pi / 4), math.sin(math.pi / 4), 0.0, 0.0))
    mujoco.mj_forward(scene.model, data)
    (fault,) = detect_faults(scene, data)
    assert (fault.kind, fault.entity) == ("flipped", "red") and "tilted 90 deg" in fault.detail


def test_a_robot_riding_on_an_object_is_stuck(default):
    scene, data = default
    x, y = scene.cell_centers[scene.layout.object_cells[0]]
    _place(scene, data, "yellow", (x, y, 0.07), (math.cos(0.15), math.sin(0.15), 0.0, 0.0))  # 17 deg nose up
    mujoco.mj_forward(scene.model, data)
    assert detect_faults(scene, data) == (Fault("stuck", "yellow", detect_faults(scene, data)[0].detail),)


def test_an_object_over_the_boundary_wall_is_out_of_the_grid(default):
    scene, data = default
    half = scene.layout.width * scene.cell_size / 2
    _place(scene, data, "log", (half + 0.3, 0.0, 0.0))
    mujoco.mj_forward(scene.model, data)
    (fault,) = detect_faults(scene, data)
    assert (fault.kind, fault.entity) == ("out_of_grid", "log")
    assert f"({half + 0.3:.2f}, 0.00, 0.00)" in fault.detail


def test_the_tabletop_measures_lifts_from_the_tables_top():
    # the props rest on the table, 0.75 m up: at the start nothing is lifted, one raised 5 cm is
    from socialmdp.physical.tabletop import build_tabletop
    from socialmdp.scenarios import paper_scenario

    scene = build_tabletop(paper_scenario(61).layout)
    data = mujoco.MjData(scene.model)
    mujoco.mj_forward(scene.model, data)
    assert scene.surface_z > 0.5 and detect_faults(scene, data) == ()
    x, y = scene.cell_centers[scene.layout.object_cells[0]]
    _place(scene, data, "axe", (x, y, scene.surface_z + 0.05))
    mujoco.mj_forward(scene.model, data)
    (fault,) = detect_faults(scene, data)
    assert (fault.kind, fault.entity) == ("stuck", "axe")
