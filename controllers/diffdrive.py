"""Differential-drive base control: pose from MuJoCo, (v, omega) to wheel speeds, and the waypoint tracker."""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass

import mujoco
import numpy as np

from controllers.base import Controller
from controllers.tasks import GoTo, Hold

LEFT_WHEEL = "left_wheel"
RIGHT_WHEEL = "right_wheel"
BASE_BODY = "base"


def _clamp(value: float, limit: float) -> float:
    """``value`` clipped to [-limit, limit] (np.clip's result, without its per-call cost)."""
    return min(max(value, -limit), limit)


def wrap_angle(angle: float) -> float:
    """Wraps an angle to [-pi, pi)."""
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


@dataclass(frozen=True)
class WaypointGains:
    """Gains and limits of the waypoint tracker (values live in `controllers/gains.toml`, table `waypoint`).

    Attributes:
        max_speed: Forward speed limit, m/s.
        max_turn_rate: Yaw rate limit, rad/s.
        max_accel: Forward acceleration limit, m/s^2 (slew on the command).
        max_turn_accel: Yaw acceleration limit, rad/s^2.
        k_distance: Forward speed per metre of distance to go, 1/s.
        k_heading: Yaw rate per radian of heading error, 1/s.
        turn_in_place: Bearing error above which the robot turns on the spot before driving, rad.
        reverse_radius: Within this distance a target behind the robot is reached by backing up, m.
        position_tolerance: Arrival radius, m.
        heading_tolerance: Final heading tolerance, rad.
        settle_speed: Speed below which the robot counts as stopped, m/s (and rad/s for yaw rate).
        timeout: Default time budget of a GoTo task, simulated s.
        turn_margin: Least gap kept between the circle the robot sweeps turning in place and any other free
            body (object or robot), m (`WaypointTracker.clear_turn`).
        max_turn_shift: Farthest the robot drives along its heading to find such room before a turn, m.
    """

    max_speed: float
    max_turn_rate: float
    max_accel: float
    max_turn_accel: float
    k_distance: float
    k_heading: float
    turn_in_place: float
    reverse_radius: float
    position_tolerance: float
    heading_tolerance: float
    settle_speed: float
    timeout: float
    turn_margin: float
    max_turn_shift: float


def planar_radius(data: mujoco.MjData, model: mujoco.MjModel, geoms: np.ndarray, centre: np.ndarray) -> float:
    """Radius about `centre` (x, y) of a circle holding the geoms' bounding boxes' footprints, metres."""
    aabb = model.geom_aabb[geoms]
    rot = data.geom_xmat[geoms].reshape(-1, 3, 3)
    signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], dtype=float)
    corners = aabb[:, None, :3] + signs[None] * aabb[:, None, 3:]  # (n, 8, 3), geom frame
    world = data.geom_xpos[geoms][:, None, :] + np.einsum("nij,nkj->nki", rot, corners)
    return float(np.linalg.norm(world[..., :2] - centre[:2], axis=-1).max())


def footprint_distances(data: mujoco.MjData, model: mujoco.MjModel, geoms: np.ndarray,
                        points: np.ndarray) -> np.ndarray:
    """Least planar distance from each point to the geoms' oriented bounding boxes; shape (n,).

    Each point ``points[k]`` (x, y), shape (n, 2), is taken at the height of each box's centre, so the
    distance is the one in the horizontal slice through it: ``|max(|R^T (p - c)| - h, 0)|`` per box (R the
    geom's frame, c and h its box's centre and half sizes), least over the boxes.
    """
    aabb = model.geom_aabb[geoms]  # (g, 6): centre, half sizes, geom frame
    rot = data.geom_xmat[geoms].reshape(-1, 3, 3)  # (g, 3, 3) geom -> world
    centres = data.geom_xpos[geoms] + np.einsum("gij,gj->gi", rot, aabb[:, :3])  # (g, 3)
    offset = np.zeros((len(points), len(geoms), 3))
    offset[..., :2] = points[:, None, :] - centres[None, :, :2]
    local = np.einsum("gji,ngj->ngi", rot, offset)  # (n, g, 3), in each geom's frame
    outside = np.maximum(np.abs(local) - aabb[None, :, 3:], 0.0)
    return np.linalg.norm(outside, axis=-1).min(axis=1)


class _LegPhase(enum.Enum):
    DRIVE = "drive"
    ALIGN = "align"
    ARRIVED = "arrived"


class DriveLeg:
    """One go-to-pose leg of a unicycle: turn toward the point, drive, stop, then turn to the heading.

    Attributes:
        target: (x, y) in the world frame, metres.
        heading: Final yaw, radians, or None for any.
        position_tolerance: Arrival radius, metres.
        heading_tolerance: Final heading tolerance, radians.
        settle: Whether arrival also needs the robot to have stopped.
        reverse_radius: Within this distance a target behind is reached backing up; None takes the gains'.
    """

    def __init__(
        self,
        target: tuple[float, float],
        heading: float | None,
        position_tolerance: float,
        heading_tolerance: float,
        settle: bool = True,
        reverse_radius: float | None = None,
    ) -> None:
        self.target = (float(target[0]), float(target[1]))
        self.heading = heading
        self.position_tolerance = position_tolerance
        self.heading_tolerance = heading_tolerance
        self.settle = settle
        self.reverse_radius = reverse_radius
        self.phase = _LegPhase.DRIVE

    @property
    def arrived(self) -> bool:
        """True once the leg's pose (and, if asked, standstill) has been reached."""
        return self.phase is _LegPhase.ARRIVED

    def command(
        self, pose: np.ndarray, speed: float, yaw_rate: float, gains: WaypointGains
    ) -> tuple[float, float]:
        """Returns the unicycle command (v, omega) toward this leg's pose.

        Args:
            pose: (x, y, yaw) of the robot, world frame.
            speed: Forward speed of the robot, m/s.
            yaw_rate: Yaw rate of the robot, rad/s.
            gains: Tracker gains.

        Returns:
            (v, omega): forward speed in m/s and yaw rate in rad/s, not yet limited.
        """
        dx, dy = self.target[0] - pose[0], self.target[1] - pose[1]
        rho = math.hypot(dx, dy)
        if self.phase is _LegPhase.ALIGN and rho > 2.0 * self.position_tolerance:
            self.phase = _LegPhase.DRIVE
        if self.phase is _LegPhase.DRIVE and rho <= self.position_tolerance:
            self.phase = _LegPhase.ALIGN
        stopped = abs(speed) < gains.settle_speed and abs(yaw_rate) < gains.settle_speed
        if self.phase is _LegPhase.DRIVE:
            alpha = wrap_angle(math.atan2(dy, dx) - pose[2])
            direction = 1.0
            reverse_radius = gains.reverse_radius if self.reverse_radius is None else self.reverse_radius
            if rho < reverse_radius and abs(alpha) > 0.5 * math.pi:
                alpha, direction = wrap_angle(alpha + math.pi), -1.0
            v = (
                0.0
                if abs(alpha) > gains.turn_in_place
                else direction * gains.k_distance * rho * math.cos(alpha)
            )
            return v, gains.k_heading * alpha
        if self.phase is _LegPhase.ALIGN:
            error = 0.0 if self.heading is None else wrap_angle(self.heading - pose[2])
            if abs(error) <= self.heading_tolerance and (stopped or not self.settle):
                self.phase = _LegPhase.ARRIVED
            else:
                return 0.0, gains.k_heading * error
        return 0.0, 0.0


class DiffDriveController(Controller):
    """Shared machinery of controllers for a robot with `base`, `left_wheel` and `right_wheel` by name.

    The wheel radius and track come from the model (tyre geoms and wheel body positions), so any robot with
    the same names and velocity actuators on the wheel hinges fits. Commands are (v, omega) for the base,
    slew-limited, mapped to wheel speeds and scaled down together when a wheel would exceed its ctrlrange.
    """

    supported_tasks: tuple[type, ...] = (Hold,)

    def __init__(self, robot_prefix: str, gains: WaypointGains, default_timeout: float | None = None) -> None:
        """Creates the controller.

        Args:
            robot_prefix: Prefix of the robot's elements, e.g. "yellow/".
            gains: Driving gains and limits.
            default_timeout: Time budget of a task without its own, simulated s (defaults to gains.timeout).
        """
        self.gains = gains
        super().__init__(robot_prefix, (LEFT_WHEEL, RIGHT_WHEEL), default_timeout or gains.timeout)

    # -------------------------------------------------------------------------------------- robot model
    def _bind(self, model: mujoco.MjModel) -> None:
        prefix = self.robot_prefix
        try:
            self._base_id = model.body(prefix + BASE_BODY).id
            wheels = [model.body(prefix + name) for name in (LEFT_WHEEL, RIGHT_WHEEL)]
            joints = [model.joint(prefix + name) for name in (LEFT_WHEEL, RIGHT_WHEEL)]
        except KeyError as err:
            raise KeyError(f"{type(self).__name__}: robot {prefix!r} lacks a named element: {err}") from None
        self.track_width = float(abs(wheels[0].pos[1] - wheels[1].pos[1]))
        self.wheel_radius = float(np.mean([self._wheel_radius(model, w.id) for w in wheels]))
        # Sign of each hinge so that positive wheel speed drives forward: axis along +y of the base for both.
        signs = []
        for wheel, joint in zip(wheels, joints, strict=True):
            axis = np.zeros(3)
            mujoco.mju_rotVecQuat(axis, joint.axis, wheel.quat)
            signs.append(1.0 if axis[1] >= 0.0 else -1.0)
        gear = model.actuator_gear[self._ids, 0]
        self._wheel_scale = np.asarray(signs) * gear / self.wheel_radius  # ctrl per (m/s at the tyre)
        self._robot_geoms = np.flatnonzero(
            (model.geom_bodyid == self._base_id) & ((model.geom_contype | model.geom_conaffinity) != 0)
        )
        self._wheel_limit = float(np.minimum(np.abs(self._lo), np.abs(self._hi)).min())  # |ctrl| bound
        self._last_cmd = (0.0, 0.0)
        self._last_time: float | None = None

    @staticmethod
    def _wheel_radius(model: mujoco.MjModel, body_id: int) -> float:
        colliding = (model.geom_bodyid == body_id) & ((model.geom_contype | model.geom_conaffinity) != 0)
        ids = np.flatnonzero(colliding)
        if ids.size == 0:
            raise ValueError(f"wheel body {model.body(body_id).name!r} has no collision geom")
        return float(model.geom_size[ids, 0].max())

    def pose(self, data: mujoco.MjData) -> np.ndarray:
        """Planar pose of the base, (x, y, yaw) in the world frame; shape (3,)."""
        pos = data.xpos[self._base_id]
        mat = data.xmat[self._base_id]
        return np.array([pos[0], pos[1], math.atan2(mat[3], mat[0])])

    def velocity(self, model: mujoco.MjModel, data: mujoco.MjData) -> tuple[float, float]:
        """Forward speed (m/s, along the robot's heading) and yaw rate (rad/s) of the base."""
        vel = np.zeros(6)
        mujoco.mj_objectVelocity(model, data, mujoco.mjtObj.mjOBJ_XBODY, self._base_id, vel, 0)
        mat = data.xmat[self._base_id]
        return float(vel[3] * mat[0] + vel[4] * mat[3]), float(vel[2])

    # ----------------------------------------------------------------------------------------- commands
    def _wheel_command(self, data: mujoco.MjData, v: float, omega: float) -> np.ndarray:
        """Limits (v, omega) in size and slew, and maps them to wheel actuator commands; shape (2,).

        Scalar arithmetic (this runs at every control update; numpy's per-call cost on 2-vectors was most
        of it): ``target = clip(clip(v, omega) - last, -a dt, a dt) + last`` per component, then
        ``tyre = v -+ omega * track / 2`` and ``ctrl = tyre * wheel_scale``, both wheels scaled down together
        past the actuator limit.
        """
        g = self.gains
        v, omega = _clamp(v, g.max_speed), _clamp(omega, g.max_turn_rate)
        if self._last_time is not None:
            dt = max(data.time - self._last_time, 0.0)
            last_v, last_omega = self._last_cmd
            v = last_v + _clamp(v - last_v, g.max_accel * dt)
            omega = last_omega + _clamp(omega - last_omega, g.max_turn_accel * dt)
        self._last_cmd, self._last_time = (v, omega), float(data.time)
        half = 0.5 * self.track_width
        left, right = (v - omega * half) * self._wheel_scale[0], (v + omega * half) * self._wheel_scale[1]
        peak = max(abs(left), abs(right))
        if peak > self._wheel_limit:  # keep the curvature, slow both wheels
            scale = self._wheel_limit / peak
            left, right = left * scale, right * scale
        return np.array([left, right])

    def _rest_command(self, model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
        self._last_cmd, self._last_time = (0.0, 0.0), float(data.time)
        return np.zeros(2)

    def _start(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        self._last_cmd, self._last_time = (0.0, 0.0), None

    def _command(self, model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
        raise TypeError(f"{type(self).__name__} has no control law for {type(self.task).__name__}")


class WaypointTracker(DiffDriveController):
    """Drives a differential-drive robot to a point: turn in place, drive, stop, turn to the heading.

    Accepts `Hold` and `GoTo`. A GoTo is done once the robot is within `position_tolerance` of the point,
    within `heading_tolerance` of the heading (if one is given) and has stopped. A turn in place that would
    sweep another free body is made only after a short straight leg to where it sweeps none (`clear_turn`).
    """

    supported_tasks: tuple[type, ...] = (Hold, GoTo)

    def _bind(self, model: mujoco.MjModel) -> None:
        super()._bind(model)
        free = model.jnt_bodyid[model.jnt_type == mujoco.mjtJoint.mjJNT_FREE]  # free bodies: objects, robots
        roots = model.body_rootid[model.geom_bodyid]
        other = np.isin(roots, model.body_rootid[free]) & (roots != model.body_rootid[self._base_id])
        self._others = np.flatnonzero(other & ((model.geom_contype | model.geom_conaffinity) != 0))

    def _start(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        super()._start(model, data)
        task = self.task
        if isinstance(task, GoTo):
            leg = DriveLeg(
                (task.x, task.y), task.heading, self.gains.position_tolerance, self.gains.heading_tolerance
            )
            self._legs = [*self.clear_turn(model, data, leg), leg]

    def first_turn(self, leg: DriveLeg, pose: np.ndarray) -> float | None:
        """The heading the robot turns to on the spot as ``leg`` starts from ``pose``, or None when the leg
        starts with no turn larger than `turn_in_place` (the leg's own rules: bearing, backing up, align)."""
        g = self.gains
        dx, dy = leg.target[0] - pose[0], leg.target[1] - pose[1]
        rho = math.hypot(dx, dy)
        if rho <= leg.position_tolerance:
            heading = leg.heading
        else:
            alpha = wrap_angle(math.atan2(dy, dx) - pose[2])
            reverse = g.reverse_radius if leg.reverse_radius is None else leg.reverse_radius
            if rho < reverse and abs(alpha) > 0.5 * math.pi:
                alpha = wrap_angle(alpha + math.pi)
            heading = pose[2] + alpha
        if heading is None or abs(wrap_angle(heading - pose[2])) <= g.turn_in_place:
            return None
        return heading

    def clear_turn(self, model: mujoco.MjModel, data: mujoco.MjData, leg: DriveLeg) -> list[DriveLeg]:
        """A straight leg (forward or back along the heading, at most `max_turn_shift`) to the nearest point
        where the circle swept turning in place keeps `turn_margin` from every other free body, when
        ``leg`` starts with a turn on the spot that would come nearer; else none. With no such point within
        reach, the point of most room (when it has more than here)."""
        g = self.gains
        pose = self.pose(data)
        if self._others.size == 0 or self.first_turn(leg, pose) is None:
            return []
        sweep = planar_radius(data, model, self._robot_geoms, np.append(pose[:2], 0.0))
        tolerance = 0.25 * g.turn_margin
        shifts = np.linspace(-g.max_turn_shift, g.max_turn_shift, 2 * round(g.max_turn_shift / 0.005) + 1)
        heading = np.array([math.cos(pose[2]), math.sin(pose[2])])
        points = pose[:2] + shifts[:, None] * heading
        room = footprint_distances(data, model, self._others, points) - sweep  # (n,)
        here = int(np.argmin(np.abs(shifts)))
        if room[here] >= g.turn_margin:
            return []
        enough = room >= g.turn_margin + tolerance
        pick = int(np.argmin(np.where(enough, np.abs(shifts), np.inf)) if enough.any() else np.argmax(room))
        if pick == here:
            return []
        return [DriveLeg(points[pick], None, tolerance, g.heading_tolerance, reverse_radius=math.inf)]

    def _command(self, model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
        if not isinstance(self.task, GoTo):
            return super()._command(model, data)
        speed, yaw_rate = self.velocity(model, data)
        pose = self.pose(data)
        v, omega = self._legs[0].command(pose, speed, yaw_rate, self.gains)
        if self._legs[0].arrived and len(self._legs) > 1:
            self._legs.pop(0)
            v, omega = self._legs[0].command(pose, speed, yaw_rate, self.gains)
        if self._legs[0].arrived:
            self._finish()
            return self._rest_command(model, data)
        return self._wheel_command(data, v, omega)
