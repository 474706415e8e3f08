"""Arm controller: Cartesian waypoints of a paddle end-effector turned into joint targets by differential IK.

Any arm with the joints and actuators `ARM_JOINTS` (position servos), a site `pusher` on a body `pusher` whose
collision box is the paddle (face normal: the body's x axis), and a fixed body `base` on the surface it works
on fits (`models/robots/arm`). The end-effector keeps the tool pointing down and moves at the working height
`work_height` above the base's origin (the table), so in the grid abstraction it is the agent.

Each control update moves a reference point along the current straight leg (trapezoidal speed profile), takes
damped-least-squares IK steps (`controllers.ik`) from the previous joint reference toward it and sends the
result, clipped into the joint limits, to the servos. A leg ends when the end-effector is within
`position_tolerance` of its end and nearly still. The end-effector's distance from a leg's end at the
moment the reference gets there is kept in `waypoint_errors` (the tracking error at waypoints: the lag of
the servoed arm behind its Cartesian reference, before it settles).

- `GoTo(x, y)`: one leg to ``(x, y, work height)``; the paddle keeps its yaw.
- `Push(body, x, y, axis)`: approach to the pre-push point behind the object (straight at table height when
  the way is clear, else up to `hover_height`, over and down), push along the axis until the object's
  origin would be at the target, retract straight back to the task's ``release`` point (by `retract` when
  it has none: the paddle always leaves the object), wait for the object to rest and check it is within
  `target_tolerance`. An object that slips sideways off the paddle, or a push short of the target, is
  approached again (at most `max_reapproaches` times), then the push fails.

Passing the other arm: two arms each in one vertical plane cannot swap in that plane, so while another
arm's paddle (any site named `pusher` in the model) lies nearer this arm's base than its own paddle, the
wrist rolls so that this arm's plane passes `plane_offset` beside the paddle, on the side away from the
other paddle (`_plane_offset`, with hysteresis so two arms keep parting sides; the arm mounted later
follows the other's side); the paddle rises to keep its lowest corner at the working height (`_posture`).
Holding does the same with the paddle fixed. A move (a GoTo, or a push's approach) that would make the
planes change sides while the arms are in each other's way lifts over the other arm (`_lift_over`).

Separation guard: every new joint reference, of a task or of a resting arm, is first checked against the other
arms (`controllers.separation`: both arms' collision geoms as capsules, the other where it stands and at its
own joint reference, read from its servo commands). A reference that would bring the arms nearer than
`separation`, and nearer than the present one, is not sent: the arm waits where it is (a step away is always
taken). Waiting resolves two arms moving at once and keeps resting arms from rolling into each other, but
not a move whose path goes through a resting arm. So a task that waits longer than its patience
(`_patience`: the arm not pushing, then the arm mounted later, waits least) plans a detour
(`controllers.detour`: a collision-free joint path by RRT-connect, every configuration checked with the
same capsules, against the other arm where it stands and at its reference, the objects and the table) to
the end of its free move, in another posture there if the side rule's is blocked; a pushing leg, whose
paddle must keep to the push's line, changes its arm's posture by such a detour and pushes on. With no
detour found (the other arm rests where this one must go) the task fails as blocked by the other arm.

A task also fails when the end-effector lags `blocked_error` behind its reference for `blocked_time` (the
arm is blocked: by the other arm, a wall, an object it cannot move; the reason names the geom touched), or
does not arrive within `settle_timeout` of the reference reaching a leg's end. A failed arm then moves its
joint references back, at `max_joint_speed`, to where the task started (the way it came), and holds there:
it does not stay pressed against whatever stopped it.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from controllers.base import Controller
from controllers.detour import DetourPlanner, DetourSettings, chain_reach
from controllers.ik import ArmChain, DifferentialIK, tool_down_frame
from controllers.separation import SeparationGuard, segment_distances
from controllers.tasks import GoTo, Hold, Push, Task

ARM_JOINTS = ("shoulder_pan", "shoulder_lift", "elbow", "wrist_pitch", "wrist_roll", "tool_rotate")
"""Joint names of the arm, base to tool; each drives a position actuator of the same name."""
PUSHER = "pusher"
"""Name of the end-effector body and of its site."""
BASE = "base"
"""Name of the arm's fixed root body; its origin lies on the surface the arm works on."""
DETOUR_SAMPLE = 0.01
"""Spacing of the points along a pushing leg at which a new posture for it is checked, m
(`ArmController._repose_push`)."""
LIFT_REACH = 0.95
"""Share of the stretched shoulder-to-wrist reach a lift-over may use (the rest keeps the IK well-posed)."""


@dataclass(frozen=True)
class ArmGains:
    """Gains and limits of the arm controller (`controllers/gains.toml`, table `arm`).

    Attributes:
        max_speed: End-effector speed of free moves, m/s.
        push_speed: End-effector speed while pushing and retracting, m/s.
        max_accel: End-effector acceleration of the reference point, m/s^2.
        max_joint_speed: Largest change of any joint reference per second, rad/s.
        max_rotation_rate: Largest change of the paddle's orientation per second, rad/s.
        damping: Damped-least-squares damping lambda, m.
        rotation_weight: Weight of a radian of orientation error against a metre of position error, m/rad.
        limit_margin: Distance the joint references keep from every joint limit, rad.
        ik_iterations: IK steps per control update.
        work_height: Height of the paddle's centre above the base's origin (the table) at work, m.
        hover_height: Extra height of the route over an object, m.
        clearance: Gap between paddle and object at the pre-push point, m.
        route_margin: Extra room around an object when checking whether the way to it is clear, m.
        retract: Distance the paddle backs off along the push axis after a push without a release point, m.
        position_tolerance: Distance from a leg's end at which the end-effector has arrived, m.
        settle_speed: End-effector speed below which it counts as still, m/s.
        settle_timeout: Time the end-effector may take to arrive once the reference is at a leg's end, s.
        blocked_error: Lag of the end-effector behind its moving reference that counts as blocked, m.
        blocked_time: Time the lag must last before the task fails as blocked, s.
        target_tolerance: Distance of the object's origin from the target that counts as delivered, m.
        rest_speed: Object speed below which it counts as at rest, m/s.
        rest_timeout: Longest wait for the object to come to rest after a push, s.
        lost_lateral: Sideways offset of the object from the paddle's line that counts as lost, m.
        max_reapproaches: Re-approaches allowed after a lost object or a short push.
        goto_timeout: Default time budget of a GoTo, simulated s.
        push_timeout: Default time budget of a Push, simulated s.
        plane_offset: Sideways distance of the arm's vertical plane from its paddle while the other paddle
            is in the way, m (0: never).
        plane_side_switch: Sideways distance of the other paddle from this arm's reach line beyond which
            the plane changes side (hysteresis: between -switch and +switch it keeps its side), m.
        plane_offset_gate: Distance beyond this paddle (along the reach line) over which the offset fades
            out once the other paddle is farther from this arm's base than this paddle, m.
        plane_offset_reach: Distance between the two arms' base-to-paddle segments, seen from above, beyond
            which there is no offset (full offset within half of it), m.
        lift_height: Least rise of the paddle above the working height on a move that lifts over the other
            arm (`ArmController._lift_over`), m (0: never lift).
        max_lift: Greatest such rise, m.
        lift_footprint: Horizontal distance from the paddle's path within which the other arm's links must be
            passed over (the rolled wrist stands `plane_offset` aside), m.
        lift_clearance: Gap kept between the paddle's bottom and the other arm's links passed over, m.
        separation: Least distance between this arm's collision geoms and another arm's (each as the
            capsule holding it, `controllers.separation`) that a new joint reference may bring them to;
            a reference nearer than that, and nearer than the present one, is not sent and the arm waits
            (`ArmController._guarded`), m (0: no guard).
        give_way_time: How long the lowest-ranked arm held by the guard waits before it plans a detour
            around the other arm, or, with none found, fails; the others wait 2, 3 or 4 times as long
            (`ArmController._patience`), s.
        detour_clearance: Distance from the other arm and the obstacles that a detour keeps where its ends
            allow (`controllers.detour`), m (0: no detours).
        detour_speed: Speed of a detour along its joint path, in the detour metric (a bound on the speed of
            every point of the arm), m/s.
        max_detours: Detours a task may plan; once they are spent (or none is found) it fails.
    """

    max_speed: float
    push_speed: float
    max_accel: float
    max_joint_speed: float
    max_rotation_rate: float
    damping: float
    rotation_weight: float
    limit_margin: float
    ik_iterations: int
    work_height: float
    hover_height: float
    clearance: float
    route_margin: float
    retract: float
    position_tolerance: float
    settle_speed: float
    settle_timeout: float
    blocked_error: float
    blocked_time: float
    target_tolerance: float
    rest_speed: float
    rest_timeout: float
    lost_lateral: float
    max_reapproaches: int
    goto_timeout: float
    push_timeout: float
    plane_offset: float
    plane_side_switch: float
    plane_offset_gate: float
    plane_offset_reach: float
    lift_height: float
    max_lift: float
    lift_footprint: float
    lift_clearance: float
    separation: float
    give_way_time: float
    detour_clearance: float
    detour_speed: float
    max_detours: int

    def __post_init__(self) -> None:
        for name in ("max_speed", "push_speed", "max_accel", "max_joint_speed", "max_rotation_rate",
                     "damping", "position_tolerance", "goto_timeout", "push_timeout", "give_way_time",
                     "detour_speed"):
            if not getattr(self, name) > 0:
                raise ValueError(f"arm gain {name}={getattr(self, name)!r} must be positive")
        for name in ("plane_offset", "plane_side_switch", "lift_height", "separation", "detour_clearance",
                     "max_detours"):
            if getattr(self, name) < 0:
                raise ValueError(f"arm gain {name}={getattr(self, name)!r} must be non-negative")
        for name in ("plane_offset_gate", "plane_offset_reach"):
            if not getattr(self, name) > 0:
                raise ValueError(f"arm gain {name}={getattr(self, name)!r} must be positive")
        if self.ik_iterations < 1:
            raise ValueError(f"arm gain ik_iterations={self.ik_iterations!r} must be at least 1")


def segment_distance(a0: np.ndarray, a1: np.ndarray, b0: np.ndarray, b1: np.ndarray) -> np.ndarray:
    """Distance between the plane segment ``a0``-``a1`` ((2,) each) and each segment ``b0[k]``-``b1[k]``
    ((k, 2) each): 0 where they cross (`controllers.separation.segment_distances` in the plane z = 0).

    Returns:
        (k,) distances.
    """
    def lift(p: np.ndarray) -> np.ndarray:                      # (k, 2) -> (k, 3) at z = 0
        p = np.broadcast_to(p, b0.shape)
        return np.concatenate([p, np.zeros((p.shape[0], 1))], axis=1)

    return segment_distances(lift(a0), lift(a1), lift(b0), lift(b1))


@dataclass(frozen=True)
class Leg:
    """One straight move of the paddle: to ``end`` (world, (3,)), face normal ``face`` (2,), at ``speed``."""

    end: np.ndarray
    face: np.ndarray
    speed: float
    pushing: bool = False


@dataclass
class _Detour:
    """A detour under way (`ArmController._follow_detour`): the joint path ((n,) each), the metric distance
    of each of its points from the start (len(path),), the index of the leg it ends, the planner's floor of
    distance from the other arm (m), where along that leg it ends (m; None: at the leg's end), and the
    reference's progress ``s`` (m) and speed ``v`` (m/s)."""

    path: list[np.ndarray]
    at: np.ndarray
    last: int
    floor: float
    resume: float | None = None
    s: float = 0.0
    v: float = 0.0


@dataclass(frozen=True)
class PushGeometry:
    """Where a push starts and ends, in the world frame (metres), for the paddle's centre.

    Attributes:
        axis: Push direction, (2,).
        half_along: Object's collision half extent along the axis from its origin, m.
        half_across: Object's collision half extent across the axis, m.
        prepush: Paddle centre before the push, (2,).
        end: Paddle centre when the object's origin is at the target, (2,).
    """

    axis: np.ndarray
    half_along: float
    half_across: float
    prepush: np.ndarray
    end: np.ndarray


class ArmController(Controller):
    """Carries out Hold, GoTo and Push with a 6-DoF arm's paddle end-effector (see the module docstring).

    Attributes:
        gains: The `ArmGains`.
        waypoint_errors: Distance (m) of the end-effector from each leg's end when the reference reached
            it, since construction; the benchmark reads it.
        waypoint_task_done: Aligned with `waypoint_errors`: whether the waypoint's task ended done (False
            while it runs and when it failed: a blocked arm's lag is in `waypoint_errors` too).
        standoff_failures: Tasks, since construction, that waited `ArmController._patience` for the other
            arm and failed with no detour found.
        detours: Detours planned and taken since construction (`ArmController._plan_detour`).
        detour_misses: Detours asked for and not found (goal blocked, budget spent) since construction.
    """

    supported_tasks = (Hold, GoTo, Push)

    def __init__(self, robot_prefix: str, gains: ArmGains) -> None:
        self.gains = gains
        self.waypoint_errors: list[float] = []
        self.waypoint_task_done: list[bool] = []
        self.standoff_failures = 0
        self.detours = 0
        self.detour_misses = 0
        self._q_ref: np.ndarray | None = None
        self._ik: DifferentialIK | None = None
        super().__init__(robot_prefix, ARM_JOINTS, gains.push_timeout)

    # ------------------------------------------------------------------------------------------ binding
    def _bind(self, model: mujoco.MjModel) -> None:
        p = self.robot_prefix
        chain = ArmChain.bind(model, [p + j for j in ARM_JOINTS], p + PUSHER)
        g = self.gains
        self._ik = DifferentialIK(model, chain, damping=g.damping, rotation_weight=g.rotation_weight,
                                  limit_margin=g.limit_margin)
        self._chain = chain
        self._base_id = model.body(p + BASE).id
        pusher = model.body(p + PUSHER).id
        paddles = [i for i in range(model.ngeom) if model.geom_bodyid[i] == pusher
                   and (model.geom_contype[i] or model.geom_conaffinity[i])
                   and model.geom_type[i] == mujoco.mjtGeom.mjGEOM_BOX]
        if not paddles:
            raise ValueError(f"arm {p!r}: body {p + PUSHER!r} has no colliding box (the paddle)")
        self._paddle_half = model.geom_size[paddles[0]].copy()   # (thickness, width, height) / 2
        self._others = [i for i in range(model.nsite) if i != chain.site_id
                        and model.site(i).name.rsplit("/", 1)[-1] == PUSHER]
        scratch = mujoco.MjData(model)
        mujoco.mj_kinematics(model, scratch)
        roll = model.joint(p + ARM_JOINTS[4]).id
        self._wrist_drop = float(np.linalg.norm(scratch.site_xpos[chain.site_id] - scratch.xanchor[roll]))
        # Reach of the wrist-pitch axis from the shoulder-lift axis, and where it stands from the paddle
        # (back toward the base, up) with the tool down: the bake pose (qpos0) has the tool down.
        axes = [scratch.xanchor[model.joint(p + j).id] for j in ARM_JOINTS[1:4]]
        self._shoulder_joint = model.joint(p + ARM_JOINTS[1]).id
        self._wrist_reach = float(np.linalg.norm(axes[1] - axes[0]) + np.linalg.norm(axes[2] - axes[1]))
        wrist = axes[2] - scratch.site_xpos[chain.site_id]
        self._wrist_back, self._wrist_up = float(np.linalg.norm(wrist[:2])), float(wrist[2])
        self._other_bases = model.body_rootid[model.site_bodyid[self._others]]
        self._sides = np.ones(len(self._others))   # +1: the plane passes right of the paddle, -1: left
        prefixes = [model.site(i).name[:-len(PUSHER)] for i in self._others]
        self._other_rolls = np.array([model.joint(q + ARM_JOINTS[4]).id for q in prefixes], dtype=int)
        self._follows = self._other_bases < self._base_id   # the arm mounted first leads the side choice
        roots = model.body_rootid[model.geom_bodyid]
        self._other_geoms = np.flatnonzero(np.isin(roots, self._other_bases)
                                           & ((model.geom_contype != 0) | (model.geom_conaffinity != 0)))
        self._guard = SeparationGuard(model, self._base_id, chain.qpos_ids, self._other_bases) \
            if self._others and g.separation > 0.0 else None
        self._planner = None
        if self._guard is not None and g.detour_clearance > 0.0:
            weights = chain_reach(model, np.array([model.joint(p + j).id for j in ARM_JOINTS]), chain.site_id,
                                  float(np.linalg.norm(self._paddle_half)))
            self._planner = DetourPlanner(self._guard, self._ik.lower, self._ik.upper, weights,
                                          DetourSettings(clearance=g.detour_clearance))
        self._q_ref = None

    def _default_timeout(self, task: Task) -> float:
        return self.gains.goto_timeout if isinstance(task, GoTo) else self.gains.push_timeout

    # ------------------------------------------------------------------------------------------ helpers
    def _q(self, data: mujoco.MjData) -> np.ndarray:
        return data.qpos[self._chain.qpos_ids].copy()

    def _site(self, data: mujoco.MjData) -> tuple[np.ndarray, np.ndarray]:
        s = self._chain.site_id
        return data.site_xpos[s].copy(), data.site_xmat[s].reshape(3, 3).copy()

    def _work_z(self, data: mujoco.MjData) -> float:
        return float(data.xpos[self._base_id, 2] + self.gains.work_height)

    def _current_face(self, data: mujoco.MjData) -> np.ndarray:
        x = self._site(data)[1][:2, 0]
        n = np.linalg.norm(x)
        return x / n if n > 1e-6 else np.array([1.0, 0.0])

    def _face_toward(self, data: mujoco.MjData, axis: np.ndarray, at: np.ndarray) -> np.ndarray:
        """The push axis or its opposite (the paddle is symmetric): the one of the smaller turn, unless the
        arm cannot hold that face at ``at`` (2,), the pre-push point, within its joint limits (the IK from
        the present joint reference does not converge: e.g. `tool_rotate` would pass its limit turning that
        way); then the other, if it can."""
        near = axis if float(axis @ self._current_face(data)) >= 0.0 else -axis
        q0 = self._q(data) if self._q_ref is None else self._q_ref
        target = np.array([*at, self._work_z(data)])
        for face in (near, -near):
            if self._ik.solve(q0, target, tool_down_frame(face))[1]:
                return face
        return near

    # ------------------------------------------------------------------------------------------ tasks
    def reset(self) -> None:
        super().reset()
        self._retreat: np.ndarray | None = None
        self._hold: tuple[np.ndarray, np.ndarray] | None = None
        self._task_waypoints = 0
        self._wait_since: float | None = None
        self._detour: _Detour | None = None
        self._detour_offset: float | None = None

    def _finish(self) -> None:
        super()._finish()
        self._hold = None
        n = len(self.waypoint_task_done)
        self.waypoint_task_done[n - self._task_waypoints:] = [True] * self._task_waypoints

    def _fail(self, reason: str) -> None:
        super()._fail(reason)
        self._retreat = getattr(self, "_q_start", None)

    def _start(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        self._q_ref = self._q(data)
        self._wait_since = None
        self._detour = None
        self._detour_offset = None
        self._detours_left = self.gains.max_detours
        self._q_start = self._q_ref.copy()
        self._lag_since: float | None = None
        self._last_time = float(data.time)
        self._last_pos = self._site(data)[0]
        self._reapproaches = 0
        self._verify_since: float | None = None
        if isinstance(self._task, GoTo):
            end = np.array([self._task.x, self._task.y, self._work_z(data)])
            face, here = self._current_face(data), self._site(data)[0]
            legs = [Leg(end, face, self.gains.max_speed)]
            rise = self._lift(data, here[:2], end[:2]) if self._lift_over(data, here[:2], end[:2]) else 0.0
            if rise:
                up = np.array([0.0, 0.0, rise])
                legs = [Leg(here + up, face, self.gains.max_speed), Leg(end + up, face, self.gains.max_speed),
                        *legs]
            self._set_legs(data, legs)
        else:
            self._object_id = model.body(self._task.body).id
            self._plan_push(model, data)

    def _set_legs(self, data: mujoco.MjData, legs: list[Leg]) -> None:
        self._legs = legs
        self._leg = 0
        self._begin_leg(data)

    def _begin_leg(self, data: mujoco.MjData) -> None:
        self._leg_start = self._site(data)[0]
        self._s = 0.0
        self._v = 0.0
        self._arrive_since: float | None = None

    def push_geometry(self, model: mujoco.MjModel, data: mujoco.MjData, task: Push) -> PushGeometry:
        """Pre-push and end points of the paddle for a push task, from the object's collision geoms now."""
        axis = np.asarray(task.axis, dtype=float)
        across = np.array([-axis[1], axis[0]])
        body = model.body(task.body).id
        origin = data.xpos[body, :2]
        along_max, across_max = 0.0, 0.0
        for g in np.flatnonzero((model.body_rootid[model.geom_bodyid] == body)
                                & ((model.geom_contype != 0) | (model.geom_conaffinity != 0))):
            rot = data.geom_xmat[g].reshape(3, 3)[:2]                       # (2, 3): world xy of geom axes
            half = model.geom_size[g] if model.geom_type[g] == mujoco.mjtGeom.mjGEOM_BOX else \
                np.full(3, model.geom_rbound[g])
            centre = data.geom_xpos[g, :2] - origin
            along_max = max(along_max, float(centre @ axis + np.abs(axis @ rot) @ half))
            across_max = max(across_max, float(abs(centre @ across) + np.abs(across @ rot) @ half))
        back = along_max + self._paddle_half[0]
        prepush = origin - axis * (back + self.gains.clearance)
        end = np.array([task.target_x, task.target_y]) - axis * back
        return PushGeometry(axis, along_max, across_max, prepush, end)

    def _plan_push(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        g = self.gains
        geo = self.push_geometry(model, data, self._task)
        self._geo = geo
        face = self._face_toward(data, geo.axis, geo.prepush)
        z = self._work_z(data)
        here = self._site(data)[0]
        legs = []
        lift = 0.0
        if self._lift_over(data, here[:2], geo.prepush):
            lift = self._lift(data, here[:2], geo.prepush)
        if not lift and not self._way_clear(data, here[:2], geo):
            lift = g.hover_height
        if lift:
            legs += [Leg(np.array([*here[:2], z + lift]), face, g.max_speed),
                     Leg(np.array([*geo.prepush, z + lift]), face, g.max_speed)]
        task = self._task
        back = geo.end - geo.axis * g.retract if task.release is None else np.asarray(task.release, float)
        legs += [Leg(np.array([*geo.prepush, z]), face, g.max_speed),
                 Leg(np.array([*geo.end, z]), face, g.push_speed, pushing=True),
                 Leg(np.array([*back, z]), face, g.push_speed)]
        self._set_legs(data, legs)
        self._verify_since = None

    def _way_clear(self, data: mujoco.MjData, start: np.ndarray, geo: PushGeometry) -> bool:
        """Whether the paddle can slide from ``start`` to the pre-push point at table height past the object.

        Samples the segment every 5 mm against the object's box in the push frame, inflated by the paddle's
        half width (its largest horizontal reach) and `route_margin`.
        """
        origin = data.xpos[self._object_id, :2]
        axis, across = geo.axis, np.array([-geo.axis[1], geo.axis[0]])
        reach = float(np.hypot(self._paddle_half[0], self._paddle_half[1])) + self.gains.route_margin
        n = max(2, int(np.linalg.norm(geo.prepush - start) / 0.005) + 1)
        points = start + np.linspace(0.0, 1.0, n)[:, None] * (geo.prepush - start) - origin   # (n, 2)
        inside = (np.abs(points @ axis) < geo.half_along + reach) & (np.abs(points @ across) < geo.half_across
                                                                       + reach)
        return not bool(inside.any())

    # ------------------------------------------------------------------------------------------ control law
    def _rest_command(self, model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
        if self._q_ref is None:
            self._q_ref = self._q(data)
        if self._retreat is not None:  # after a failure: back to the task's start pose, the way it came
            dt = max(0.0, float(data.time) - self._last_time)
            self._last_time = float(data.time)
            step = self.gains.max_joint_speed * dt
            self._guarded(data, self._q_ref + np.clip(self._retreat - self._q_ref, -step, step))
            return self._q_ref.copy()
        dt = max(0.0, float(data.time) - self._last_time) if hasattr(self, "_last_time") else 0.0
        self._last_time = float(data.time)
        if self._hold is None:  # hold the paddle where the joint reference puts it, whatever the other does
            pos, rot = self._ik.forward(self._q_ref)
            face = rot[:2, 0] / max(float(np.linalg.norm(rot[:2, 0])), 1e-9)
            self._hold = (pos - [0.0, 0.0, self._tilt_rise(rot)], face)
        point, face = self._hold
        rot, rise = self._posture(data, point[:2], face)
        self._guarded(data, self._ik_toward(point + [0.0, 0.0, rise], rot, dt))
        return self._q_ref.copy()

    def _command(self, model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
        dt = max(0.0, float(data.time) - self._last_time)
        self._last_time = float(data.time)
        pos = self._site(data)[0]
        speed = float(np.linalg.norm(pos - self._last_pos)) / dt if dt > 0 else 0.0
        self._last_pos = pos
        if self._leg < len(self._legs):
            self._track(data, dt, pos, speed)
        elif isinstance(self._task, GoTo):
            self._finish()
        else:
            self._verify(model, data)
        return self._q_ref.copy()

    def _track(self, data: mujoco.MjData, dt: float, pos: np.ndarray, speed: float) -> None:
        """Advances the reference along the current leg (or the detour, `_follow_detour`), steps the IK and
        moves to the next leg on arrival."""
        if self._detour is not None:
            self._follow_detour(data, dt)
            return
        g, leg = self.gains, self._legs[self._leg]
        path = leg.end - self._leg_start
        length = float(np.linalg.norm(path))
        remaining = length - self._s
        s_before = self._s
        # Trapezoidal profile: v <= speed, v <= v_prev + a dt, v <= sqrt(2 a d_remaining).
        self._v = min(leg.speed, self._v + g.max_accel * dt,
                      float(np.sqrt(2.0 * g.max_accel * max(remaining, 0.0))))
        self._s = min(length, self._s + self._v * dt)
        ref = leg.end if length < 1e-9 else self._leg_start + path * (self._s / length)
        rot, rise = self._posture(data, ref[:2], leg.face)
        lift = np.array([0.0, 0.0, rise])
        ref = ref + lift
        if not self._guarded(data, self._ik_toward(ref, rot, dt)):   # the reference waits where it was
            self._s, self._v = s_before, 0.0
            self._wait(data)
            return
        if self._blocked(data, ref, pos):
            return
        if leg.pushing and self._lost(data):
            self._reapproach(data, "the object slipped off the paddle")
            return
        if self._s < length:
            return
        error = float(np.linalg.norm(pos - leg.end - lift))
        if self._arrive_since is None:  # the reference has just reached the leg's end
            self._arrive_since = float(data.time)
            self.waypoint_errors.append(error)
            self.waypoint_task_done.append(False)
            self._task_waypoints += 1
        if error < g.position_tolerance and speed < g.settle_speed:
            self._leg += 1
            if self._leg < len(self._legs):
                self._begin_leg(data)
        elif data.time - self._arrive_since > g.settle_timeout:
            where = np.round(leg.end, 3).tolist()
            ik_miss = float(np.linalg.norm(self._ik.forward(self._q_ref)[0] - leg.end))
            self._fail(f"end-effector stopped {error:.3f} m from its waypoint {where}, its joint reference "
                       f"{ik_miss:.3f} m{self._contact_note(self._model, data)}")

    def _blocked(self, data: mujoco.MjData, ref: np.ndarray, pos: np.ndarray) -> bool:
        """Fails the task when the end-effector lags `blocked_error` behind ``ref`` for `blocked_time`."""
        model = self._model
        g = self.gains
        lag = float(np.linalg.norm(ref - pos))
        if lag < g.blocked_error:
            self._lag_since = None
            return False
        if self._lag_since is None:
            self._lag_since = float(data.time)
        if data.time - self._lag_since < g.blocked_time:
            return False
        self._fail(f"blocked: end-effector {lag:.3f} m behind its reference{self._contact_note(model, data)}")
        return True

    def _contact_note(self, model: mujoco.MjModel, data: mujoco.MjData) -> str:
        """``" (touching <geom>)"`` for a geom outside this arm that one of its links touches, else ""."""
        root = self._base_id
        for c in data.contact[:data.ncon]:
            mine = [model.body_rootid[model.geom_bodyid[g]] == root for g in (c.geom1, c.geom2)]
            if mine[0] != mine[1]:
                other = c.geom2 if mine[0] else c.geom1
                return f" (touching {model.geom(other).name})"
        return ""

    def _passing(self, data: mujoco.MjData, xy: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """How this arm with its paddle at ``xy`` (2,) stands to each other arm: ``(gate, lat, u)``.

        ``gate`` (k,): how much the other paddle is in the way, ``clip(ahead / plane_offset_gate + 1, 0, 1)
        * clip(2 - 2 D / plane_offset_reach, 0, 1)``, where ``ahead`` is how far this paddle lies beyond the
        other along this arm's reach line (``s_self - s_other``), averaged with the same from the other arm's
        view, and ``D`` the distance between the two arms' base-to-paddle segments in the table plane (full
        within half of `plane_offset_reach`, none beyond it: a rolled paddle pushes worse, see `_posture`).
        ``lat`` (k,): how far right of this arm's reach line the other's paddle lies, the mean of that
        distance and the other arm's view of this paddle (left for one is right for the other). Both arms
        compute the same ``gate`` and ``lat``, so they choose sides alike. ``u`` (2,): the reach direction.
        """
        xy = np.asarray(xy, dtype=float)
        base = data.xpos[self._base_id, :2]
        u = xy - base
        reach = float(np.linalg.norm(u))
        u = u / reach if reach > 1e-9 else np.array([1.0, 0.0])
        g = self.gains
        right = np.array([u[1], -u[0]])
        theirs_xy = data.site_xpos[self._others, :2]                                        # (k, 2)
        their_base = data.xpos[self._other_bases, :2]                                      # (k, 2)
        other = theirs_xy - base
        apart = segment_distance(base, xy, their_base, theirs_xy)
        their_u = theirs_xy - their_base
        their_reach = np.linalg.norm(their_u, axis=1)
        their_u /= np.maximum(their_reach, 1e-9)[:, None]
        ahead = 0.5 * (reach - other @ u + their_reach - np.einsum("kj,kj->k", xy - their_base, their_u))
        gate = (np.clip(ahead / g.plane_offset_gate + 1.0, 0.0, 1.0)
                * np.clip(2.0 - 2.0 * apart / g.plane_offset_reach, 0.0, 1.0))
        their_right = np.stack([their_u[:, 1], -their_u[:, 0]], axis=1)
        lat = 0.5 * (other @ right + np.einsum("kj,kj->k", xy - their_base, their_right))
        return gate, lat, u

    def _plane_offset(self, data: mujoco.MjData, xy: np.ndarray) -> tuple[float, np.ndarray]:
        """Sideways offset (m, + = right) of this arm's vertical plane from its paddle at ``xy`` (2,), and the
        reach direction ``u`` (2,) from the base.

        Two arms each in one vertical plane cannot pass when those planes coincide (each joins its paddle to
        its own side of the table), so an arm moves its plane aside while the other paddle is in the way
        (`_passing`): ``o = side * plane_offset * gate``. ``side`` is away from the other paddle,
        ``-sign(lat)``, but while the other paddle is in the way it changes only once ``|lat|`` exceeds
        `plane_side_switch`: the planes would have to cross to change sides, so they keep the side they have
        (in the same row, both arms facing each other keep right or both keep left, and their planes part
        by twice the offset). Both arms compute the same numbers, but each at its own reference point and
        moments, so the arm mounted later (larger base body id) follows: once the leader's wrist stands
        more than half `plane_side_switch` aside, the follower takes that side. A change of side while the
        arms are in each other's way is what a move lifts over (`_lift_over`).
        """
        g = self.gains
        if g.plane_offset == 0.0 or not self._others:
            base = data.xpos[self._base_id, :2]
            u = np.asarray(xy, dtype=float) - base
            return 0.0, u / max(float(np.linalg.norm(u)), 1e-9)
        gate, lat, u = self._passing(data, xy)
        away = np.where(lat > 0.0, -1.0, 1.0)
        switch = np.abs(lat) > g.plane_side_switch
        self._sides = np.where((gate == 0.0) | switch, away, self._sides)
        # The follower takes the side the leader's plane stands on now (seen in its wrist), so the two never
        # disagree for longer than the follower's roll takes, whatever each saw when.
        theirs = self._others_plane_offsets(data)
        self._sides = np.where(self._follows & (np.abs(theirs) > g.plane_side_switch / 2), np.sign(theirs),
                               self._sides)
        offset = g.plane_offset * gate * self._sides
        return float(offset[np.argmax(np.abs(offset))]), u

    def _clear_height(self, data: mujoco.MjData, start: np.ndarray, end: np.ndarray) -> float:
        """Height (world z, m) of the paddle's centre at which it passes over every other arm's collision geom
        within `lift_footprint` (seen from above) of the straight path ``start``-``end`` ((2,) each), its
        bottom `lift_clearance` above them. Each geom is taken as 25 points along its own z axis (a capsule's
        or cylinder's segment, a box's height) with its largest radius."""
        model, g = self._model, self.gains
        ids = self._other_geoms
        size = model.geom_size[ids]                                                         # (n, 3)
        half = np.where(model.geom_type[ids] == mujoco.mjtGeom.mjGEOM_BOX, size[:, 2], size[:, 1])
        radius = np.where(model.geom_type[ids] == mujoco.mjtGeom.mjGEOM_BOX, np.hypot(size[:, 0], size[:, 1]),
                          size[:, 0])
        axis = data.geom_xmat[ids].reshape(-1, 3, 3)[:, :, 2]                               # (n, 3)
        t = np.linspace(-1.0, 1.0, 25)
        points = data.geom_xpos[ids][:, None, :] + t[None, :, None] * (half[:, None] * axis)[:, None, :]
        d = end - start
        rel = points[..., :2] - start                                                       # (n, 25, 2)
        along = np.clip(rel @ d / max(float(d @ d), 1e-12), 0.0, 1.0)
        near = np.linalg.norm(rel - along[..., None] * d, axis=-1) < g.lift_footprint + radius[:, None]
        top = np.where(near, points[..., 2] + radius[:, None], -np.inf)
        return float(top.max(initial=-np.inf)) + g.lift_clearance + self._paddle_half[2]

    def _others_plane_offsets(self, data: mujoco.MjData) -> np.ndarray:
        """Sideways offset (m, + = right in its own frame) of each other arm's wrist-roll axis from its
        paddle: where its vertical plane stands now, (k,)."""
        paddle = data.site_xpos[self._others, :2]
        u = paddle - data.xpos[self._other_bases, :2]
        u /= np.maximum(np.linalg.norm(u, axis=1, keepdims=True), 1e-9)
        right = np.stack([u[:, 1], -u[:, 0]], axis=1)
        return np.einsum("kj,kj->k", data.xanchor[self._other_rolls, :2] - paddle, right)

    def _lift(self, data: mujoco.MjData, start: np.ndarray, end: np.ndarray) -> float:
        """Rise (m) above the working height of a lift-over from ``start`` to ``end``: clear of the other arm
        (`_clear_height`), at least `lift_height`; 0 (no lift: the move stays at table height) when that is
        above `max_lift` or above what the arm reaches there (`_reachable_rise`)."""
        g = self.gains
        rise = max(self._clear_height(data, start, end) - self._work_z(data), g.lift_height)
        return rise if rise <= min(g.max_lift, self._reachable_rise(data, start, end)) else 0.0

    def _reachable_rise(self, data: mujoco.MjData, start: np.ndarray, end: np.ndarray) -> float:
        """Highest rise (m) above the working height at both ``start`` and ``end`` ((2,) each) with the tool
        down and the wrist-pitch axis within `LIFT_REACH` of the arm's stretched reach from the shoulder:
        ``z <= z_shoulder - up + sqrt((LIFT_REACH L)^2 - (r - back)^2)`` for the paddle at distance ``r``."""
        shoulder = data.xanchor[self._shoulder_joint]
        r = np.linalg.norm(np.stack([start, end]) - shoulder[:2], axis=1) - self._wrist_back
        room = np.sqrt(np.maximum((LIFT_REACH * self._wrist_reach) ** 2 - r ** 2, 0.0))
        return float(np.min(shoulder[2] - self._wrist_up + room) - self._work_z(data))

    def _lift_over(self, data: mujoco.MjData, start: np.ndarray, end: np.ndarray) -> bool:
        """Whether a move of the paddle from ``start`` to ``end`` ((2,) each, table height) must lift over.

        The rule, the same for both arms: a move lifts when, with the other paddles where they are now, the
        arms are in each other's way (`_passing` gate above 0) at its start or its end, and at its end the
        side rule (`_plane_offset`) would put the planes on the other sides than they are now: at table
        height the two arms would cross. The arm that moves is the arm that lifts (the other holds, or makes
        its own move by the same rule); its paddle rises clear of the other arm (`_lift`), translates, and
        descends, so the planes change sides while one arm passes above the other's wrist.
        """
        g = self.gains
        if g.lift_height == 0.0 or g.plane_offset == 0.0 or not self._others:
            return False
        gate_start = self._passing(data, start)[0]
        gate_end, lat_end, _ = self._passing(data, end)
        away = np.where(lat_end > 0.0, -1.0, 1.0)
        flips = (np.abs(lat_end) > g.plane_side_switch) & (away != self._sides)
        return bool(np.any(flips & ((gate_start > 0.0) | (gate_end > 0.0))))

    def _posture(self, data: mujoco.MjData, xy: np.ndarray, face: np.ndarray,
                 offset: float | None = None) -> tuple[np.ndarray, float]:
        """Paddle rotation (3, 3) at ``xy`` (2,) and the rise (m) that keeps its lowest corner at work height.

        The tool is rolled by ``phi = asin(o / d)`` about the reach direction (``o`` from `_plane_offset`,
        or ``offset``, or the offset a detour chose for the rest of the task, ``d`` the wrist-roll axis to
        paddle distance), so the wrist and every link above it stand ``o`` to the side of the paddle; the
        face normal stays ``face`` up to that roll.
        """
        offset_now, u = self._plane_offset(data, xy)
        if offset is None:
            offset = offset_now if self._detour_offset is None else self._detour_offset
        rot = tool_down_frame(face)
        if offset != 0.0:
            phi = float(np.arcsin(np.clip(offset / self._wrist_drop, -0.6, 0.6)))
            quat, turn = np.zeros(4), np.zeros(9)
            mujoco.mju_axisAngle2Quat(quat, np.array([u[0], u[1], 0.0]), phi)
            mujoco.mju_quat2Mat(turn, quat)
            rot = turn.reshape(3, 3) @ rot
        return rot, self._tilt_rise(rot)

    def _tilt_rise(self, rot: np.ndarray) -> float:
        """Rise (m) of the paddle's centre that keeps its lowest corner where it is untilted: the depth of a
        box of half extents ``h`` (3,) below its centre is ``sum_i |rot[2, i]| h_i``."""
        return float(np.abs(rot[2]) @ self._paddle_half - self._paddle_half[2])

    def _ik_toward(self, ref: np.ndarray, rot: np.ndarray, dt: float) -> np.ndarray:
        """The next joint reference (6,) toward paddle position ``ref`` (3,) and rotation ``rot`` (3, 3): IK
        steps from the present reference, each joint's change limited to `max_joint_speed` times ``dt``."""
        g = self.gains
        q = self._q_ref
        max_rot = max(g.max_rotation_rate * dt, 1e-3)
        for _ in range(g.ik_iterations):
            q, _ = self._ik.step(q, ref, rot, max_rotation_step=max_rot)
        step = np.clip(q - self._q_ref, -g.max_joint_speed * max(dt, 1e-3), g.max_joint_speed * max(dt, 1e-3))
        return self._q_ref + step

    def _guarded(self, data: mujoco.MjData, q: np.ndarray) -> bool:
        """Makes ``q`` (6,) the joint reference unless it would bring this arm nearer to another arm than
        `separation` and nearer than the present reference does (`controllers.separation`: both arms'
        collision geoms as capsules, the other arm where it stands and at its own reference). A refused
        step leaves the reference where it is and starts (or continues) the wait; a step away from the other
        arm is always taken. On a detour the limit is the detour's own floor where that is lower (its start
        may already stand nearer). Returns whether ``q`` was taken."""
        if self._guard is not None and not np.array_equal(q, self._q_ref):
            near = self._guard.distance(data, q)
            limit = self.gains.separation if self._detour is None else min(self.gains.separation,
                                                                            self._detour.floor)
            if near < limit and near < self._guard.distance(data, self._q_ref):
                if self._wait_since is None:
                    self._wait_since = float(data.time)
                return False
        self._q_ref = q
        self._wait_since = None
        return True

    def _patience(self) -> float:
        """How long (s) this arm waits for the other before it plans a detour: ``give_way_time *
        (1 + 2 pushing + leading)``, where ``pushing`` says its task is a Push and ``leading`` that it is the
        arm mounted first. So of two arms waiting for each other the one not pushing goes first, and of two
        alike the arm mounted later, while the other still waits."""
        leading = not bool(np.any(self._follows))
        return self.gains.give_way_time * (1 + 2 * isinstance(self._task, Push) + leading)

    def _wait(self, data: mujoco.MjData) -> None:
        """Once the guard has held this arm (`_guarded`) for longer than `_patience` (the standoff is one the
        two arms cannot resolve by waiting: the other arm rests in the way, or waits too), the arm plans a
        detour around the other arm (`_plan_detour`); with none found, or `max_detours` spent, the task fails
        (and backs to where it started, guarded too), counted in `standoff_failures`."""
        if float(data.time) - self._wait_since <= self._patience():
            return
        self._wait_since = None
        if self._detours_left > 0 and self._plan_detour(data):
            return
        self.standoff_failures += 1
        self._fail(f"blocked by the other arm, no detour found{self._contact_note(self._model, data)}")

    def _plan_detour(self, data: mujoco.MjData) -> bool:
        """Plans a joint-space detour (`controllers.detour`) from the present reference to the reference at
        the end of the last of the legs from this one on that do not push: the pose of that leg's end by IK
        (`_detour_goal`). A pushing leg must move its object along its line, so it changes only the arm's
        posture (`_repose_push`). Returns whether one was found; the arm then follows it
        (`_follow_detour`)."""
        if self._planner is None:
            return False
        if self._legs[self._leg].pushing:
            return self._repose_push(data)
        self._detours_left -= 1
        last = self._leg
        while last + 1 < len(self._legs) and not self._legs[last + 1].pushing:
            last += 1
        goal, offset = self._detour_goal(data, self._legs[last])
        if goal is None or not self._start_detour(data, goal, last, offset):
            self.detour_misses += 1
            return False
        return True

    def _start_detour(self, data: mujoco.MjData, goal: np.ndarray, last: int, offset: float | None,
                      resume: float | None = None) -> bool:
        """Plans a detour from the present reference to ``goal`` (6,) and, when one is found, starts it: it
        ends leg ``last`` (at the leg's end, or at distance ``resume`` along it), and the plane offset
        ``offset`` (None: the side rule's) holds for the rest of the task. Returns whether it was found."""
        rng = np.random.default_rng([self._base_id, self.detours + self.detour_misses])
        path = self._planner.plan(data, self._q_ref.copy(), goal, float(data.xpos[self._base_id, 2]), rng)
        if path is None:
            return False
        self.detours += 1
        self._detour_offset = offset
        lengths = self._planner.length(np.asarray(path[:-1]), np.asarray(path[1:]))
        self._detour = _Detour(path, np.concatenate([[0.0], np.cumsum(lengths)]), last,
                               self._planner.floor.arms, resume)
        return True

    def _repose_push(self, data: mujoco.MjData) -> bool:
        """A pushing leg's detour: the paddle must keep to the push's line, so only the arm's posture can
        change. Takes the plane offset (of ``-plane_offset, -plane_offset / 2, ..., plane_offset``, nearest
        the present one first) at which the rest of the leg, by IK every `DETOUR_SAMPLE` from the reference
        point to the leg's end, stays `detour_clearance` from the other arm (or at its present distance where
        that is less) and to whose pose at the reference point a detour is found (the new posture may stand
        on the other side of the other arm's links: the way there is planned like any detour); the arm
        follows it, keeps the offset for the rest of the task (`_posture`) and pushes on from where it
        stopped. Returns whether one was found."""
        g, leg = self.gains, self._legs[self._leg]
        self._detours_left -= 1
        path = leg.end - self._leg_start
        length = float(np.linalg.norm(path))
        points = self._leg_start + path * (np.linspace(self._s, length, max(2, int(np.ceil(
            (length - self._s) / DETOUR_SAMPLE)) + 1)) / max(length, 1e-9))[:, None]          # (k, 3)
        floor = min(g.detour_clearance, self._guard.distance(data, self._q_ref))
        present = self._plane_offset(data, points[0, :2])[0] if self._detour_offset is None \
            else self._detour_offset
        offsets = np.linspace(-g.plane_offset, g.plane_offset, 5)
        for offset in offsets[np.argsort(np.abs(offsets - present), kind="stable")]:
            q, clear, start_q = self._q_ref, True, None
            for point in points:
                rot, rise = self._posture(data, point[:2], leg.face, float(offset))
                q, converged = self._ik.solve(q, point + [0.0, 0.0, rise], rot)
                start_q = q if start_q is None else start_q
                if not converged or self._guard.distance(data, q) < floor:
                    clear = False
                    break
            if clear and self._start_detour(data, start_q, self._leg, float(offset), resume=self._s):
                return True
        self.detour_misses += 1
        return False

    def _detour_goal(self, data: mujoco.MjData, leg: Leg) -> tuple[np.ndarray | None, float | None]:
        """The joint reference (6,) at ``leg``'s end for a detour, and the plane offset (m) it keeps there.

        The side rule's posture (`_posture`) when it stands `detour_clearance` from the other arm; else the
        one of the plane offsets ``-plane_offset, -plane_offset / 2, ..., plane_offset`` that stands farthest
        from it (the side rule judges from the paddles alone; the links may still meet on its side). The
        chosen offset is kept for the rest of the task and the hold after it (None: the side rule's). Returns
        ``(None, None)`` when IK reaches the leg's end in no posture.
        """
        g = self.gains
        default = self._plane_offset(data, leg.end[:2])[0]
        best, best_gap, best_offset = None, -np.inf, None
        for k, offset in enumerate((default, *np.linspace(-g.plane_offset, g.plane_offset, 5))):
            rot, rise = self._posture(data, leg.end[:2], leg.face, offset)
            q, converged = self._ik.solve(self._q_ref, leg.end + [0.0, 0.0, rise], rot)
            if not converged:
                continue
            gap = self._guard.distance(data, q)
            if k == 0 and gap >= g.detour_clearance:
                return q, None
            if gap > best_gap:
                best, best_gap, best_offset = q, gap, float(offset)
        return best, best_offset

    def _follow_detour(self, data: mujoco.MjData, dt: float) -> None:
        """Moves the joint reference along the detour's path at `detour_speed` (trapezoidal profile, in the
        detour metric; no joint faster than `max_joint_speed`), each step through the guard: held longer
        than the patience, the arm plans again (`_wait`). At the path's end the detour's last leg resumes with
        its reference at the leg's end."""
        g, detour = self.gains, self._detour
        total = float(detour.at[-1])
        k = int(np.clip(np.searchsorted(detour.at, detour.s, side="right") - 1, 0, len(detour.path) - 2))
        span = max(float(detour.at[k + 1] - detour.at[k]), 1e-12)
        rate = float(np.max(np.abs(detour.path[k + 1] - detour.path[k]))) / span    # rad per metre of path
        v = min(g.detour_speed, g.max_joint_speed / max(rate, 1e-9), detour.v + g.max_accel * dt,
                float(np.sqrt(2.0 * g.max_accel * max(total - detour.s, 0.0))))
        s = min(total, detour.s + v * dt, float(detour.at[k + 1]))       # one segment per update at most
        q = detour.path[k] + (detour.path[k + 1] - detour.path[k]) * ((s - detour.at[k]) / span)
        if not self._guarded(data, q):
            detour.v = 0.0
            self._wait(data)          # may replace the detour, or fail the task
            return
        detour.s, detour.v = s, v
        if s < total:
            return
        self._detour = None
        self._v = 0.0
        if detour.resume is not None:           # back on the same leg, where it left it
            self._s = detour.resume
            return
        self._leg = detour.last
        self._begin_leg(data)
        self._s = float(np.linalg.norm(self._legs[self._leg].end - self._leg_start))

    def _lost(self, data: mujoco.MjData) -> bool:
        """Whether the object has moved sideways off the paddle's line while pushing."""
        geo = self._geo
        across = np.array([-geo.axis[1], geo.axis[0]])
        offset = (data.xpos[self._object_id, :2] - self._site(data)[0][:2]) @ across
        return abs(float(offset)) > self.gains.lost_lateral

    def _reapproach(self, data: mujoco.MjData, why: str) -> None:
        if self._reapproaches >= self.gains.max_reapproaches:
            self._fail(f"{why} after {self._reapproaches} re-approach(es)")
            return
        self._reapproaches += 1
        self._q_ref = self._q(data)
        self._plan_push(self._model, data)

    def _verify(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        """After the retract: wait for the object to rest, then accept it or approach again."""
        g = self.gains
        if self._verify_since is None:
            self._verify_since = float(data.time)
        vel = np.zeros(6)
        mujoco.mj_objectVelocity(model, data, mujoco.mjtObj.mjOBJ_XBODY, self._object_id, vel, 0)
        resting = float(np.linalg.norm(vel[3:5])) < g.rest_speed
        if not resting and data.time - self._verify_since < g.rest_timeout:
            return
        task = self._task
        miss = float(np.hypot(*(data.xpos[self._object_id, :2] - (task.target_x, task.target_y))))
        if miss <= g.target_tolerance:
            self._finish()
        else:
            self._reapproach(data, f"the object ended {miss:.3f} m from the target")
