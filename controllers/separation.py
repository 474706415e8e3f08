"""Separation of two arms: the least distance between one arm's collision geoms at a candidate joint reference
and every other arm's, where those stand now and where their joint references send them.

An arm controller asks `SeparationGuard.distance` before it sends a new joint reference
(`controllers.arm.ArmController`, gain `separation`): a reference that would bring the arms nearer than the
separation is not sent. Each collision geom is taken as a capsule (a segment and a radius) that holds it:

- capsule: its own segment and radius;
- cylinder: its axis, half height and radius (the capsule's round ends stand out past the flat ones);
- box: its longest axis and the hypotenuse of the other two half extents (a paddle 8 x 28 x 38 mm becomes a
  38 mm segment of radius 14.6 mm: exact at its edges, 10.6 mm wide of its faces).

The other arms' joint references are read from the commands of their position servos (``data.ctrl``:
ctrl is the joint angle), the only thing an arm can see of where another is going.

`SeparationGuard.clearance` also gives what a detour (`controllers.detour`) must keep: the distance from each
obstacle (the other colliding geoms standing on the arm's surface, as capsules, where they are now) and the
lowest point of each of the arm's own geoms (exact for boxes, capsules and cylinders).
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np


def segment_distances(p0: np.ndarray, p1: np.ndarray, q0: np.ndarray, q1: np.ndarray) -> np.ndarray:
    """Least distance between segments ``p0[k]``-``p1[k]`` and ``q0[k]``-``q1[k]`` ((k, 3) each).

    The closest points are ``p0 + s d1`` and ``q0 + t d2`` (``d1 = p1 - p0``, ``d2 = q1 - q0``,
    ``r = p0 - q0``): unclamped ``s = (b f - c e) / (a e - b^2)`` with ``a = d1.d1``, ``b = d1.d2``,
    ``c = d1.r``, ``e = d2.d2``, ``f = d2.r``, clamped into [0, 1]; then ``t = (b s + f) / e``, and where
    ``t`` leaves [0, 1] it is clamped and ``s`` recomputed for it (Ericson, Real-Time Collision Detection,
    5.1.9).

    Returns:
        (k,) distances.
    """
    d1, d2, r = p1 - p0, q1 - q0, p0 - q0
    a = np.maximum(np.einsum("kj,kj->k", d1, d1), 1e-18)
    e = np.maximum(np.einsum("kj,kj->k", d2, d2), 1e-18)
    b, c, f = np.einsum("kj,kj->k", d1, d2), np.einsum("kj,kj->k", d1, r), np.einsum("kj,kj->k", d2, r)
    denom = a * e - b * b
    s = np.where(denom > 1e-12 * a * e, np.clip((b * f - c * e) / np.maximum(denom, 1e-30), 0.0, 1.0), 0.0)
    t = (b * s + f) / e
    s = np.where(t < 0.0, np.clip(-c / a, 0.0, 1.0), np.where(t > 1.0, np.clip((b - c) / a, 0.0, 1.0), s))
    t = np.clip(t, 0.0, 1.0)
    return np.linalg.norm(r + d1 * s[:, None] - d2 * t[:, None], axis=1)


def geom_capsules(model: mujoco.MjModel, ids: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The capsule holding each geom ``ids`` (n,): its segment's local axis index (0-2), half length and
    radius, (n,) each (module docstring). Raises ValueError for a geom kind other than capsule, cylinder
    or box."""
    axis, half, radius = np.zeros(len(ids), dtype=int), np.zeros(len(ids)), np.zeros(len(ids))
    for k, g in enumerate(ids):
        size = model.geom_size[g]
        kind = int(model.geom_type[g])
        if kind in (int(mujoco.mjtGeom.mjGEOM_CAPSULE), int(mujoco.mjtGeom.mjGEOM_CYLINDER)):
            axis[k], half[k], radius[k] = 2, size[1], size[0]
        elif kind == int(mujoco.mjtGeom.mjGEOM_BOX):
            axis[k] = int(np.argmax(size))
            half[k] = size[axis[k]]
            radius[k] = float(np.hypot(*np.delete(size, axis[k])))
        else:
            raise ValueError(f"geom {model.geom(g).name!r}: kind {kind} is not a capsule, cylinder or box")
    return axis, half, radius


def lowest_points(model: mujoco.MjModel, data: mujoco.MjData, ids: np.ndarray) -> np.ndarray:
    """World z (n,) of the lowest point of each geom ``ids`` (n,) in ``data``: a box's centre less
    ``sum_i |R[2, i]| h_i``; a capsule's less ``|R[2, 2]| h + r``; a cylinder's less ``|R[2, 2]| h + r
    sqrt(1 - R[2, 2]^2)`` (R the geom's rotation, h its half extents, r its radius)."""
    size = model.geom_size[ids]                                                          # (n, 3)
    up = np.abs(data.geom_xmat[ids].reshape(-1, 3, 3)[:, 2, :])                           # (n, 3): |R[2, i]|
    kind = model.geom_type[ids]
    box = np.sum(up * size, axis=1)
    capsule = up[:, 2] * size[:, 1] + size[:, 0]
    cylinder = up[:, 2] * size[:, 1] + size[:, 0] * np.sqrt(np.maximum(1.0 - up[:, 2] ** 2, 0.0))
    depth = np.where(kind == mujoco.mjtGeom.mjGEOM_BOX, box,
                     np.where(kind == mujoco.mjtGeom.mjGEOM_CAPSULE, capsule, cylinder))
    return data.geom_xpos[ids, 2] - depth


@dataclass(frozen=True)
class Clearance:
    """How one arm at a joint reference stands (`SeparationGuard.clearance`).

    Attributes:
        arms: Least capsule distance from the other arms, now and at their references, m.
        obstacles: Least capsule distance of the arm from each obstacle, (k,), m.
        lowest: Lowest world z of each of the arm's own geoms (`SeparationGuard.own`), (n,), m.
    """

    arms: float
    obstacles: np.ndarray
    lowest: np.ndarray


class SeparationGuard:
    """Distance of one arm at a candidate joint reference from the other arms (module docstring).

    Attributes:
        own: This arm's colliding geom ids, (n,).
        other: The other arms' colliding geom ids, (m,).
        obstacles: Colliding geoms of neither arm that stand on the arm's surface, (k,): those boxes,
            capsules and cylinders whose lowest point, in the model's reference pose, is not below the
            arm's base origin (objects, walls; not the table or the floor under it).
    """

    def __init__(self, model: mujoco.MjModel, root_body: int, qpos_ids: np.ndarray,
                 other_roots: np.ndarray) -> None:
        """Binds to a compiled model.

        Args:
            model: The model holding every arm.
            root_body: This arm's root body id (its fixed base).
            qpos_ids: ``qpos`` index of each of this arm's joints, (6,).
            other_roots: Root body ids of the other arms, (k,).
        """
        colliding = (model.geom_contype != 0) | (model.geom_conaffinity != 0)
        roots = model.body_rootid[model.geom_bodyid]
        self.own = np.flatnonzero(colliding & (roots == root_body))
        self.other = np.flatnonzero(colliding & np.isin(roots, other_roots))
        self._own_caps = geom_capsules(model, self.own)
        self._other_caps = geom_capsules(model, self.other)
        rest = mujoco.MjData(model)
        mujoco.mj_kinematics(model, rest)
        kinds = np.isin(model.geom_type, [mujoco.mjtGeom.mjGEOM_BOX, mujoco.mjtGeom.mjGEOM_CAPSULE,
                                          mujoco.mjtGeom.mjGEOM_CYLINDER])
        candidates = np.flatnonzero(colliding & kinds & (roots != root_body) & ~np.isin(roots, other_roots))
        surface = rest.xpos[root_body, 2]
        self.obstacles = candidates[lowest_points(model, rest, candidates) >= surface - 1e-6]
        self._obstacle_caps = geom_capsules(model, self.obstacles)
        servos = np.flatnonzero(model.actuator_trntype == mujoco.mjtTrn.mjTRN_JOINT)
        theirs = np.isin(model.body_rootid[model.jnt_bodyid[model.actuator_trnid[servos, 0]]], other_roots)
        self._other_ctrl = servos[theirs]
        self._other_qpos = model.jnt_qposadr[model.actuator_trnid[self._other_ctrl, 0]]
        self._qpos_ids = np.asarray(qpos_ids)
        self._model = model
        self._scratch = mujoco.MjData(model)
        # every (own geom, other geom) pair, twice: the other arm now, and at its joint reference
        n, m = len(self.own), len(self.other)
        self._i, self._j = np.repeat(np.arange(n), 2 * m), np.tile(np.arange(2 * m), n)

    @staticmethod
    def _segments(data: mujoco.MjData, ids: np.ndarray, caps: tuple[np.ndarray, np.ndarray, np.ndarray]
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        axis, half, radius = caps
        rot = data.geom_xmat[ids].reshape(-1, 3, 3)
        direction = rot[np.arange(len(ids)), :, axis] * half[:, None]                    # (n, 3)
        centre = data.geom_xpos[ids]
        return centre - direction, centre + direction, radius

    def distance(self, data: mujoco.MjData, q: np.ndarray) -> float:
        """Least surface distance (m, negative when they overlap) between this arm's capsules with its joints
        at ``q`` (6,) and the other arms' capsules, both where they stand in ``data`` and at their joint
        references (``data.ctrl``)."""
        if not len(self.other):
            return float("inf")
        s = self._scratch
        s.qpos[:] = data.qpos
        s.qpos[self._qpos_ids] = q
        s.qpos[self._other_qpos] = data.ctrl[self._other_ctrl]
        mujoco.mj_kinematics(self._model, s)
        a0, a1, ra = self._segments(s, self.own, self._own_caps)
        now = self._segments(data, self.other, self._other_caps)
        ref = self._segments(s, self.other, self._other_caps)
        b0, b1, rb = (np.concatenate([x, y]) for x, y in zip(now, ref, strict=True))
        i, j = self._i, self._j
        return float(np.min(segment_distances(a0[i], a1[i], b0[j], b1[j]) - ra[i] - rb[j]))

    def clearance(self, data: mujoco.MjData, q: np.ndarray) -> Clearance:
        """The `Clearance` of this arm with its joints at ``q`` (6,): from the other arms (as `distance`),
        from each obstacle where it stands in ``data``, and the lowest point of each own geom."""
        arms = self.distance(data, q)            # leaves this arm at q, the others at their references
        s = self._scratch
        a0, a1, ra = self._segments(s, self.own, self._own_caps)
        b0, b1, rb = self._segments(data, self.obstacles, self._obstacle_caps)
        n, k = len(self.own), len(self.obstacles)
        i, j = np.repeat(np.arange(n), k), np.tile(np.arange(k), n)
        gaps = (segment_distances(a0[i], a1[i], b0[j], b1[j]) - ra[i] - rb[j]).reshape(n, k)
        return Clearance(arms, gaps.min(axis=0, initial=np.inf),
                         lowest_points(self._model, s, self.own))
