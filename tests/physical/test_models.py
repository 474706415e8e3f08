"""Model files under models/: each compiles alone, is named, keeps visual and collision apart, and behaves."""

import math

import mujoco
import numpy as np
import pytest

from socialmdp.physical import assets

OBJECTS = ("axe", "log", "bucket")
LANDMARKS = ("tree", "construction_site")
OBSTACLES = ("cone",)
CELL = 0.5  # the default cell size the models are designed for

FLOOR_XML = """
<mujoco>
  <option timestep="0.002" integrator="implicitfast"/>
  <worldbody><geom name="floor" type="plane" size="3 3 0.05"/></worldbody>
</mujoco>
"""


def _on_floor(kind: str, name: str) -> tuple[mujoco.MjModel, mujoco.MjData]:
    """A model file attached at the origin above a plain floor, after mj_forward."""
    spec = mujoco.MjSpec.from_string(FLOOR_XML)
    load = {"objects": assets.object_spec, "landmarks": assets.landmark_spec,
            "obstacles": assets.obstacle_spec}
    child = load[kind](name)
    spec.attach(child, prefix=f"{name}/", frame=spec.worldbody.add_frame())
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    return model, data


def _geoms(model: mujoco.MjModel, body: str) -> list[int]:
    root = model.body(body).id
    return [g for g in range(model.ngeom) if model.body_rootid[model.geom_bodyid[g]] == root]


def _collides(model: mujoco.MjModel, g: int) -> bool:
    return bool(model.geom_contype[g] or model.geom_conaffinity[g])


def _world_box(model: mujoco.MjModel, data: mujoco.MjData, g: int) -> tuple[np.ndarray, np.ndarray]:
    """World axis-aligned bounds ``(low [3], high [3])`` of a geom (from its local AABB)."""
    centre, half = model.geom_aabb[g, :3], model.geom_aabb[g, 3:]
    signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    corners = data.geom_xpos[g] + (centre + signs * half) @ data.geom_xmat[g].reshape(3, 3).T
    return corners.min(axis=0), corners.max(axis=0)


@pytest.mark.parametrize("parts", [("arena", "arena.xml"), *(("objects", f"{o}.xml") for o in OBJECTS),
                                   *(("landmarks", f"{lm}.xml") for lm in LANDMARKS),
                                   *(("obstacles", f"{o}.xml") for o in OBSTACLES)])
def test_each_file_compiles_alone_with_every_element_named(parts):
    model = mujoco.MjModel.from_xml_path(str(assets.model_path(*parts)))
    kinds = {"body": (model.nbody, model.body), "geom": (model.ngeom, model.geom),
             "joint": (model.njnt, model.joint), "camera": (model.ncam, model.camera),
             "light": (model.nlight, model.light), "material": (model.nmat, model.material)}
    unnamed = [f"{kind} {i}" for kind, (n, get) in kinds.items() for i in range(n) if not get(i).name]
    assert unnamed == []


def test_missing_model_files_fail_loudly_with_the_path():
    with pytest.raises(FileNotFoundError, match=r"models/objects/anvil\.xml"):
        assets.object_spec("anvil")
    with pytest.raises(FileNotFoundError, match=r"models/robots/tank/tank\.xml"):
        assets.robot_spec("tank")


def test_arena_offers_both_cameras_and_a_large_enough_offscreen_buffer():
    model = mujoco.MjModel.from_xml_path(str(assets.model_path("arena", "arena.xml")))
    assert {model.camera(i).name for i in range(model.ncam)} == {"top", "stage"}
    assert model.vis.global_.offwidth >= 1280 and model.vis.global_.offheight >= 720
    assert model.opt.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST


@pytest.mark.parametrize("name", OBJECTS)
def test_object_is_a_light_free_body_with_separate_visual_and_box_collision_geoms(name):
    model, data = _on_floor("objects", name)
    body = model.body(f"{name}/base")
    assert model.joint(f"{name}/root").type == mujoco.mjtJoint.mjJNT_FREE
    assert 0.5 <= model.body_subtreemass[body.id] <= 1.5
    geoms = _geoms(model, f"{name}/base")
    collision = [g for g in geoms if _collides(model, g)]
    visual = [g for g in geoms if not _collides(model, g)]
    assert collision and visual
    misfiled = [model.geom(g).name for g in collision if model.geom_group[g] != 3]
    misfiled += [model.geom(g).name for g in visual if model.geom_group[g] not in (1, 2)]
    assert misfiled == []
    # Boxes only: flat-bottomed, so a push slides the object instead of rolling it.
    assert {int(model.geom_type[g]) for g in collision} == {int(mujoco.mjtGeom.mjGEOM_BOX)}
    # Visual geoms carry no mass: the collision box sets mass and inertia.
    assert all(model.body_mass[model.geom_bodyid[g]] > 0 for g in collision)
    low = np.min([_world_box(model, data, g)[0] for g in collision], axis=0)
    high = np.max([_world_box(model, data, g)[1] for g in collision], axis=0)
    assert low[2] == pytest.approx(0, abs=1e-6), "the collision box must rest on the ground at z = 0"
    assert np.all(np.abs(low[:2]) <= CELL / 2) and np.all(np.abs(high[:2]) <= CELL / 2)
    # What you see is what collides: visuals stay within the collision box (1 cm slack).
    for g in visual:
        v_low, v_high = _world_box(model, data, g)
        assert np.all(v_low[:2] >= low[:2] - 0.01) and np.all(v_high[:2] <= high[:2] + 0.01), \
            model.geom(g).name


@pytest.mark.parametrize("name", OBJECTS)
def test_object_is_tall_enough_for_the_robot_bumper(name):
    robot = mujoco.MjModel.from_xml_path(str(assets.model_path("robots", "diffdrive", "diffdrive.xml")))
    robot_data = mujoco.MjData(robot)
    mujoco.mj_forward(robot, robot_data)
    bumper_height = robot_data.site("bumper").xpos[2]
    model, data = _on_floor("objects", name)
    top = max(_world_box(model, data, g)[1][2] for g in _geoms(model, f"{name}/base") if _collides(model, g))
    assert top > bumper_height - 0.005, (top, bumper_height)


@pytest.mark.parametrize("name", OBJECTS)
@pytest.mark.parametrize("axis", [0, 1])
def test_object_pushed_along_a_grid_axis_slides_about_a_cell_and_stops_upright(name, axis):
    model, data = _on_floor("objects", name)
    body = model.body(f"{name}/base").id
    mass = model.body_subtreemass[body]
    mu = max(model.geom_friction[g, 0] for g in _geoms(model, f"{name}/base") if _collides(model, g))
    force = np.zeros(3)
    force[axis] = 1.8 * mu * mass * 9.81
    start = data.xpos[body].copy()
    mujoco.mj_step(model, data, nstep=50)  # settle on the floor
    for _ in range(250):  # 0.5 s of push at the robot bumper's height, 0.06 m above the ground
        point = data.xpos[body] + np.array([0.0, 0.0, 0.06])
        point[axis] -= 0.05
        data.xfrc_applied[body, :3] = force
        data.xfrc_applied[body, 3:] = np.cross(point - data.xipos[body], force)
        mujoco.mj_step(model, data)
    data.xfrc_applied[body] = 0
    mujoco.mj_step(model, data, nstep=500)
    moved = data.xpos[body] - start
    up = data.xmat[body].reshape(3, 3)[:, 2]
    heading = data.xmat[body].reshape(3, 3)[:, 0]
    assert 0.2 < moved[axis] < 1.0, moved
    assert abs(moved[1 - axis]) < 0.02, moved
    assert up[2] > math.cos(math.radians(5)), "tipped over"
    assert math.degrees(math.atan2(heading[1], heading[0])) == pytest.approx(0, abs=5)
    assert np.linalg.norm(data.cvel[body]) < 0.01, "still moving"
    assert all(w.number == 0 for w in data.warning)


@pytest.mark.parametrize(("kind", "name"), [*(("landmarks", lm) for lm in LANDMARKS),
                                            *(("obstacles", o) for o in OBSTACLES)])
def test_landmark_or_cone_is_static_and_blocks_its_whole_cell(kind, name):
    """Landmark and cone cells are impassable: one static collision box fills the cell (as a wall box
    did), so robots and objects cannot enter it; everything seen stays inside the cell, so nothing hides
    a neighbour where an object stands delivered."""
    model, data = _on_floor(kind, name)
    body = model.body(f"{name}/base")
    assert body.jntnum == 0, "a landmark or a cone does not move"
    geoms = _geoms(model, f"{name}/base")
    collision = [g for g in geoms if _collides(model, g)]
    visual = [g for g in geoms if not _collides(model, g)]
    assert len(collision) == 1 and visual
    box = collision[0]
    assert model.geom_type[box] == mujoco.mjtGeom.mjGEOM_BOX and model.geom_group[box] == 3
    low, high = _world_box(model, data, box)
    assert low[:2] == pytest.approx([-CELL / 2, -CELL / 2], abs=1e-6)
    assert high[:2] == pytest.approx([CELL / 2, CELL / 2], abs=1e-6)
    assert low[2] == pytest.approx(0, abs=1e-6)
    assert high[2] >= 0.15, "robots and objects meet it, not ride over it"
    assert [model.geom(g).name for g in visual if model.geom_group[g] not in (1, 2)] == []
    for g in visual:
        v_low, v_high = _world_box(model, data, g)
        assert np.all(np.abs(v_low[:2]) <= CELL / 2) and np.all(np.abs(v_high[:2]) <= CELL / 2), \
            model.geom(g).name
    # Its footprint shows: something seen stands on the cell's edge (a kerb, a barrier, a cone's foot).
    reach = max(np.max(np.abs(np.concatenate(_world_box(model, data, g))[[0, 1, 3, 4]])) for g in visual)
    assert reach >= 0.9 * CELL / 2


def test_cone_is_a_tapered_tower_a_person_reads_as_a_traffic_cone():
    """Narrower as it rises, taller than the robots, with light bands on it."""
    model, data = _on_floor("obstacles", "cone")
    body = model.geom("cone/body").id
    low, high = _world_box(model, data, body)
    assert high[2] >= 0.45
    vertices = model.mesh_vert[model.mesh_vertadr[model.geom_dataid[body]]:][:model.mesh_vertnum[
        model.geom_dataid[body]]]
    z = vertices[:, 2]
    radius = np.linalg.norm(vertices[:, :2], axis=1)
    assert radius[z < z.min() + 0.01].min() > 3 * radius[z > z.max() - 0.01].max()
    bands = [g for g in range(model.ngeom) if model.geom(g).name.startswith("cone/band")]
    assert len(bands) >= 2
    assert all(model.mat_rgba[model.geom_matid[g]][:3].min() > 0.9 for g in bands)
