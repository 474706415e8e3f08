"""models/robots/arm: the arm and its scene compile, are named, keep visual and collision apart, step."""

import mujoco
import numpy as np
import pytest

from controllers.arm import ARM_JOINTS, BASE, PUSHER
from socialmdp.physical import assets

ARM = ("robots", "arm", "arm.xml")
SCENE = ("robots", "arm", "scene.xml")


def _model(parts) -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_path(str(assets.model_path(*parts)))


@pytest.mark.parametrize("parts", [ARM, SCENE])
def test_arm_files_compile_with_every_element_named(parts):
    model = _model(parts)
    kinds = {"body": (model.nbody, model.body), "geom": (model.ngeom, model.geom),
             "joint": (model.njnt, model.joint), "actuator": (model.nu, model.actuator),
             "site": (model.nsite, model.site), "material": (model.nmat, model.material)}
    unnamed = [f"{kind} {i}" for kind, (n, get) in kinds.items() for i in range(n) if not get(i).name]
    assert unnamed == []
    assert model.opt.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST


def test_six_limited_hinges_each_driven_by_a_position_servo_over_its_whole_range():
    model = _model(ARM)
    assert [model.joint(i).name for i in range(model.njnt)] == list(ARM_JOINTS)
    assert [model.actuator(i).name for i in range(model.nu)] == list(ARM_JOINTS)
    assert np.all(model.jnt_type == mujoco.mjtJoint.mjJNT_HINGE) and np.all(model.jnt_limited)
    assert np.all(model.actuator_trnid[:, 0] == np.arange(6))
    # Position servo: force = kp (ctrl - q) - kv qdot, ctrl range = joint range.
    assert np.all(model.actuator_gainprm[:, 0] > 0)
    np.testing.assert_allclose(model.actuator_biasprm[:, 1], -model.actuator_gainprm[:, 0])
    assert np.all(model.actuator_biasprm[:, 2] < 0)
    np.testing.assert_allclose(model.actuator_ctrlrange, model.jnt_range)
    assert model.body(BASE).id == 1 and model.body_weldid[1] == 0  # mounted: no free joint


def test_visual_and_collision_geoms_are_apart_and_the_paddle_is_the_pushers_own_box():
    model = _model(ARM)
    for g in range(model.ngeom):
        name, collides = model.geom(g).name, bool(model.geom_contype[g] or model.geom_conaffinity[g])
        if name.endswith("_visual"):
            assert not collides and model.geom_group[g] == 2, name
        else:
            assert collides and model.geom_group[g] == 3 and model.geom_matid[g] == -1, name
    paddle = model.geom("paddle")
    assert paddle.bodyid[0] == model.body(PUSHER).id and paddle.type[0] == mujoco.mjtGeom.mjGEOM_BOX
    assert model.site(PUSHER).bodyid[0] == model.body(PUSHER).id


def test_proportions_and_masses_are_those_the_readme_states():
    model = _model(ARM)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    shoulder = data.xpos[model.body("upper_arm").id]
    wrist = data.xpos[model.body("wrist_1").id]
    # Upper arm 0.45 + forearm 0.40: the wrist's reach from the shoulder; the pusher 0.08 further out.
    assert np.linalg.norm(np.array([0.0, 0.0, 0.45]) + np.array([0.4, 0.0, 0.0])) == pytest.approx(
        np.linalg.norm(wrist - shoulder), abs=1e-9)
    assert data.site(PUSHER).xpos[0] == pytest.approx(0.48)
    assert model.body_subtreemass[model.body(BASE).id] == pytest.approx(17.76, abs=0.01)


def test_scene_steps_two_seconds_of_bounded_random_servo_targets_without_warnings():
    model = _model(SCENE)
    data = mujoco.MjData(model)
    rng = np.random.default_rng(0)
    lo, hi = model.actuator_ctrlrange.T
    for _ in range(20):
        data.ctrl[:] = rng.uniform(lo, hi) * 0.5
        mujoco.mj_step(model, data, nstep=50)
    assert all(w.number == 0 for w in data.warning)
    lo, hi = model.jnt_range.T
    assert np.all(data.qpos >= lo - 1e-3) and np.all(data.qpos <= hi + 1e-3)


def test_servos_hold_a_pose_against_gravity_with_gravity_compensation():
    model = _model(SCENE)
    data = mujoco.MjData(model)
    target = np.array([0.3, 0.6, -0.8, -0.3, 0.2, 0.5])
    data.ctrl[:] = target
    mujoco.mj_step(model, data, nstep=1000)
    np.testing.assert_allclose(data.qpos, target, atol=2e-3)
