"""The separation guard's distances: exact for segments, never more than MuJoCo's between the arms' geoms."""

import mujoco
import numpy as np

from controllers.arm import ARM_JOINTS
from controllers.separation import SeparationGuard, segment_distances
from socialmdp.physical.tabletop import build_tabletop
from socialmdp.world.layout import builtin_layout


def test_segment_distances_equal_the_least_distance_over_densely_sampled_points():
    rng = np.random.default_rng(3)
    p0, p1, q0, q1 = (rng.uniform(-1.0, 1.0, (200, 3)) for _ in range(4))
    p1[:20] = p0[:20] + 1e-3 * (p1[:20] - p0[:20])            # nearly points
    q1[20:40] = q0[20:40] + 2.0 * (p1[20:40] - p0[20:40])      # parallel pairs
    # points along the first segment, each at its exact distance from the second
    t = np.linspace(0.0, 1.0, 4001)
    a = p0[:, None, :] + t[None, :, None] * (p1 - p0)[:, None, :]                       # (200, 4001, 3)
    d = (q1 - q0)[:, None, :]
    along = np.clip(np.sum((a - q0[:, None, :]) * d, axis=-1) / np.sum(d * d, axis=-1), 0.0, 1.0)
    sampled = np.linalg.norm(a - q0[:, None, :] - along[..., None] * d, axis=-1).min(axis=1)
    exact = segment_distances(p0, p1, q0, q1)
    assert np.all(exact <= sampled + 1e-12)
    np.testing.assert_allclose(exact, sampled, atol=1e-3)     # samples 1/4000 of a segment up to 3.5 long


def test_the_guard_never_reports_more_than_the_least_geom_distance_between_the_arms():
    # Random poses of both arms (joint references = the poses): the guard's capsules hold the geoms, so
    # its distance is at most MuJoCo's least signed distance between any yellow and any red collision geom.
    scene = build_tabletop(builtin_layout("default"))
    model, data = scene.model, mujoco.MjData(scene.model)
    ids = {a: model.jnt_qposadr[[model.joint(f"{a}/{j}").id for j in ARM_JOINTS]] for a in ("yellow", "red")}
    acts = {a: [model.actuator(f"{a}/{j}").id for j in ARM_JOINTS] for a in ("yellow", "red")}
    guard = SeparationGuard(model, model.body("yellow/base").id, ids["yellow"],
                            np.array([model.body("red/base").id]))
    rng = np.random.default_rng(0)
    lo, hi = model.jnt_range[[model.joint(f"red/{j}").id for j in ARM_JOINTS]].T
    gaps = []
    for _ in range(60):
        for a in ("yellow", "red"):
            data.qpos[ids[a]] = rng.uniform(0.5 * lo, 0.5 * hi)
            data.ctrl[acts[a]] = data.qpos[ids[a]]
        mujoco.mj_kinematics(model, data)
        true = min(mujoco.mj_geomDistance(model, data, int(g), int(h), 10.0, None)
                   for g in guard.own for h in guard.other)
        ours = guard.distance(data, data.qpos[ids["yellow"]])
        assert ours <= true + 1e-9
        gaps.append(true - ours)
    assert np.median(gaps) < 0.05   # a bound, but not a loose one
