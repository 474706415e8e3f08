"""Damped-least-squares differential inverse kinematics of a serial arm on MuJoCo's site Jacobian.

One shape convention: an arm has ``n`` hinge joints; ``q`` is shape ``(n,)``, a pose error ``e`` is
``(6,)`` = (position error in metres, rotation error in radians), the Jacobian ``J`` is ``(6, n)``. A step is

    dq = J^T (J J^T + lambda^2 I)^-1 W e,   J <- W J,   W = diag(1, 1, 1, w_r, w_r, w_r)

(the damped least-squares solution of ``J dq = e``), then ``q + dq`` is clipped into the joint limits. The
Jacobian is taken on a scratch `mujoco.MjData` holding the arm at the configuration being solved, so the
simulation's own data is never written.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import mujoco
import numpy as np


def rotation_error(current: np.ndarray, target: np.ndarray) -> np.ndarray:
    """Rotation vector (3,) taking frame ``current`` toward ``target``, both (3, 3) rotation matrices.

    Uses ``e = 0.5 * sum_i cross(current[:, i], target[:, i])``: exact in direction and equal to
    ``sin(angle)`` times the axis, so it stays bounded for large errors.
    """
    return 0.5 * np.cross(current.T, target.T).sum(axis=0)


def dls_step(jac: np.ndarray, error: np.ndarray, damping: float) -> np.ndarray:
    """Damped least-squares step ``dq (n,) = J^T (J J^T + damping^2 I)^-1 e`` for ``J (m, n)``, ``e (m,)``."""
    m = jac.shape[0]
    return jac.T @ np.linalg.solve(jac @ jac.T + damping**2 * np.eye(m), error)


def tool_down_frame(face_normal: Sequence[float]) -> np.ndarray:
    """Rotation (3, 3) of an end-effector whose x axis is the horizontal ``face_normal``, z axis world up."""
    x = np.array([face_normal[0], face_normal[1], 0.0], dtype=float)
    x /= np.linalg.norm(x)
    z = np.array([0.0, 0.0, 1.0])
    return np.column_stack([x, np.cross(z, x), z])


@dataclass(frozen=True)
class ArmChain:
    """The joints and end-effector site of one arm in a compiled model, resolved by name.

    Attributes:
        qpos_ids: Index into ``qpos`` of each arm joint, shape (n,).
        dof_ids: Index into ``qvel`` (Jacobian column) of each arm joint, shape (n,).
        lower: Lower joint limits, rad, shape (n,).
        upper: Upper joint limits, rad, shape (n,).
        site_id: The end-effector site.
    """

    qpos_ids: np.ndarray
    dof_ids: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    site_id: int

    @classmethod
    def bind(cls, model: mujoco.MjModel, joint_names: Sequence[str], site_name: str) -> ArmChain:
        """Resolves hinge joints and a site by full name.

        Raises:
            KeyError: naming a joint or site the model lacks.
            ValueError: naming a joint that is not a limited hinge.
        """
        joints = []
        for name in joint_names:
            try:
                joints.append(model.joint(name).id)
            except KeyError:
                raise KeyError(f"the model has no joint named {name!r}") from None
            j = joints[-1]
            if model.jnt_type[j] != mujoco.mjtJoint.mjJNT_HINGE or not model.jnt_limited[j]:
                raise ValueError(f"joint {name!r} must be a limited hinge")
        try:
            site = model.site(site_name).id
        except KeyError:
            raise KeyError(f"the model has no site named {site_name!r}") from None
        ids = np.asarray(joints)
        return cls(qpos_ids=model.jnt_qposadr[ids].copy(), dof_ids=model.jnt_dofadr[ids].copy(),
                   lower=model.jnt_range[ids, 0].copy(), upper=model.jnt_range[ids, 1].copy(), site_id=site)


class DifferentialIK:
    """Solves end-effector poses for one arm, on its own scratch data.

    Attributes:
        chain: The arm's joints and site.
        damping: DLS damping ``lambda`` (in the units of the weighted error, metres).
        rotation_weight: Weight ``w_r`` of a radian of rotation error against a metre of position error.
        limit_margin: Distance kept from each joint limit, rad.
    """

    def __init__(self, model: mujoco.MjModel, chain: ArmChain, *, damping: float, rotation_weight: float,
                 limit_margin: float) -> None:
        self.model = model
        self.chain = chain
        self.damping = float(damping)
        self.rotation_weight = float(rotation_weight)
        self.lower = chain.lower + limit_margin
        self.upper = chain.upper - limit_margin
        self._scratch = mujoco.MjData(model)
        self._jacp = np.zeros((3, model.nv))
        self._jacr = np.zeros((3, model.nv))
        self._weights = np.array([1.0, 1.0, 1.0, rotation_weight, rotation_weight, rotation_weight])

    def forward(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Site position (3,) and rotation (3, 3) at joint angles ``q`` (n,)."""
        d = self._scratch
        d.qpos[self.chain.qpos_ids] = q
        mujoco.mj_kinematics(self.model, d)
        mujoco.mj_comPos(self.model, d)
        s = self.chain.site_id
        return d.site_xpos[s].copy(), d.site_xmat[s].reshape(3, 3).copy()

    def step(self, q: np.ndarray, target_pos: np.ndarray, target_rot: np.ndarray,
             max_position_step: float = np.inf,
             max_rotation_step: float = np.inf) -> tuple[np.ndarray, float]:
        """One DLS step from ``q`` (n,) toward a pose; returns the new ``q`` (in limits), the position error.

        Args:
            q: Joint angles, rad, shape (n,).
            target_pos: Site position, world frame, shape (3,).
            target_rot: Site rotation, shape (3, 3).
            max_position_step: Largest position error taken in one step, m (the rest is left for later).
            max_rotation_step: Largest rotation error taken in one step, rad.

        Returns:
            ``(q_new (n,), |position error| before the step, m)``.
        """
        pos, rot = self.forward(q)
        e_pos = np.asarray(target_pos, dtype=float) - pos
        e_rot = rotation_error(rot, target_rot)
        dist, angle = float(np.linalg.norm(e_pos)), float(np.linalg.norm(e_rot))
        if dist > max_position_step:
            e_pos *= max_position_step / dist
        if angle > max_rotation_step:
            e_rot *= max_rotation_step / angle
        mujoco.mj_jacSite(self.model, self._scratch, self._jacp, self._jacr, self.chain.site_id)
        jac = np.vstack([self._jacp, self._jacr])[:, self.chain.dof_ids]      # (6, n)
        w = self._weights
        dq = dls_step(w[:, None] * jac, w * np.concatenate([e_pos, e_rot]), self.damping)
        return np.clip(q + dq, self.lower, self.upper), dist

    def solve(self, q0: np.ndarray, target_pos: np.ndarray, target_rot: np.ndarray, *,
              tolerance: float = 1e-4, rotation_tolerance: float = 1e-3,
              iterations: int = 300) -> tuple[np.ndarray, bool]:
        """Iterates `step` from ``q0`` (n,) until the pose error is within tolerance.

        Returns:
            ``(q (n,), converged)``: the last joint angles and whether both errors are within tolerance.
        """
        q = np.clip(np.asarray(q0, dtype=float), self.lower, self.upper)
        for _ in range(iterations):
            q, _ = self.step(q, target_pos, target_rot, max_position_step=0.05, max_rotation_step=0.2)
            pos, rot = self.forward(q)
            if (np.linalg.norm(np.asarray(target_pos) - pos) < tolerance
                    and np.linalg.norm(rotation_error(rot, target_rot)) < rotation_tolerance):
                return q, True
        return q, False
