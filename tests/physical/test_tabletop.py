"""The tabletop scene: its model files, the assembled scene's grid contract, its limits and its home poses."""

import mujoco
import numpy as np
import pytest

from socialmdp.physical import assets
from socialmdp.physical.scene import cell_center, discretise
from socialmdp.physical.tabletop import (
    ARM_REACH,
    ARM_SIDES,
    DEFAULT_CELL_SIZE,
    TABLE_HEIGHT,
    arm_base_pose,
    build_tabletop,
    facing_sides,
)
from socialmdp.scenarios import paper_scenario
from socialmdp.world.layout import AGENTS, builtin_layout, parse_layout

PROPS = ("axe", "log", "bucket", "tree", "construction_site")


@pytest.mark.parametrize("name", ("table", *PROPS))
def test_each_tabletop_file_compiles_alone_with_every_element_named(name):
    model = mujoco.MjModel.from_xml_path(str(assets.model_path("tabletop", f"{name}.xml")))
    kinds = {"body": (model.nbody, model.body), "geom": (model.ngeom, model.geom),
             "joint": (model.njnt, model.joint), "camera": (model.ncam, model.camera),
             "material": (model.nmat, model.material)}
    assert [f"{k} {i}" for k, (n, get) in kinds.items() for i in range(n) if not get(i).name] == []
    if name == "table":
        assert {model.camera(i).name for i in range(model.ncam)} == {"top", "stage"}


@pytest.mark.parametrize("name", PROPS)
def test_props_collide_only_through_one_box_and_markers_not_at_all(name):
    model = mujoco.MjModel.from_xml_path(str(assets.model_path("tabletop", f"{name}.xml")))
    colliding = [g for g in range(model.ngeom) if model.geom_contype[g] or model.geom_conaffinity[g]]
    if name in ("tree", "construction_site"):
        assert colliding == [] and model.njnt == 0
        assert np.max(model.geom_pos[:, 2] + model.geom_size[:, -1]) < 0.003  # flat table markers
    else:
        assert [model.geom(g).name for g in colliding] == ["collision"]
        assert model.geom_type[colliding[0]] == mujoco.mjtGeom.mjGEOM_BOX
        assert model.jnt_type[0] == mujoco.mjtJoint.mjJNT_FREE


@pytest.mark.parametrize("layout_name", ["default", "corridor6", "small5"])
def test_scene_reads_back_the_layouts_start_state_with_the_paddles_as_the_agents(layout_name):
    layout = builtin_layout(layout_name)
    scene = build_tabletop(layout)
    data = mujoco.MjData(scene.model)
    mujoco.mj_forward(scene.model, data)
    disc = discretise(scene, data, tolerance=0.05)
    assert disc.cells == layout.initial_cells() and disc.trusted
    assert scene.bodies["yellow"] == "yellow/pusher" and scene.cell_size == DEFAULT_CELL_SIZE
    for agent, cell in zip(AGENTS, layout.agent_cells, strict=True):
        paddle = data.site(f"{agent}/pusher").xpos
        assert np.linalg.norm(paddle[:2] - cell_center(scene, cell)) < 1e-3
        assert paddle[2] == pytest.approx(TABLE_HEIGHT + 0.021, abs=1e-3)
        assert data.site(f"{agent}/pusher").xmat[8] == pytest.approx(1.0, abs=1e-3)  # tool down
    for name in layout.objects:
        assert data.body(f"{name}/base").xpos[2] == pytest.approx(TABLE_HEIGHT)
    assert {scene.model.camera(i).name for i in range(scene.model.ncam)} == {"top", "stage"}


def test_start_pose_touches_nothing_and_one_second_of_holding_keeps_every_cell():
    scene = build_tabletop(builtin_layout("default"))
    model, data = scene.model, mujoco.MjData(scene.model)
    mujoco.mj_forward(model, data)
    arms = {f"{a}/base" for a in AGENTS}
    touching = [(model.geom(c.geom1).name, model.geom(c.geom2).name) for c in data.contact[:data.ncon]
                if model.body(model.body_rootid[model.geom_bodyid[c.geom1]]).name in arms
                or model.body(model.body_rootid[model.geom_bodyid[c.geom2]]).name in arms]
    assert touching == []
    data.ctrl[:] = data.qpos[model.jnt_qposadr[model.actuator_trnid[:, 0]]]  # servos hold the start pose
    mujoco.mj_step(model, data, nstep=500)
    assert discretise(scene, data, tolerance=0.05).cells == scene.layout.initial_cells()
    assert all(w.number == 0 for w in data.warning)


@pytest.mark.parametrize("sides", ARM_SIDES)
def test_arms_face_each_other_from_opposite_sides_of_the_table_and_reach_every_start(sides):
    layout = builtin_layout("default")
    (yx, yy, yyaw), (rx, ry, ryaw) = (arm_base_pose(layout, DEFAULT_CELL_SIZE, a, sides) for a in AGENTS)
    half = layout.width * DEFAULT_CELL_SIZE / 2
    if sides == "west_east":
        assert yx < -half and rx > half and yy == ry == 0.0
    elif sides == "east_west":
        assert yx > half and rx < -half and yy == ry == 0.0
    else:
        assert yy > half and ry < -half and yx == rx == 0.0
    assert np.cos(yyaw - ryaw) == pytest.approx(-1.0)  # facing each other
    scene = build_tabletop(layout, sides=sides)
    data = mujoco.MjData(scene.model)
    mujoco.mj_forward(scene.model, data)
    assert discretise(scene, data, tolerance=0.05).cells == layout.initial_cells()
    with pytest.raises(ValueError, match="arm sides='left_right'"):
        build_tabletop(layout, sides="left_right")


def test_each_arm_stands_on_the_side_its_paddle_starts_on():
    """Column 0 lies toward -x (west): an arm mounted on the far side from its paddle's first cell would cross
    the other arm from the first step (most of the paper's arrangements start yellow in column 9)."""
    paper = paper_scenario(1).layout
    (_, yellow_col), (_, red_col) = (paper.rowcol(c) for c in paper.agent_cells)
    assert yellow_col > red_col and facing_sides(paper) == "east_west"
    assert facing_sides(builtin_layout("default")) == "west_east"      # yellow starts west there
    scene = build_tabletop(paper)                                       # sides=None: facing_sides
    data = mujoco.MjData(scene.model)
    mujoco.mj_forward(scene.model, data)
    for agent, cell in zip(AGENTS, paper.agent_cells, strict=True):
        base_x = arm_base_pose(paper, scene.cell_size, agent, "east_west")[0]
        assert np.sign(base_x) == np.sign(scene.cell_centers[cell][0])   # the paddle's half of the table
        assert np.sign(data.xpos[scene.model.body(f"{agent}/shoulder").id][0]) == np.sign(base_x)


def test_a_grid_beyond_the_arms_reach_and_a_bad_cell_size_are_refused_in_one_line():
    wide = parse_layout("\n".join(["Y............R", ".T..........C.", "......A.......", ".............."]),
                        name="wide")
    with pytest.raises(ValueError, match=rf"cell_size=0.07 m: .* beyond its reach of {ARM_REACH} m") as err:
        build_tabletop(wide, 0.07)
    assert "\n" not in str(err.value)
    with pytest.raises(ValueError, match=r"the arms reach every cell of the 4x14 grid of layout 'wide' only "
                                         r"with cells of 0\.0\d+ m or less, and cell_size=.* too small"):
        build_tabletop(wide)                        # the cell fitted to the arms' reach cannot hold the props
    with pytest.raises(ValueError, match="cell_size=-1.0"):
        build_tabletop(builtin_layout("small5"), -1.0)
    with pytest.raises(ValueError, match="too small"):
        build_tabletop(builtin_layout("small5"), 0.04)
