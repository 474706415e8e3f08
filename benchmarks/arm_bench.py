"""Arm episodes on the tabletop: pushes, plan agreement, tracking, joint limits, contacts, speed, rendering.

What it measures (``python -m benchmarks.arm_bench [--scenarios 1,4,...] [--steps 30] [--part ...]``):

- **episodes**: paper scenarios in closed loop with robot kind "arm" (`socialmdp.env.MujocoWorld`, the
  default planner and levels; `DEFAULT_SCENARIOS`, all 72, unless ``--scenarios`` says
  otherwise), `STEPS` steps each. Per scenario and in total: pushes the discrete transition carries out and
  how many delivered their object to the intended cell; steps whose observed state equals the discrete
  transition's prediction from the observed start; the tracking error at waypoints (the paddle's distance
  from a leg's end when its Cartesian reference reaches it: `controllers.ArmController.waypoint_errors`),
  median and 95th percentile, over every waypoint and over those of tasks that ended done (a blocked arm's
  lag counts in the first); at every control update (frames at 50 Hz): joint-limit violations (any arm
  joint more than `LIMIT_TOLERANCE` past its range), updates with a contact between the two arms, updates
  with an arm link other than the paddle touching the table, and the deepest paddle-table penetration.
- **speed**: one episode (scenario `SPEED_SCENARIO`) without frames: simulated seconds per wall second and
  per CPU second of the physics loop (controllers, bridge, discretisation; planning excluded), and bare
  ``mj_step`` of the same model over the same simulated time, alternating, `SPEED_REPEATS` times. The
  target is checked on the CPU-time factor (the machine is shared).
- **render**: `socialmdp.video.render.FrameRenderer` against a bare ``mujoco.Renderer`` set up by hand the
  same way, on the tabletop scene (`benchmarks.render_bench.side_by_side`), stimulus preset, 640x480,
  camera `stage`.

Targets (issue 14): pushes delivered >= 95 %, steps matching >= 95 %, tracking error median <= 1 cm and
95th percentile <= 2 cm, no joint-limit violation, no arm-arm contact; simulation >= 5x real time;
rendering >= 0.8x bare ``mujoco.Renderer``.
"""

from __future__ import annotations

# ruff: noqa: I001  (gl must be imported before mujoco: it chooses MUJOCO_GL)
from socialmdp.video import gl  # noqa: F401

import argparse
import contextlib
import functools
import json
import multiprocessing
import os
import time
from pathlib import Path
from collections.abc import Iterator
from typing import Any

import mujoco
import numpy as np

from benchmarks.render_bench import side_by_side
from controllers.arm import ARM_JOINTS
from socialmdp.env.episode import EpisodeStart, Recorder
from socialmdp.env.mujoco_world import run_physical
from socialmdp.physical.episode import PhysicalWorld
from socialmdp.physical.tabletop import build_tabletop
from socialmdp.scenarios import paper_scenario
from socialmdp.settings import PhysicsSettings, RenderSettings, RobotSpec, Settings
from socialmdp.video.render import PRESETS
from socialmdp.world.layout import AGENTS, builtin_layout

DEFAULT_SCENARIOS = tuple(n for k in (1, 4, 2, 5, 3, 6) for n in range(k, 73, 6))
"""Scenarios of the episodes part: all 72 of the paper's, every sixth first (1, 7, ..., 67, then 4, 10, ...),
so that a run cut short still covers both goal kinds and all of yellow's social goals evenly."""
STEPS = 30
"""Discrete steps per episode (the scenarios' own length)."""
MONITOR_FPS = 50.0
"""Frames per simulated second at which the monitor looks at the state: every control update (50 Hz)."""
LIMIT_TOLERANCE = 1e-3
"""Radians past a joint's range that count as a violation (MuJoCo's soft limits give a little)."""
SPEED_SCENARIO = 35
SPEED_STEPS = 10
SPEED_REPEATS = 3
PUSH_TARGET, MATCH_TARGET = 0.95, 0.95
TRACKING_MEDIAN_TARGET, TRACKING_P95_TARGET = 0.01, 0.02
SPEED_TARGET, RENDER_TARGET = 5.0, 0.8


class ArmMonitor(Recorder):
    """Looks at every frame of an arm episode: joint limits, arm-arm and arm-table contacts.

    Attributes:
        limit_violations: Frames with an arm joint more than `LIMIT_TOLERANCE` past its range.
        worst_overshoot: Largest distance past a joint range seen, rad.
        arm_arm_frames: Frames with a contact between a yellow and a red arm geom.
        arm_table_frames: Frames with an arm geom other than the paddle touching the table top.
        paddle_table_depth: Deepest paddle-table penetration seen, m (0 when they never touched).
        world: The episode's `MujocoWorld` (from `start`), whose controllers hold the tracking errors.
    """

    def __init__(self) -> None:
        self.limit_violations = 0
        self.worst_overshoot = 0.0
        self.arm_arm_frames = 0
        self.arm_table_frames = 0
        self.paddle_table_depth = 0.0
        self.world = None
        self._bound = None

    def start(self, episode: EpisodeStart) -> None:
        self.world = episode.world

    def _bind(self, model: mujoco.MjModel) -> None:
        joints = [model.joint(f"{a}/{j}").id for a in AGENTS for j in ARM_JOINTS]
        owner = np.full(model.ngeom, -1)
        for k, agent in enumerate(AGENTS):
            owner[model.body_rootid[model.geom_bodyid] == model.body(f"{agent}/base").id] = k
        paddles = {model.geom(f"{a}/paddle").id for a in AGENTS}
        self._bound = (model, model.jnt_qposadr[joints], model.jnt_range[joints], owner, paddles,
                       model.geom("table_top").id)

    def on_frame(self, frame: Any) -> None:
        if self._bound is None or self._bound[0] is not frame.model:
            self._bind(frame.model)
        _, qadr, ranges, owner, paddles, table = self._bound
        data = frame.data
        q = data.qpos[qadr]
        over = float(np.max(np.maximum(ranges[:, 0] - q, q - ranges[:, 1])))
        self.worst_overshoot = max(self.worst_overshoot, over)
        self.limit_violations += int(over > LIMIT_TOLERANCE)
        arm_arm = arm_table = False
        for c in data.contact[:data.ncon]:
            a, b = int(c.geom1), int(c.geom2)
            arm_arm |= owner[a] >= 0 and owner[b] >= 0 and owner[a] != owner[b]
            if table in (a, b):
                other = b if a == table else a
                if other in paddles:
                    self.paddle_table_depth = max(self.paddle_table_depth, -float(c.dist))
                elif owner[other] >= 0:
                    arm_table = True
        self.arm_arm_frames += int(arm_arm)
        self.arm_table_frames += int(arm_table)


def _settings(steps: int, frames: bool) -> Settings:
    return Settings(physics=PhysicsSettings(robot=RobotSpec("arm"), frames=frames, compare_discrete=False),
                    render=RenderSettings(fps=MONITOR_FPS), steps=steps)


def episode_row(number: int, steps: int = STEPS) -> dict[str, Any]:
    """One arm episode of paper scenario ``number``: its counts and the monitor's findings."""
    monitor = ArmMonitor()
    t0 = time.perf_counter()
    traj = run_physical(paper_scenario(number), _settings(steps, frames=True), recorders=(monitor,))
    tot = traj.physical_report["totals"]
    ctrls = monitor.world.engine.controllers
    errors = [e for c in ctrls for e in c.waypoint_errors]
    done = [e for c in ctrls for e, ok in zip(c.waypoint_errors, c.waypoint_task_done, strict=True) if ok]
    blocked = sum(1 for rec in traj.steps for task in rec.physical.tasks if task.reason.startswith("blocked"))
    return {"scenario": number, "steps": tot["steps"], "observed_steps": tot["observed_steps"],
            "matching_steps": tot["matching_steps"], "pushes": tot["pushes"],
            "pushes_delivered": tot["pushes_delivered"], "time_limit_steps": tot["time_limit_steps"],
            "blocked_tasks": blocked, "waypoints": len(errors),
            "tracking_median_mm": round(1000 * float(np.median(errors)), 2) if errors else None,
            "limit_violations": monitor.limit_violations,
            "worst_overshoot_rad": round(monitor.worst_overshoot, 5),
            "arm_arm_frames": monitor.arm_arm_frames, "arm_table_frames": monitor.arm_table_frames,
            "paddle_table_depth_mm": round(1000 * monitor.paddle_table_depth, 2),
            "sim_seconds": traj.physical["sim_time"],
            "physics_wall_seconds": round(sum(traj.wall_seconds), 1),
            "wall_seconds": round(time.perf_counter() - t0, 1), "ended": traj.ended, "_errors": errors,
            "_done_errors": done}


def totals_row(rows: list[dict[str, Any]]) -> dict[str, Any]:
    """Sums and rates over episode rows, with the targets and whether they are met."""
    def total(key: str) -> int:
        return sum(r[key] for r in rows)

    errors = np.array([e for r in rows for e in r["_errors"]])
    done = np.array([e for r in rows for e in r["_done_errors"]])
    pushes, observed = total("pushes"), total("observed_steps")
    push_rate = total("pushes_delivered") / pushes if pushes else None
    match_rate = total("matching_steps") / observed if observed else None
    median = float(np.median(errors)) if errors.size else None
    p95 = float(np.percentile(errors, 95)) if errors.size else None
    return {"scenario": "total", "episodes": len(rows), "pushes": pushes,
            "pushes_delivered": total("pushes_delivered"),
            "push_rate": None if push_rate is None else round(push_rate, 3),
            "push_ok": push_rate is not None and push_rate >= PUSH_TARGET,
            "observed_steps": observed, "matching_steps": total("matching_steps"),
            "match_rate": None if match_rate is None else round(match_rate, 3),
            "match_ok": match_rate is not None and match_rate >= MATCH_TARGET,
            "blocked_tasks": total("blocked_tasks"), "time_limit_steps": total("time_limit_steps"),
            "waypoints": int(errors.size),
            "tracking_median_mm": None if median is None else round(1000 * median, 2),
            "tracking_p95_mm": None if p95 is None else round(1000 * p95, 2),
            "tracking_ok": median is not None and median <= TRACKING_MEDIAN_TARGET
            and p95 <= TRACKING_P95_TARGET,
            "done_waypoints": int(done.size),
            "done_tracking_median_mm": round(1000 * float(np.median(done)), 2) if done.size else None,
            "done_tracking_p95_mm": round(1000 * float(np.percentile(done, 95)), 2) if done.size else None,
            "limit_violations": total("limit_violations"),
            "episodes_with_arm_arm_contact": sum(1 for r in rows if r["arm_arm_frames"]),
            "arm_arm_frames": total("arm_arm_frames"), "arm_table_frames": total("arm_table_frames"),
            "paddle_table_depth_mm": max(r["paddle_table_depth_mm"] for r in rows),
            "sim_seconds": round(total("sim_seconds"), 1), "wall_seconds": round(total("wall_seconds"), 1)}


def episode_rows(numbers: tuple[int, ...], steps: int = STEPS, workers: int = 1) -> list[dict[str, Any]]:
    """Rows of the episodes (in ``workers`` spawned processes when more than one), then the total row."""
    load = os.getloadavg()[0]
    rows = []
    if workers > 1:
        pool = multiprocessing.get_context("spawn").Pool(workers)
        results = pool.imap(functools.partial(episode_row, steps=steps), numbers)
    else:
        pool, results = None, (episode_row(n, steps) for n in numbers)
    for row in results:
        rows.append(row)
        # The whole row, waypoint errors too, so an interrupted run's totals can be rebuilt (`totals_row`).
        print(f"[arm_bench] scenario {row['scenario']}: {json.dumps(row)}", flush=True)
    if pool is not None:
        pool.close()
        pool.join()
    total = totals_row(rows)
    total.update({"steps_each": steps, "load_at_start": round(load, 1),
                  "load_at_end": round(os.getloadavg()[0], 1)})
    for r in rows:
        del r["_errors"], r["_done_errors"]
    return rows + [total]


@contextlib.contextmanager
def _loop_cpu_seconds() -> Iterator[list[float]]:
    """CPU seconds of this process spent in `PhysicalWorld.execute` (the span the episode's wall seconds
    time: controllers, bridge, physics; planning excluded) while the block runs, in the yielded list's one
    element (the method is wrapped for the block and restored after)."""
    total = [0.0]
    original = PhysicalWorld.execute

    def timed(self: PhysicalWorld, *args: Any, **kwargs: Any) -> Any:
        start = time.process_time()
        try:
            return original(self, *args, **kwargs)
        finally:
            total[0] += time.process_time() - start

    PhysicalWorld.execute = timed
    try:
        yield total
    finally:
        PhysicalWorld.execute = original


def speed_row(number: int = SPEED_SCENARIO, steps: int = SPEED_STEPS) -> dict[str, Any]:
    """Physics loop of an arm episode against bare ``mj_step`` over the same simulated time, alternating.

    Simulated seconds per wall second, and per CPU second of this process (`time.process_time`: on a shared
    machine the wall-clock factor measures the load as much as the code); the target is checked on the
    CPU-time factor, the best of `SPEED_REPEATS`.
    """
    loop, bare, loop_cpu, bare_cpu = [], [], [], []
    scene = build_tabletop(paper_scenario(number).layout)
    for _ in range(SPEED_REPEATS):
        with _loop_cpu_seconds() as cpu:
            traj = run_physical(paper_scenario(number), _settings(steps, frames=False))
        sim, wall = traj.physical["sim_time"], sum(traj.wall_seconds)
        loop.append(sim / wall)
        loop_cpu.append(sim / cpu[0])
        data = mujoco.MjData(scene.model)
        data.ctrl[:] = data.qpos[scene.model.jnt_qposadr[scene.model.actuator_trnid[:, 0]]]
        n = round(sim / scene.model.opt.timestep)
        t0, c0 = time.perf_counter(), time.process_time()
        mujoco.mj_step(scene.model, data, nstep=n)
        bare.append(sim / (time.perf_counter() - t0))
        bare_cpu.append(sim / (time.process_time() - c0))
    return {"part": "speed", "scenario": number, "steps": steps, "sim_seconds": round(sim, 1),
            "loop_realtime_factor": round(max(loop), 1),
            "loop_realtime_median": round(float(np.median(loop)), 1),
            "loop_cpu_realtime_factor": round(max(loop_cpu), 1),
            "bare_mj_step_realtime_factor": round(max(bare), 1),
            "loop_over_bare": round(float(np.median(np.array(bare) / np.array(loop))), 2),
            "loop_over_bare_cpu": round(float(np.median(np.array(bare_cpu) / np.array(loop_cpu))), 2),
            "target": SPEED_TARGET, "ok": max(loop_cpu) >= SPEED_TARGET, "load": round(os.getloadavg()[0], 1)}


def render_row(width: int = 640, height: int = 480, frames: int = 30) -> dict[str, Any]:
    """FrameRenderer against bare ``mujoco.Renderer`` on the tabletop scene, side by side."""
    scene = build_tabletop(builtin_layout("default"))
    data = mujoco.MjData(scene.model)
    mujoco.mj_forward(scene.model, data)
    bare, ours, backend = side_by_side(PRESETS["stimulus"], width, height, frames, (scene.model, data))
    return {"part": "render", "scene": "tabletop default", "size": f"{width}x{height}", "preset": "stimulus",
            "bare_fps": round(bare, 1), "ours_fps": round(ours, 1), "ratio": round(ours / bare, 2),
            "target": RENDER_TARGET, "ok": ours / bare >= RENDER_TARGET, "backend": backend}


def run(numbers: tuple[int, ...] = DEFAULT_SCENARIOS, steps: int = STEPS) -> list[dict[str, Any]]:
    """Every part's rows (`benchmarks.run` calls this for the "arm" section)."""
    return [*episode_rows(numbers, steps), speed_row(), render_row()]


def _targets_text(total: dict[str, Any], speed: dict[str, Any] | None, render: dict[str, Any] | None) -> str:
    """One sentence per target kind, met or missed, from the rows' own figures."""
    met, missed = [], []
    checks = [(total.get("push_ok"), f"pushes delivered {total.get('push_rate')} (target {PUSH_TARGET})"),
              (total.get("match_ok"), f"steps matching {total.get('match_rate')} (target {MATCH_TARGET})"),
              (total.get("tracking_ok"), f"tracking median {total.get('tracking_median_mm')} mm and p95 "
               f"{total.get('tracking_p95_mm')} mm (targets 10 and 20 mm)"),
              (total.get("limit_violations") == 0, f"joint-limit violations {total.get('limit_violations')}"),
              (total.get("episodes_with_arm_arm_contact") == 0,
               f"episodes with arm-arm contact {total.get('episodes_with_arm_arm_contact')} of "
               f"{total.get('episodes')} (target 0)")]
    if speed is not None:
        cpu = speed.get("loop_cpu_realtime_factor")
        per_cpu = f", {cpu}x per CPU second" if cpu is not None else ""
        checks.append((speed["ok"], f"loop {speed['loop_realtime_factor']}x real time by the wall clock"
                                    f"{per_cpu} (target {SPEED_TARGET}x)"))
    if render is not None:
        checks.append((render["ok"], f"rendering {render['ratio']}x bare (target {RENDER_TARGET}x)"))
    for ok, text in checks:
        (met if ok else missed).append(text)
    return (f"**Targets missed:** {'; '.join(missed) or 'none'}. Met: {'; '.join(met) or 'none'}.")


def section() -> str:
    """The "arm" section of docs/PERFORMANCE.md (`benchmarks.run --only arm`).

    Rows measured part by part (``python -m benchmarks.arm_bench --part P --out F.json``) may be given as
    ``ARM_ROWS=F1.json,F2.json`` instead of measuring again here; ``ARM_NOTE`` adds a sentence (the commit,
    the command and the load of those runs).
    """
    from benchmarks.run import measured_rows, rows_note, table

    rows = measured_rows("ARM_ROWS", run)
    total = next((r for r in rows if r.get("scenario") == "total"), {})
    speed = next((r for r in rows if r.get("part") == "speed"), None)
    render = next((r for r in rows if r.get("part") == "render"), None)
    note = os.environ.get("ARM_NOTE", "")
    return ("## Arms on the tabletop (issue 14)\n\n"
            "Robot kind \"arm\" (`socialmdp run --physical --robot arm`): "
            f"{total.get('episodes', 0)} paper scenarios, {STEPS} steps each, default planner and levels. "
            "Tracking error: the paddle's distance from a waypoint when its "
            "Cartesian reference reaches it (mm). Limits, contacts: counted at every control update (50 Hz). "
            "`blocked_tasks`: tasks that failed as blocked (the paddle lagged its reference, or the "
            "separation guard held it and no detour around the other arm was found). Speed: the physics "
            "loop without frames against bare `mj_step`, same model and "
            "simulated time, by the wall clock and per CPU second of the loop (the target is checked on the "
            "latter: the machine is shared). Rendering: FrameRenderer against bare `mujoco.Renderer` on the "
            "tabletop scene. "
            "Command: `python -m benchmarks.run --only arm` (or `python -m benchmarks.arm_bench`). "
            f"Load average {total.get('load_at_start')} at the start of the episodes and "
            f"{total.get('load_at_end')} at the end. " + (note + " " if note else "")
            + rows_note("ARM_ROWS") + "\n\n"
            + _targets_text(total, speed, render) + "\n\n" + table(rows))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenarios", default=",".join(map(str, DEFAULT_SCENARIOS)),
                        help="comma-separated paper scenario numbers")
    parser.add_argument("--steps", type=int, default=STEPS)
    parser.add_argument("--workers", type=int, default=1, help="processes for the episodes part")
    parser.add_argument("--part", choices=("all", "episodes", "speed", "render"), default="all")
    parser.add_argument("--out", type=Path, help="also write the rows as a JSON list (for ARM_ROWS)")
    args = parser.parse_args(argv)
    numbers = tuple(int(n) for n in args.scenarios.split(",") if n.strip())
    parts = {"episodes": lambda: episode_rows(numbers, args.steps, args.workers),
             "speed": lambda: [speed_row()], "render": lambda: [render_row()]}
    chosen = parts if args.part == "all" else {args.part: parts[args.part]}
    rows = [row for part in chosen.values() for row in part()]
    for row in rows:
        print(json.dumps(row))
    if args.out is not None:
        args.out.write_text(json.dumps(rows, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
