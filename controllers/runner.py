"""A bounded control loop: controllers at a fixed rate, MuJoCo stepped in between, until every task ends."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import mujoco

from controllers.base import Controller, Status, diverged

DEFAULT_CONTROL_PERIOD = 0.02
"""Seconds between controller updates (50 Hz)."""


@dataclass(frozen=True)
class RunResult:
    """How a `run_tasks` loop ended.

    Attributes:
        statuses: Final status of each controller, in the order given.
        sim_time: Simulated seconds the loop ran.
        control_steps: Controller updates made.
        diverged: Whether MuJoCo flagged a bad state (data.warning) during the loop.
    """

    statuses: tuple[Status, ...]
    sim_time: float
    control_steps: int
    diverged: bool


def run_tasks(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    controllers: Sequence[Controller],
    control_period: float = DEFAULT_CONTROL_PERIOD,
    max_time: float | None = None,
    on_update: Callable[[mujoco.MjData], None] | None = None,
) -> RunResult:
    """Runs controllers whose tasks are set until none is running; never longer than `max_time`.

    Controllers that finish early keep outputting their safe command while the others go on.

    Args:
        model: Compiled model.
        data: Its data; stepped in place.
        controllers: Controllers with tasks set (`set_goal`), each owning disjoint actuators.
        control_period: Simulated seconds between controller updates; rounded to whole physics steps.
        max_time: Hard cap in simulated seconds; defaults to the largest task budget plus one second.
        on_update: Called with `data` after each control period (e.g. to record a frame).

    Returns:
        The final statuses, time and step count.
    """
    nstep = max(1, round(control_period / model.opt.timestep))
    period = nstep * model.opt.timestep
    if max_time is None:
        max_time = max((c.time_budget for c in controllers), default=0.0) + 1.0
    max_updates = math.ceil(max_time / period) + 1
    ids = [c.actuator_ids(model) for c in controllers]
    start = data.time
    updates = 0
    has_diverged = False
    while updates < max_updates and any(c.status is Status.RUNNING for c in controllers):
        for controller, idx in zip(controllers, ids, strict=True):
            data.ctrl[idx] = controller.compute(model, data)
        updates += 1
        if has_diverged:  # the controllers have now seen the warning and failed
            break
        mujoco.mj_step(model, data, nstep=nstep)
        has_diverged = diverged(data)
        if on_update is not None:
            on_update(data)
    return RunResult(
        statuses=tuple(c.status for c in controllers),
        sim_time=float(data.time - start),
        control_steps=updates,
        diverged=has_diverged,
    )
