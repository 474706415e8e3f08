"""The detour planner: a joint path around the other arm that every check along it finds free, repeatably."""

import mujoco
import numpy as np
import pytest

from controllers import make_controller
from controllers.arm import ARM_JOINTS
from controllers.detour import DetourPlanner, DetourSettings, _bisection_order, chain_reach
from controllers.ik import tool_down_frame
from controllers.separation import lowest_points
from socialmdp.physical.tabletop import build_tabletop
from socialmdp.world.layout import builtin_layout


@pytest.fixture(scope="module")
def standoff():
    """Red's paddle rests at the table's centre; yellow's paddle must go from 9 cm on one side of it to 9 cm
    on the other at table height: the straight joint path runs through red's paddle and tool."""
    scene = build_tabletop(builtin_layout("default"))
    model, data = scene.model, mujoco.MjData(scene.model)
    mujoco.mj_forward(model, data)
    arms = {a: make_controller("arm", f"{a}/") for a in ("yellow", "red")}
    for arm in arms.values():
        arm._bind(model)
    z = float(data.body("red/base").xpos[2]) + arms["red"].gains.work_height
    red = arms["red"]
    q_red, ok = red._ik.solve(data.qpos[red._chain.qpos_ids], [0.0, 0.0, z], tool_down_frame((1.0, 0.0)))
    assert ok
    data.qpos[red._chain.qpos_ids] = q_red
    data.ctrl[[model.actuator(f"red/{j}").id for j in ARM_JOINTS]] = q_red
    mujoco.mj_forward(model, data)
    yellow = arms["yellow"]
    ends = []
    for y in (0.09, -0.09):
        q, ok = yellow._ik.solve(data.qpos[yellow._chain.qpos_ids], [0.0, y, z], tool_down_frame((0.0, 1.0)))
        assert ok
        ends.append(q)
    return model, data, yellow, ends


def test_the_detour_keeps_its_floor_everywhere_and_the_arms_never_meet(standoff):
    model, data, yellow, (q0, q1) = standoff
    planner = DetourPlanner(yellow._guard, yellow._ik.lower, yellow._ik.upper, yellow._planner.weights)
    surface = float(data.body("yellow/base").xpos[2])
    straight = [q0 + (q1 - q0) * t for t in np.linspace(0.0, 1.0, 50)]
    assert min(yellow._guard.distance(data, q) for q in straight) < 0.0        # the way across is blocked
    path = planner.plan(data, q0, q1, surface, np.random.default_rng(0))
    assert path is not None and np.array_equal(path[0], q0) and np.array_equal(path[-1], q1)
    floor = planner.floor
    scratch = mujoco.MjData(model)
    scratch.qpos[:] = data.qpos
    red_root = model.body("red/base").id
    red = [g for g in range(model.ngeom)
           if model.body_rootid[model.geom_bodyid[g]] == red_root and model.geom_contype[g]]
    for a, b in zip(path[:-1], path[1:], strict=True):
        for t in np.linspace(0.0, 1.0, 40):
            q = a + (b - a) * t
            c = yellow._guard.clearance(data, q)
            # between checks `resolution` apart a distance falls by at most half of it
            half = planner.settings.resolution / 2
            assert c.arms >= floor.arms - half and np.all(c.obstacles >= floor.obstacles - half)
            assert np.all(c.lowest >= floor.lowest - half)
            scratch.qpos[yellow._chain.qpos_ids] = q
            mujoco.mj_kinematics(model, scratch)
            assert min(mujoco.mj_geomDistance(model, scratch, int(g), int(h), 1.0, None)
                       for g in yellow._guard.own for h in red) > 0.0
    assert floor.arms == pytest.approx(planner.settings.clearance)
    assert np.all(floor.lowest >= surface)                           # nothing of yellow under the table top
    again = planner.plan(data, q0, q1, surface, np.random.default_rng(0))
    assert len(again) == len(path) and all(np.array_equal(a, b) for a, b in zip(again, path, strict=True))


def test_there_is_no_detour_to_a_goal_inside_the_other_arm(standoff):
    model, data, yellow, (q0, _) = standoff
    z = float(data.body("yellow/base").xpos[2]) + yellow.gains.work_height
    inside, ok = yellow._ik.solve(q0, [0.0, 0.0, z], tool_down_frame((0.0, 1.0)))     # red's paddle is there
    assert ok and yellow._guard.distance(data, inside) < 0.0
    planner = DetourPlanner(yellow._guard, yellow._ik.lower, yellow._ik.upper, yellow._planner.weights,
                            DetourSettings(budget=200))
    assert planner.plan(data, q0, inside, z, np.random.default_rng(0)) is None and planner.checks == 0


def test_the_metric_bounds_how_far_the_paddle_moves_and_lowest_points_are_exact():
    scene = build_tabletop(builtin_layout("default"))
    model = scene.model
    joints = np.array([model.joint(f"yellow/{j}").id for j in ARM_JOINTS])
    site = model.site("yellow/pusher").id
    weights = chain_reach(model, joints, site, 0.0)
    assert np.all(np.diff(weights) < 0) and 0.8 < weights[0] < 1.2
    rng = np.random.default_rng(1)
    data, moved = mujoco.MjData(model), mujoco.MjData(model)
    qadr = model.jnt_qposadr[joints]
    lo, hi = model.jnt_range[joints].T
    root = model.body("yellow/base").id
    own = np.array([g for g in range(model.ngeom) if model.body_rootid[model.geom_bodyid[g]] == root
                    and model.geom_contype[g]])
    signs = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], dtype=float)   # (8, 3)
    angle = np.linspace(0.0, 2.0 * np.pi, 3601)
    for _ in range(30):
        q = rng.uniform(0.5 * lo, 0.5 * hi)
        dq = rng.normal(0.0, 0.05, 6)
        data.qpos[qadr], moved.qpos[qadr] = q, q + dq
        mujoco.mj_kinematics(model, data)
        mujoco.mj_kinematics(model, moved)
        assert np.linalg.norm(moved.site_xpos[site] - data.site_xpos[site]) <= np.abs(dq) @ weights + 1e-9
        for g, low in zip(own, lowest_points(model, data, own), strict=True):
            rot, size, centre = data.geom_xmat[g].reshape(3, 3), model.geom_size[g], data.geom_xpos[g]
            if model.geom_type[g] == mujoco.mjtGeom.mjGEOM_BOX:
                sampled = np.min((centre + (signs * size) @ rot.T)[:, 2])
            else:          # capsule or cylinder: rims of the end circles (a capsule's ends are spheres)
                ends = centre + np.outer([-1.0, 1.0], rot[:, 2] * size[1])                        # (2, 3)
                if model.geom_type[g] == mujoco.mjtGeom.mjGEOM_CAPSULE:
                    sampled = np.min(ends[:, 2]) - size[0]
                else:
                    rim = np.cos(angle)[:, None] * rot[:, 0] + np.sin(angle)[:, None] * rot[:, 1]  # (k, 3)
                    sampled = np.min(ends[:, None, 2] + size[0] * rim[None, :, 2])
            assert low == pytest.approx(sampled, abs=1e-6)


def test_bisection_order_visits_every_check_point_once_the_far_end_first():
    for n in (1, 2, 7, 16, 33):
        order = _bisection_order(n)
        assert order[0] == n and sorted(order) == list(range(1, n + 1))
