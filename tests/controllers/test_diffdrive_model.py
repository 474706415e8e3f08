"""The diff-drive robot file keeps its contract: names, shapes, limits, contact settings, and it drives."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
from controller_scenes import PREFIX, ROBOT_FILE
from controller_scenes import build_test_scene as build


@pytest.fixture(scope="module")
def robot() -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_path(str(ROBOT_FILE))


def test_every_element_is_named(robot: mujoco.MjModel):
    kinds = {
        "body": (robot.nbody, robot.body),
        "geom": (robot.ngeom, robot.geom),
        "joint": (robot.njnt, robot.joint),
        "site": (robot.nsite, robot.site),
        "actuator": (robot.nu, robot.actuator),
        "material": (robot.nmat, robot.material),
        "sensor": (robot.nsensor, robot.sensor),
    }
    first = {"body": 1}  # body 0 is the world
    unnamed = [
        f"{kind} {i}"
        for kind, (n, get) in kinds.items()
        for i in range(first.get(kind, 0), n)
        if not get(i).name
    ]
    assert robot.ngeom > 10 and not unnamed


def test_structure_and_names(robot: mujoco.MjModel):
    base = robot.body("base")
    assert base.parentid[0] == 0
    root = robot.joint("root")
    assert root.type[0] == mujoco.mjtJoint.mjJNT_FREE and root.bodyid[0] == base.id
    for side in ("left_wheel", "right_wheel"):
        joint = robot.joint(side)
        assert joint.type[0] == mujoco.mjtJoint.mjJNT_HINGE
        assert robot.dof_armature[joint.dofadr[0]] > 0
        act = robot.actuator(side)
        assert act.trnid[0] == joint.id
        assert act.biastype[0] == mujoco.mjtBias.mjBIAS_AFFINE and act.biasprm[2] < 0  # velocity servo
        assert act.ctrllimited[0] and act.ctrlrange[0] < 0 < act.ctrlrange[1]
        assert act.forcelimited[0] and act.forcerange[0] < 0 < act.forcerange[1]
    assert robot.opt.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    assert robot.material("paint").id >= 0


def test_footprint_faces_and_contacts(robot: mujoco.MjModel):
    chassis = robot.geom("chassis")
    assert chassis.type[0] == mujoco.mjtGeom.mjGEOM_CYLINDER and chassis.size[0] <= 0.18
    assert robot.site("bumper").pos[0] > chassis.size[0]  # the bumper is at the front, +x
    casters = [robot.geom(n) for n in ("caster_front", "caster_rear")]
    for caster in casters:
        assert caster.type[0] == mujoco.mjtGeom.mjGEOM_SPHERE and caster.priority[0] >= 1
        assert caster.friction[0] < 0.05
    bumper = [robot.geom(n) for n in ("bumper_left", "bumper_right", "bumper_middle")]
    for part in bumper:  # priority over the objects' own (1), so the bumper's low friction holds
        assert part.priority[0] >= 2 and part.friction[0] <= 0.1
    # Concave: the wings stand ahead of the middle, symmetric about the x axis, angled inward.
    assert bumper[0].pos[1] == pytest.approx(-bumper[1].pos[1]) and bumper[0].pos[1] > 0
    assert bumper[0].pos[0] > bumper[2].pos[0]
    assert bumper[0].quat[3] == pytest.approx(-bumper[1].quat[3]) and bumper[0].quat[3] < 0
    painted = [g for g in range(robot.ngeom) if robot.geom_matid[g] == robot.material("paint").id]
    visual = [g for g in range(robot.ngeom) if robot.geom_contype[g] == 0 and robot.geom_conaffinity[g] == 0]
    assert painted and set(painted) <= set(visual)
    colliding = set(range(robot.ngeom)) - set(visual)
    assert all(robot.geom_matid[g] == -1 for g in colliding)  # collision geoms carry no look
    assert all(robot.geom_group[g] == 3 for g in colliding) and all(robot.geom_group[g] == 2 for g in visual)


def test_attaches_twice_with_prefixes_and_recolours_per_robot():
    spec = mujoco.MjSpec()
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST  # the scene's; the child's is not used
    spec.option.timestep = 0.004                                      # likewise (the arena's and the robot's)
    for prefix, x in (("yellow/", 0.0), ("red/", 1.0)):
        frame = spec.worldbody.add_frame(name=prefix + "mount", pos=[x, 0, 0])
        frame.attach_body(mujoco.MjSpec.from_file(str(ROBOT_FILE)).body("base"), prefix, "")
    model = spec.compile()
    model.material("yellow/paint").rgba = [1, 0.85, 0.1, 1]
    model.material("red/paint").rgba = [0.85, 0.1, 0.1, 1]
    assert model.nu == 4 and model.actuator("red/left_wheel").id != model.actuator("yellow/left_wheel").id
    assert not np.allclose(model.material("yellow/paint").rgba, model.material("red/paint").rgba)


def test_positive_wheel_speed_drives_forward_and_random_controls_stay_sane():
    model, data = build(robot_pose=(0.0, 0.0, 0.5))
    ids = [model.actuator(PREFIX + n).id for n in ("left_wheel", "right_wheel")]
    data.ctrl[ids] = 6.0
    mujoco.mj_step(model, data, nstep=500)  # 1 s
    moved = data.body(PREFIX + "base").xpos[:2]
    assert np.linalg.norm(moved) > 0.2
    assert np.dot(moved / np.linalg.norm(moved), [np.cos(0.5), np.sin(0.5)]) > 0.99
    rng = np.random.default_rng(7)
    low, high = model.actuator_ctrlrange[ids].T
    for _ in range(100):  # 2 s of bounded random wheel commands
        data.ctrl[ids] = rng.uniform(low, high)
        mujoco.mj_step(model, data, nstep=10)
    assert all(w.number == 0 for w in data.warning)
    base = data.body(PREFIX + "base")
    assert base.xmat[8] > 0.98 and abs(base.xpos[2]) < 0.01  # upright, on the floor


def test_driving_into_a_wall_at_full_command_keeps_the_tyres_down():
    """Motor torque reaction plus the bumper's push couple must not lift the nose onto the rear caster."""
    model, data = build(walls={"wall": (0.3, 0.0, 0.05, 0.5)})
    ids = [model.actuator(PREFIX + n).id for n in ("left_wheel", "right_wheel")]
    tyres = {model.geom(PREFIX + n).id for n in ("left_tyre", "right_tyre")}
    data.ctrl[ids] = model.actuator_ctrlrange[ids, 1]
    mujoco.mj_step(model, data, nstep=1000)  # 2 s: hits the wall after about 0.1 s
    on_floor = []
    for _ in range(250):
        mujoco.mj_step(model, data, nstep=2)
        on_floor.append(tyres <= {int(g) for c in data.contact for g in c.geom})
    assert all(on_floor)
    wheel_speed = [data.joint(PREFIX + n).qvel[0] for n in ("left_wheel", "right_wheel")]
    assert np.abs(wheel_speed).max() < 0.5  # stalled against the wall, not spinning
    assert all(w.number == 0 for w in data.warning)
