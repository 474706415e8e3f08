"""Task records a controller accepts: small frozen dataclasses in the world frame (metres, radians)."""

from __future__ import annotations

import math
from dataclasses import dataclass


def _check_finite(name: str, value: float) -> None:
    if not math.isfinite(value):
        raise ValueError(f"{name} must be finite, got {value!r}")


def _check_timeout(timeout: float | None) -> None:
    if timeout is not None and not (math.isfinite(timeout) and timeout > 0.0):
        raise ValueError(f"timeout must be a positive number of seconds or None, got {timeout!r}")


@dataclass(frozen=True)
class Hold:
    """Stay where you are (zero actuator velocity).

    Attributes:
        duration: Simulated seconds to hold before the task counts as done; 0 means done at once (the robot
            keeps holding until it gets a new task).
    """

    duration: float = 0.0

    def __post_init__(self) -> None:
        if not (math.isfinite(self.duration) and self.duration >= 0.0):
            raise ValueError(f"duration must be a finite number >= 0, got {self.duration!r}")


@dataclass(frozen=True)
class GoTo:
    """Drive to a point and optionally arrive facing a heading.

    Attributes:
        x: Target x in the world frame, metres.
        y: Target y in the world frame, metres.
        heading: Final yaw in the world frame, radians (0 faces +x); None means any heading.
        timeout: Simulated seconds before the task ends as failed; None takes the controller's default.
    """

    x: float
    y: float
    heading: float | None = None
    timeout: float | None = None

    def __post_init__(self) -> None:
        _check_finite("x", self.x)
        _check_finite("y", self.y)
        if self.heading is not None:
            _check_finite("heading", self.heading)
        _check_timeout(self.timeout)


@dataclass(frozen=True)
class Push:
    """Push a free body along an axis until its origin reaches a target point.

    Attributes:
        body: Full name of the body to push, as in the compiled model (e.g. "axe").
        target_x: Target x of the body's origin in the world frame, metres.
        target_y: Target y of the body's origin in the world frame, metres.
        axis: Push direction in the world frame, (dx, dy); normalised on construction.
        timeout: Simulated seconds before the task ends as failed; None takes the controller's default.
        release: World ``(x, y)`` the robot backs to, straight along the push line without turning, once the
            object is delivered (e.g. the centre of the cell the object left); None: the robot stays where
            the push left it, in contact with the object.
    """

    body: str
    target_x: float
    target_y: float
    axis: tuple[float, float]
    timeout: float | None = None
    release: tuple[float, float] | None = None

    def __post_init__(self) -> None:
        if not self.body:
            raise ValueError("body must name a body of the model")
        _check_finite("target_x", self.target_x)
        _check_finite("target_y", self.target_y)
        if len(self.axis) != 2:
            raise ValueError(f"axis must be (dx, dy), got {self.axis!r}")
        dx, dy = float(self.axis[0]), float(self.axis[1])
        norm = math.hypot(dx, dy)
        if not (math.isfinite(norm) and norm > 1e-9):
            raise ValueError(f"axis must be a finite non-zero vector, got {self.axis!r}")
        object.__setattr__(self, "axis", (dx / norm, dy / norm))
        _check_timeout(self.timeout)
        if self.release is not None:
            if len(self.release) != 2:
                raise ValueError(f"release must be (x, y) or None, got {self.release!r}")
            _check_finite("release x", self.release[0])
            _check_finite("release y", self.release[1])
            object.__setattr__(self, "release", (float(self.release[0]), float(self.release[1])))


Task = Hold | GoTo | Push
"""Any task a controller may be given; each controller says which kinds it supports."""
