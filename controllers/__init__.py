"""Robot controllers behind one small interface: tasks in, clipped actuator commands out; no Social MDPs."""

from controllers.arm import ArmController, ArmGains
from controllers.base import Controller, Status, diverged
from controllers.diffdrive import DiffDriveController, WaypointGains, WaypointTracker
from controllers.factory import CONTROLLER_KINDS, load_gains, make_controller
from controllers.push import PushGains, PushPrimitive
from controllers.runner import RunResult, run_tasks
from controllers.tasks import GoTo, Hold, Push, Task

__all__ = [
    "ArmController",
    "ArmGains",
    "CONTROLLER_KINDS",
    "Controller",
    "DiffDriveController",
    "GoTo",
    "Hold",
    "Push",
    "PushGains",
    "PushPrimitive",
    "RunResult",
    "Status",
    "Task",
    "WaypointGains",
    "WaypointTracker",
    "diverged",
    "load_gains",
    "make_controller",
    "run_tasks",
]
