"""Push primitive for a differential-drive robot: get behind a free body on the push line, push it home."""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass

import mujoco
import numpy as np

from controllers.diffdrive import DriveLeg, WaypointGains, WaypointTracker, planar_radius, wrap_angle
from controllers.tasks import GoTo, Hold, Push, Task


@dataclass(frozen=True)
class PushGains:
    """Gains and limits of the push primitive (`controllers/gains.toml`, table `push`).

    The approach legs use the waypoint gains; these add the pushing itself.

    Attributes:
        clearance: Gap left between the robot's sweep circle and the object at the pre-push pose, m.
        route_margin: Extra room around the object when routing the approach around it, m.
        via_tolerance: Arrival radius at the routing corners, m.
        prepush_position_tolerance: Arrival radius at the pre-push pose, m.
        prepush_heading_tolerance: Heading tolerance at the pre-push pose, rad.
        push_speed: Pushing speed, m/s.
        min_push_speed: Lowest pushing speed while still short of the target, m/s.
        k_slowdown: Pushing speed per metre still to go, 1/s.
        lookahead: Distance ahead of the object at which it is steered back onto the push line, m.
        max_correction: Largest heading offset from the push line used to steer the object back onto it, rad.
        k_centre: Share of the object's bearing off the robot's heading added to the steering.
        k_steer: Yaw rate per radian of heading error while pushing, 1/s.
        stop_distance: Remaining distance at which the robot stops pushing (the object coasts little), m.
        target_tolerance: Distance of the object's origin from the target that counts as delivered, m.
        lost_lateral: Sideways offset of the object's centre on the bumper that counts as lost, m.
        lost_gap: Gap between bumper and object beyond which contact counts as lost (after first contact), m.
        max_reapproaches: Re-approaches allowed after losing the object before the push fails.
        stall_time: Time without `min_progress` toward the target after which the push fails, s.
        min_progress: Progress toward the target that resets the stall timer, m.
        timeout: Default time budget of a Push task, simulated s.
    """

    clearance: float
    route_margin: float
    via_tolerance: float
    prepush_position_tolerance: float
    prepush_heading_tolerance: float
    push_speed: float
    min_push_speed: float
    k_slowdown: float
    lookahead: float
    max_correction: float
    k_centre: float
    k_steer: float
    stop_distance: float
    target_tolerance: float
    lost_lateral: float
    lost_gap: float
    max_reapproaches: int
    stall_time: float
    min_progress: float
    timeout: float


class _Phase(enum.Enum):
    APPROACH = "approach"
    PUSH = "push"
    SETTLE = "settle"
    RELEASE = "release"


def _support(data: mujoco.MjData, model: mujoco.MjModel, geoms: np.ndarray, direction: np.ndarray) -> float:
    """Support function of a set of geoms (their bounding boxes): max over their points of point . direction.

    Args:
        data: Current data (geom poses).
        model: The model (geom_aabb, local bounding boxes).
        geoms: Geom ids, shape (n,).
        direction: World direction, shape (3,).

    Returns:
        max_x (x . direction) over the geoms' oriented bounding boxes.
    """
    aabb = model.geom_aabb[geoms]  # (n, 6): centre (3), half sizes (3), geom frame
    rot = data.geom_xmat[geoms].reshape(-1, 3, 3)  # (n, 3, 3) geom -> world
    centres = data.geom_xpos[geoms] + np.einsum("nij,nj->ni", rot, aabb[:, :3])
    local = np.einsum("nji,j->ni", rot, direction)  # direction in each geom frame
    return float((centres @ direction + (np.abs(local) * aabb[:, 3:]).sum(1)).max())


def _segment_hits_box(a: np.ndarray, b: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> bool:
    """Whether the segment ab meets the axis-aligned box [lo, hi] (Liang-Barsky clipping, 2-D)."""
    t0, t1 = 0.0, 1.0
    d = b - a
    for k in range(2):
        if abs(d[k]) < 1e-12:
            if a[k] < lo[k] or a[k] > hi[k]:
                return False
            continue
        ta, tb = (lo[k] - a[k]) / d[k], (hi[k] - a[k]) / d[k]
        t0, t1 = max(t0, min(ta, tb)), min(t1, max(ta, tb))
        if t0 > t1:
            return False
    return True


def _box_distance(points: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """Distances from points, shape (n, 2), to the axis-aligned box [lo, hi]; shape (n,)."""
    outside = np.maximum(np.maximum(lo - points, points - hi), 0.0)
    return np.linalg.norm(outside, axis=-1)


@dataclass(frozen=True)
class _Room:
    """The push frame's geometry of one approach: the object's footprint box ``[lo, hi]``, the robot's
    half width and sweep radius, the routing margin and the pre-push point (all in the push frame)."""

    lo: np.ndarray
    hi: np.ndarray
    half_width: float
    sweep: float
    margin: float
    prepush: np.ndarray

    @property
    def drive_lo(self) -> np.ndarray:
        return self.lo - (self.half_width + self.margin)

    @property
    def drive_hi(self) -> np.ndarray:
        return self.hi + (self.half_width + self.margin)

    @property
    def turn(self) -> float:
        return self.sweep + self.margin

    def in_line(self, start: np.ndarray, heading_off: float, pg: PushGains) -> bool:
        """Whether a robot at ``start`` (push frame), ``heading_off`` rad off the push line, is already
        behind the object facing the push."""
        return (
            abs(start[1] - self.prepush[1]) <= 2 * pg.prepush_position_tolerance
            and self.prepush[0] - pg.prepush_position_tolerance <= start[0] <= self.lo[0]  # lo[0] = -back
            and abs(heading_off) <= 2 * pg.prepush_heading_tolerance
        )

    def near(self, start: np.ndarray) -> bool:
        """Whether turning at ``start`` could sweep the bumper into the object."""
        return bool(
            _box_distance(start[None], self.lo, self.hi)[0] < self.sweep
            or _box_distance(start[None], self.drive_lo, self.drive_hi)[0] == 0
        )

    def backed_off(self, start: np.ndarray) -> np.ndarray:
        """The first point straight out from the object's origin through ``start`` (1 cm steps) with room
        to turn."""
        radial = start / max(float(np.linalg.norm(start)), 1e-9)
        steps = start + np.arange(1, 80)[:, None] * 0.01 * radial
        clear = (_box_distance(steps, self.lo, self.hi) >= self.turn) & (
            _box_distance(steps, self.drive_lo, self.drive_hi) > 0)
        return steps[int(np.argmax(clear))] if clear.any() else steps[-1]

    def route_from(self, start: np.ndarray) -> list[np.ndarray] | None:
        """The fewest corners from ``start`` to the pre-push point whose legs keep off the object's box
        (straight, round the back corner, or round the front and back corners on ``start``'s side)."""
        lo, hi, turn = self.lo, self.hi, self.turn
        lateral = (hi[1] + turn) if start[1] >= 0.0 else (lo[1] - turn)
        back_corner = np.array([lo[0] - turn, lateral])
        front_corner = np.array([hi[0] + turn, lateral])
        for route in ([self.prepush], [back_corner, self.prepush], [front_corner, back_corner, self.prepush]):
            points = [start, *route]
            if not any(_segment_hits_box(a, b, self.drive_lo, self.drive_hi)
                       for a, b in zip(points[:-1], points[1:], strict=False)):
                return route
        return None


class PushPrimitive(WaypointTracker):
    """Pushes a free body to a target point along an axis with a differential-drive robot.

    Phases: APPROACH drives to the pre-push pose behind the object on the push line (facing the axis),
    routing around the object's corners when the straight path would touch it (and, when its first turn
    on the spot would sweep another body, after the tracker's straight leg to room for it); PUSH drives
    forward, steering the object back onto the line through the target and keeping it centred on the
    bumper; SETTLE stops and checks the object; RELEASE (when the task names a `release` point) backs
    straight off along the task's axis to that point, holding the heading, so the robot never turns next
    to the object it left. Losing the object sends the robot back to APPROACH (a limited number of times);
    no progress toward the target for `stall_time` (e.g. the object is against a wall) ends the task as
    failed.

    Also accepts `GoTo` and `Hold`, so one controller per robot serves every step of a plan.
    """

    supported_tasks: tuple[type, ...] = (Hold, GoTo, Push)

    def __init__(self, robot_prefix: str, gains: WaypointGains, push_gains: PushGains) -> None:
        """Creates the primitive.

        Args:
            robot_prefix: Prefix of the robot's elements, e.g. "yellow/".
            gains: Waypoint gains, used for the approach legs and GoTo tasks.
            push_gains: Pushing gains.
        """
        self.push_gains = push_gains
        super().__init__(robot_prefix, gains)

    @property
    def phase(self) -> str | None:
        """Current phase of a Push task ("approach", "push", "settle", "release"), None otherwise."""
        return self._phase.value if isinstance(self.task, Push) and self._phase is not None else None

    # ------------------------------------------------------------------------------------------ set-up
    def reset(self) -> None:
        super().reset()
        self._phase: _Phase | None = None

    def _default_timeout(self, task: Task) -> float:
        return self.push_gains.timeout if isinstance(task, Push) else super()._default_timeout(task)

    def _start(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        super()._start(model, data)
        task = self.task
        if not isinstance(task, Push):
            return
        try:
            root = model.body(task.body).id
        except KeyError:
            self._fail(f"no body named {task.body!r} in the model")
            return
        colliding = (model.geom_contype | model.geom_conaffinity) != 0
        in_subtree = (
            model.body_rootid[model.geom_bodyid] == model.body_rootid[root]
        )  # a free body is top-level
        self._object_id = root
        self._object_geoms = np.flatnonzero(in_subtree & colliding)
        if self._object_geoms.size == 0:
            self._fail(f"body {task.body!r} has no collision geom to push")
            return
        self._target = np.array([task.target_x, task.target_y])
        self._reapproaches = 0
        self._plan_approach(model, data)

    def _object_xy(self, data: mujoco.MjData) -> tuple[np.ndarray, np.ndarray]:
        """(origin, centre of mass) of the pushed body in the plane; each shape (2,)."""
        return data.xpos[self._object_id, :2].copy(), data.subtree_com[self._object_id, :2].copy()

    def _plan_approach(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        """Lays out the legs to the pre-push pose, around the object if the straight path would touch it.

        Planning happens in the push frame (u along the push line, w to its left, origin at the object's
        origin), where the object's footprint is bounded by the box [-back, front] x [-right, left].
        """
        origin, com = self._object_xy(data)
        frame = self._aim(origin)
        room = self._room(model, data, origin, com)
        pose = self.pose(data)
        start = frame @ (pose[:2] - origin)
        if room.in_line(start, wrap_angle(pose[2] - self._axis_yaw), self.push_gains):
            # already behind the object, facing the push (e.g. the last push went this way): push on
            self._legs = []
            self._begin_push(data)
            return
        route: list[np.ndarray] = []
        near = room.near(start)
        if near:  # turning here could sweep the bumper into the object: first back straight off, radially
            start = room.backed_off(start)
            route.append(start)
        route += room.route_from(start) or [room.prepush]
        legs = self._approach_legs([origin + frame.T @ u for u in route], reverse_first=near)
        self._legs = legs if near else [*self.clear_turn(model, data, legs[0]), *legs]
        self._phase = _Phase.APPROACH

    def _aim(self, origin: np.ndarray) -> np.ndarray:
        """Sets the push line (``_axis``, ``_perp``, ``_axis_yaw``); returns ``[2, 2]``, world to push frame.

        The line runs from the object to the target: the task's axis unless the object has drifted off it
        (then the line is re-aimed, within 45 degrees of the task's axis).
        """
        to_target = self._target - origin
        distance = float(np.linalg.norm(to_target))
        axis = np.array(self.task.axis)
        if distance > 0.05 and to_target @ axis > distance * math.cos(math.pi / 4):
            axis = to_target / distance
        self._axis = axis
        self._perp = np.array([-axis[1], axis[0]])
        self._axis_yaw = math.atan2(axis[1], axis[0])
        return np.stack([self._axis, self._perp])  # rows: world -> push frame

    def _room(self, model: mujoco.MjModel, data: mujoco.MjData, origin: np.ndarray,
              com: np.ndarray) -> _Room:
        """The object's footprint and the robot's clearances in the push frame; sets ``_reach`` and
        ``_contact_distance`` (object origin to robot origin along the line at contact)."""
        pg = self.push_gains

        def support(geoms: np.ndarray, direction: np.ndarray, centre: np.ndarray) -> float:
            return _support(data, model, geoms, np.append(direction, 0.0)) - direction @ centre

        obj = self._object_geoms
        front, back = support(obj, self._axis, origin), support(obj, -self._axis, origin)
        left, right = support(obj, self._perp, origin), support(obj, -self._perp, origin)
        pose = self.pose(data)
        robot = pose[:2]
        heading = np.array([math.cos(pose[2]), math.sin(pose[2])])
        self._reach = support(self._robot_geoms, heading, robot)
        half_width = support(self._robot_geoms, np.array([-heading[1], heading[0]]), robot)
        sweep = planar_radius(data, model, self._robot_geoms, np.append(robot, 0.0))
        self._contact_distance = back + self._reach
        prepush = np.array([-(back + max(self._reach, sweep) + pg.clearance), self._perp @ (com - origin)])
        return _Room(lo=np.array([-back, -right]), hi=np.array([front, left]), half_width=half_width,
                     sweep=sweep, margin=pg.route_margin, prepush=prepush)

    def _approach_legs(self, points: list[np.ndarray], reverse_first: bool) -> list[DriveLeg]:
        """Drive legs through ``points`` (world), the last one the pre-push pose facing the push."""
        pg, wg = self.push_gains, self.gains
        legs = [
            DriveLeg(w, None, pg.via_tolerance, wg.heading_tolerance, settle=False,
                     reverse_radius=math.inf if reverse_first and k == 0 else None)
            for k, w in enumerate(points[:-1])
        ]
        legs.append(
            DriveLeg(points[-1], self._axis_yaw, pg.prepush_position_tolerance, pg.prepush_heading_tolerance)
        )
        return legs

    def _begin_push(self, data: mujoco.MjData) -> None:
        self._phase = _Phase.PUSH
        self._touched = False
        self._best_remaining = math.inf
        self._best_time = float(data.time)

    # ------------------------------------------------------------------------------------------ control
    def _command(self, model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
        if not isinstance(self.task, Push):
            return super()._command(model, data)
        pose = self.pose(data)
        speed, yaw_rate = self.velocity(model, data)
        if self._phase is _Phase.APPROACH:
            leg = self._legs[0]
            v, omega = leg.command(pose, speed, yaw_rate, self.gains)
            if not leg.arrived:
                return self._wheel_command(data, v, omega)
            self._legs.pop(0)
            if self._legs:
                return self._wheel_command(data, *self._legs[0].command(pose, speed, yaw_rate, self.gains))
            self._begin_push(data)
        if self._phase is _Phase.PUSH:
            return self._push_command(model, data, pose)
        if self._phase is _Phase.RELEASE:
            return self._release_command(data, pose, speed, yaw_rate)
        return self._settle_command(model, data, speed, yaw_rate)

    def _push_command(self, model: mujoco.MjModel, data: mujoco.MjData, pose: np.ndarray) -> np.ndarray:
        pg = self.push_gains
        origin, com = self._object_xy(data)
        remaining = float(self._axis @ (self._target - origin))
        gap = float(self._axis @ (origin - pose[:2])) - self._contact_distance
        to_go = remaining + max(gap, 0.0)  # closing in on the object counts as progress too
        if to_go < self._best_remaining - pg.min_progress:
            self._best_remaining, self._best_time = to_go, float(data.time)
        elif data.time - self._best_time > pg.stall_time:
            self._fail(f"object {self.task.body!r} has not moved toward the target for {pg.stall_time:.1f} s")
            return self._rest_command(model, data)
        if remaining <= pg.stop_distance:
            self._phase = _Phase.SETTLE
            return self._rest_command(model, data)
        # Where the object sits on the bumper, in the robot frame.
        to_com = com - pose[:2]
        cos_y, sin_y = math.cos(pose[2]), math.sin(pose[2])
        sideways = -sin_y * to_com[0] + cos_y * to_com[1]
        self._touched = self._touched or gap < 0.01
        if abs(sideways) > pg.lost_lateral or (self._touched and gap > pg.lost_gap):
            return self._reapproach(
                model, data, f"lost the object (sideways {sideways:+.3f} m, gap {gap:.3f} m)"
            )
        # Steer the object back onto the line through the target, and keep it centred on the bumper.
        lateral_error = float(self._perp @ (origin - self._target))
        correction = math.atan2(-lateral_error, pg.lookahead) if self._touched else 0.0
        desired = self._axis_yaw + min(max(correction, -pg.max_correction), pg.max_correction)
        bearing = math.atan2(to_com[1], to_com[0])
        heading = desired + pg.k_centre * wrap_angle(bearing - pose[2])
        omega = pg.k_steer * wrap_angle(heading - pose[2])
        v = min(max(pg.k_slowdown * remaining, pg.min_push_speed), pg.push_speed)
        return self._wheel_command(data, v, omega)

    def _settle_command(
        self, model: mujoco.MjModel, data: mujoco.MjData, speed: float, yaw_rate: float
    ) -> np.ndarray:
        pg = self.push_gains
        ctrl = self._rest_command(model, data)
        obj_vel = np.zeros(6)
        mujoco.mj_objectVelocity(model, data, mujoco.mjtObj.mjOBJ_XBODY, self._object_id, obj_vel, 0)
        settle = self.gains.settle_speed
        if max(abs(speed), abs(yaw_rate), float(np.linalg.norm(obj_vel[3:5]))) >= settle:
            return ctrl
        origin, _ = self._object_xy(data)
        error = float(np.linalg.norm(origin - self._target))
        remaining = float(self._axis @ (self._target - origin))
        if error <= pg.target_tolerance and self.task.release is None:
            self._finish()
        elif error <= pg.target_tolerance:
            self._phase = _Phase.RELEASE
            self._best_remaining, self._best_time = math.inf, float(data.time)
        elif remaining > pg.target_tolerance:  # stopped short: push on
            self._begin_push(data)
        else:
            self._fail(f"object {self.task.body!r} stopped {error:.3f} m from the target")
        return ctrl

    def _release_command(
        self, data: mujoco.MjData, pose: np.ndarray, speed: float, yaw_rate: float
    ) -> np.ndarray:
        """Back straight off along the task's axis to the release point, heading held on that axis.

        ``v = k_distance * e`` with ``e = axis . (release - robot)`` (negative: the point is behind), and
        ``omega = k_heading * (axis_yaw - yaw)``; done within `position_tolerance` along the axis, stopped;
        failed when blocked (no `min_progress` for `stall_time`, e.g. the other robot stands behind).
        """
        g, pg = self.gains, self.push_gains
        axis = np.array(self.task.axis)
        along = float(axis @ (np.array(self.task.release) - pose[:2]))
        if abs(along) < self._best_remaining - pg.min_progress:
            self._best_remaining, self._best_time = abs(along), float(data.time)
        elif abs(along) > g.position_tolerance and data.time - self._best_time > pg.stall_time:
            self._fail(f"object {self.task.body!r} delivered, but the robot is blocked {abs(along):.2f} m "
                       "from its release point")
            return self._rest_command(None, data)
        stopped = abs(speed) < g.settle_speed and abs(yaw_rate) < g.settle_speed
        if abs(along) <= g.position_tolerance and stopped:
            self._finish()
            return self._rest_command(None, data)
        heading_error = wrap_angle(math.atan2(axis[1], axis[0]) - pose[2])
        return self._wheel_command(data, g.k_distance * along, g.k_heading * heading_error)

    def _reapproach(self, model: mujoco.MjModel, data: mujoco.MjData, reason: str) -> np.ndarray:
        self._reapproaches += 1
        if self._reapproaches > self.push_gains.max_reapproaches:
            self._fail(f"{reason}; gave up after {self.push_gains.max_reapproaches} re-approaches")
        else:
            self._plan_approach(model, data)
        return self._rest_command(model, data)
