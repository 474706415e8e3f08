"""Physical episodes: push reliability, plan-vs-physics agreement, and simulation speed against bare mj_step.

What it measures (``python -m benchmarks.physical_bench [--part reliability|random|speed] [--workers N]``):

- **reliability**: all 72 paper scenarios, `RELIABILITY_STEPS` (30) steps each, in closed loop on the
  paper's layout, at the default planner and levels. Per scenario and in total: ``push_success_rate``, the
  share of pushes the discrete transition carries out whose object ends in the intended cell (target
  >= 99 %); ``match_rate``, the share of observed steps whose state equals the discrete transition's
  prediction from the observed start (target >= 98 %); ``time_limit_steps``, steps in which a task was still
  running at the step's time limit (target: none); ``failed_commands`` (a robot's task failed or timed out),
  ``reissued_unchanged`` (the next command of that robot was the same action from the same cells at the same
  retry count: the recovery rules allow none) and ``faults`` (physics faults, `socialmdp.physical.faults`).
- **random**: `RANDOM_LAYOUTS` (20) layouts of issue 10's seeded generator
  (`socialmdp.world.random_layouts.random_layouts`, seed `RANDOM_SEED`), layout ``i`` with paper scenario
  ``1 + 7 i mod 72``'s goals (both goal kinds, every social goal of yellow), 30 steps each. Same rates;
  targets >= 97 % pushes delivered, >= 98 % steps matching.
- **baseline** (opt-in: environment variable ``PHYSICAL_BASELINE=<git ref>``, or ``--baseline REF``): the
  reliability part (and the random part, when it runs) once more with the code of that commit (``git
  archive`` into a temporary folder, run with that commit's own benchmark, on the same workers), totals
  only, with ``imperfect_episodes`` (those with a failed push, a mismatched step or a time-limit step; the
  total rows of this run list them too). Pushes and matches do not depend on the machine's load (MuJoCo is
  deterministic), so the two runs compare exactly. Branch ``issue13-baseline`` is the controller before
  issue 13 (a push without release followed by a tidy-up ``GoTo``, no recovery) on this planner and bench.
- **speed**, one `SPEED_STEPS`-step episode without rendering: simulated seconds per wall second of the
  physics loop (planning excluded, reported apart; target >= 20x), and that loop against bare ``mj_step`` over
  the same simulated time, side by side in one run (target: within 1.5x). The loop is timed by replaying
  the episode's decided actions through `PhysicalWorld` (bridge, controllers, frame clock and pose records,
  discretisation: everything but planning); the bare run replays the loop's logged actuator commands with
  ``mj_step`` alone, which reproduces the same physics (checked: same final ``qpos``). Loop and bare runs
  alternate, `SPEED_REPEATS` times each; ``loop_over_bare`` is the median of the back-to-back pairs'
  ratios (the machine is shared and its load drifts; ``loop_over_bare_cpu`` is the same median of process
  CPU seconds, which other processes disturb less), ``realtime_factor`` uses the fastest loop, and
  ``episode_realtime_factor`` the episode's own physics time (its first run: frames, poses and the
  report's records, planning excluded).

Episodes run on ``workers`` processes (default `DEFAULT_WORKERS`); each row records its wall seconds, and the
total row the machine's load average at the start and at the end.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from socialmdp.env.mujoco_world import run_physical
from socialmdp.physical.bridge import tasks_for_step
from socialmdp.physical.episode import PhysicalWorld, observed_state, pose_snapshot
from socialmdp.physical.scene import build_scene
from socialmdp.planning.nested import PlannerConfig
from socialmdp.scenarios import Scenario, paper_scenario
from socialmdp.settings import PhysicsSettings, Settings
from socialmdp.trajectory import Trajectory
from socialmdp.world.random_layouts import random_layouts

RELIABILITY_SCENARIOS = tuple(range(1, 73))
"""Paper scenarios run for reliability: all 72."""
RELIABILITY_STEPS = 30
"""Discrete steps per reliability episode (the scenarios' own length)."""
RANDOM_LAYOUTS = 20
"""Random layouts run."""
RANDOM_SEED = 0
"""Seed of the random layouts."""
SPEED_SCENARIO = 35
"""The speed episode's scenario (an exchange: both robots push)."""
SPEED_STEPS = 30
"""Discrete steps of the speed episode."""
SPEED_REPEATS = 5
"""Timed repetitions of the loop and of bare stepping, alternating."""
DEFAULT_WORKERS = 2
"""Processes running episodes side by side (the machine has 2 cores)."""
RELIABILITY_CONFIG = PlannerConfig()
"""Planner of the reliability episodes: the default horizon, as a user runs it."""
SPEED_CONFIG = PlannerConfig(horizon=4)
"""Planner of the speed episode: a short horizon, since planning is timed apart anyway."""
PUSH_TARGET = 0.99
RANDOM_PUSH_TARGET = 0.97
MATCH_TARGET = 0.98
SPEED_TARGET = 20.0
LOOP_OVERHEAD_TARGET = 1.5
REPO = Path(__file__).resolve().parents[1]


def planning_seconds(traj: Trajectory) -> float:
    """Wall seconds the robots spent deciding (graph building included) over an episode."""
    return sum(sum(s.seconds) + s.graph_seconds for s in traj.steps)


def _settings(config: PlannerConfig, seed: int, steps: int, frames: bool = True) -> Settings:
    return Settings(planner=config, physics=PhysicsSettings(compare_discrete=False, frames=frames), seed=seed,
                    steps=steps)


def random_scenario(index: int, seed: int = RANDOM_SEED) -> Scenario:
    """Random layout ``index`` of ``seed`` with paper scenario ``1 + 7 index mod 72``'s goals and levels."""
    layout = random_layouts(index + 1, seed)[index]
    return paper_scenario(1 + (7 * index) % 72, layout)


def episode_row(bench: str, key: int, config: PlannerConfig, steps: int, seed: int = 0) -> dict[str, Any]:
    """One physical episode's counts: paper scenario ``key`` ("reliability") or random layout ``key``."""
    scenario = paper_scenario(key) if bench == "reliability" else random_scenario(key)
    t0 = time.perf_counter()
    traj = run_physical(scenario, _settings(config, seed, steps, frames=False))
    rep = traj.physical_report
    tot = rep["totals"]
    row = {"bench": bench, ("scenario" if bench == "reliability" else "layout"): key}
    if bench == "random":
        row["scenario"] = scenario.number
    row.update({"steps": tot["steps"], "matching_steps": tot["matching_steps"],
                "observed_steps": tot["observed_steps"], "pushes": tot["pushes"],
                "pushes_delivered": tot["pushes_delivered"], "pushes_partial": tot["pushes_partial"],
                "pushes_failed": tot["pushes_failed"], "time_limit_steps": tot["time_limit_steps"],
                "failed_commands": tot["failed_commands"], "reissued_unchanged": tot["reissued_unchanged"],
                "faults": tot["faults"], "ended": traj.ended, "sim_seconds": traj.physical["sim_time"],
                "physics_wall_seconds": round(sum(traj.wall_seconds), 2),
                "planning_seconds": round(planning_seconds(traj), 2),
                "wall_seconds": round(time.perf_counter() - t0, 2),
                "divergences": [d["t"] for d in rep["divergences"]]})
    return row


def _episode_job(args: tuple) -> dict[str, Any]:
    return episode_row(*args)


def episode_rows(bench: str, keys: tuple[int, ...], config: PlannerConfig, steps: int,
                 workers: int = DEFAULT_WORKERS) -> list[dict[str, Any]]:
    """Rows of one part's episodes, run on ``workers`` processes, then its ``total`` row."""
    load = os.getloadavg()[0]
    t0 = time.perf_counter()
    jobs = [(bench, k, config, steps) for k in keys]
    rows = []
    with ProcessPoolExecutor(workers) as pool:
        for row in pool.map(_episode_job, jobs):  # in order; progress on stderr
            rows.append(row)
            print(f"[physical] {bench} {len(rows)}/{len(jobs)} {time.perf_counter() - t0:.0f} s",
                  file=sys.stderr, flush=True)
    total = totals_row(bench, rows, PUSH_TARGET if bench == "reliability" else RANDOM_PUSH_TARGET)
    total.update({"imperfect_episodes": imperfect_episodes(rows), "steps_each": steps,
                  "horizon": config.horizon, "workers": workers,
                  "wall_seconds": round(time.perf_counter() - t0, 1), "load_at_start": round(load, 1),
                  "load_at_end": round(os.getloadavg()[0], 1)})
    return rows + [total]


def totals_row(bench: str, rows: list[dict[str, Any]], push_target: float) -> dict[str, Any]:
    """Sums and rates over episode rows, with the targets and whether they are met."""
    def total(key: str) -> int:
        return sum(r.get(key, 0) for r in rows)

    pushes, observed = total("pushes"), total("observed_steps")
    push_rate = total("pushes_delivered") / pushes if pushes else None
    match_rate = total("matching_steps") / observed if observed else None
    return {"bench": bench, "scenario": "total", "episodes": len(rows), "pushes": pushes,
            "pushes_delivered": total("pushes_delivered"), "pushes_partial": total("pushes_partial"),
            "pushes_failed": total("pushes_failed"),
            "push_success_rate": None if push_rate is None else round(push_rate, 4),
            "push_target": push_target, "push_ok": push_rate is not None and push_rate >= push_target,
            "observed_steps": observed, "matching_steps": total("matching_steps"),
            "match_rate": None if match_rate is None else round(match_rate, 4), "match_target": MATCH_TARGET,
            "match_ok": match_rate is not None and match_rate >= MATCH_TARGET,
            "time_limit_steps": total("time_limit_steps"),
            "episodes_with_time_limit_steps": sum(1 for r in rows if r.get("time_limit_steps")),
            "failed_commands": total("failed_commands"), "reissued_unchanged": total("reissued_unchanged"),
            "faults": total("faults")}


def baseline_rows(ref: str, part: str = "reliability", keys: tuple[int, ...] = RELIABILITY_SCENARIOS,
                  steps: int = RELIABILITY_STEPS, workers: int = DEFAULT_WORKERS) -> list[dict[str, Any]]:
    """The totals of commit ``ref``'s code on one part, run by that commit's own benchmark.

    ``part`` "reliability" runs paper scenarios ``keys``, split over ``workers`` processes (any ref with this
    benchmark); "random" runs random layouts ``0 .. len(keys) - 1`` on that benchmark's own ``--workers``
    pool (a ref whose benchmark has the random part).
    """
    load = os.getloadavg()[0]
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="physical_baseline_") as tmp:
        archive = subprocess.run(["git", "-C", str(REPO), "archive", ref], check=True, capture_output=True)
        subprocess.run(["tar", "-x", "-C", tmp], input=archive.stdout, check=True)
        base = [sys.executable, "-m", "benchmarks.physical_bench", "--part", part, "--steps", str(steps)]
        if part == "reliability":
            cmds = [base + ["--scenarios", *(str(n) for n in keys[k::workers])] for k in range(workers)]
        else:
            cmds = [base + ["--layouts", str(len(keys)), "--workers", str(workers)]]
        procs = []
        for k, cmd in enumerate(cmds):
            out = Path(tmp) / f"rows_{k}.json"
            procs.append((subprocess.Popen([*cmd, "--out", str(out)], cwd=tmp,
                                           env=dict(os.environ, PYTHONPATH=tmp), stdout=subprocess.DEVNULL),
                          out))
        rows = []
        for proc, out in procs:
            if proc.wait() != 0:
                raise RuntimeError(f"baseline {ref}: its benchmark exited with {proc.returncode}")
            rows += [r for r in json.loads(out.read_text()) if r.get("scenario") != "total"]
    for r in rows:
        r.setdefault("time_limit_steps", 0)
    total = totals_row(f"baseline {ref}" if part == "reliability" else f"baseline {ref} random", rows,
                       PUSH_TARGET if part == "reliability" else RANDOM_PUSH_TARGET)
    total.update({"steps_each": steps, "workers": workers, "wall_seconds": round(time.perf_counter() - t0, 1),
                  "load_at_start": round(load, 1), "load_at_end": round(os.getloadavg()[0], 1),
                  "imperfect_episodes": imperfect_episodes(rows)})
    return [total]


def imperfect_episodes(rows: list[dict[str, Any]]) -> list[int]:
    """Keys (scenario or layout) of the rows with a failed push, a mismatched step or a time-limit step."""
    return [r.get("layout", r.get("scenario")) for r in rows
            if r["pushes_delivered"] < r["pushes"] or r["matching_steps"] < r["observed_steps"]
            or r["time_limit_steps"]]


def _replay(scenario: Scenario, traj: Trajectory,
            log: list | None = None) -> tuple[PhysicalWorld, float, float]:
    """Drive a fresh `PhysicalWorld` through an episode's decided actions; returns it, wall and CPU seconds.

    With ``log``, every controller update's ``(physics steps, ctrl)`` is appended to it (untimed use only).
    """
    p = traj.physical
    scene = build_scene(scenario.layout, p["cell_size"])
    world = PhysicalWorld(scene, control_hz=p["control_hz"], frame_fps=p["frame_fps"])
    if log is not None:
        advance = world.advance

        def logged(nsteps: int, step_index: int) -> bool:
            log.append((nsteps, world.data.ctrl.copy()))
            return advance(nsteps, step_index)

        world.advance = logged
    t0, c0 = time.perf_counter(), time.process_time()
    cells, _, _ = observed_state(scene, world.data)
    for t, record in enumerate(traj.steps):
        tasks = tasks_for_step(scene, cells, record.actions, infeasible=p["infeasible"],
                               hold_time=p["hold_time"])
        world.execute(tasks, p["step_time_limit"], t)
        cells, _, _ = observed_state(scene, world.data)
        pose_snapshot(scene, world.data)
    _ = world.frames  # the frames' poses are made on first read: part of the loop's cost
    return world, time.perf_counter() - t0, time.process_time() - c0


def _bare(model: mujoco.MjModel, log: list) -> tuple[mujoco.MjData, float, float]:
    """Bare ``mj_step`` through logged actuator commands; returns the data, wall and CPU seconds."""
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    t0, c0 = time.perf_counter(), time.process_time()
    for nsteps, ctrl in log:
        data.ctrl[:] = ctrl
        mujoco.mj_step(model, data, nstep=nsteps)
    return data, time.perf_counter() - t0, time.process_time() - c0


def speed_rows(config: PlannerConfig, scenario_number: int = SPEED_SCENARIO, steps: int = SPEED_STEPS,
               repeats: int = SPEED_REPEATS, seed: int = 0) -> list[dict[str, Any]]:
    """The speed episode: its planning time, then loop and bare stepping side by side."""
    scenario = paper_scenario(scenario_number)
    load = os.getloadavg()[0]
    t0 = time.perf_counter()
    traj = run_physical(scenario, _settings(config, seed, steps))
    episode_wall = time.perf_counter() - t0
    sim = traj.physical["sim_time"]
    log: list = []
    world, _, _ = _replay(scenario, traj, log)
    same_run = world.frames == traj.frames  # the replay is the episode's physics, frame for frame
    loop_times, bare_times, loop_cpu, bare_cpu = [], [], [], []
    same_physics = True
    for _ in range(repeats):
        w, seconds, cpu = _replay(scenario, traj)
        loop_times.append(seconds)
        loop_cpu.append(cpu)
        data, seconds, cpu = _bare(w.model, log)
        bare_times.append(seconds)
        bare_cpu.append(cpu)
        same_physics &= bool(np.array_equal(data.qpos, w.data.qpos))
    loop, bare = min(loop_times), min(bare_times)
    ratio = float(np.median(np.array(loop_times) / np.array(bare_times)))  # pairs run back to back
    cpu_ratio = float(np.median(np.array(loop_cpu) / np.array(bare_cpu)))
    return [{"bench": "speed", "scenario": scenario_number, "steps": len(traj.steps),
             "horizon": config.horizon,
             "sim_seconds": sim, "physics_steps": world.physics_steps,
             "episode_wall_seconds": round(episode_wall, 3),
             "planning_seconds": round(planning_seconds(traj), 3),
             "episode_physics_wall_seconds": round(sum(traj.wall_seconds), 3),
             "loop_wall_seconds": round(loop, 3), "bare_wall_seconds": round(bare, 3),
             "realtime_factor": round(sim / loop, 1), "realtime_target": SPEED_TARGET,
             "realtime_ok": sim / loop >= SPEED_TARGET,
             "episode_realtime_factor": round(sim / sum(traj.wall_seconds), 1),
             "loop_over_bare": round(ratio, 3), "loop_over_bare_of_minima": round(loop / bare, 3),
             "loop_over_bare_cpu": round(cpu_ratio, 3),
             "loop_over_bare_target": LOOP_OVERHEAD_TARGET, "loop_ok": ratio <= LOOP_OVERHEAD_TARGET,
             "replay_matches_episode": bool(same_run), "bare_matches_loop": same_physics,
             "loop_times": [round(x, 3) for x in loop_times],
             "bare_times": [round(x, 3) for x in bare_times],
             "load_at_start": round(load, 1), "load_at_end": round(os.getloadavg()[0], 1)}]


PARTS = ("reliability", "random", "speed")
"""The benchmark's parts, in the order `run` runs them."""


def run(parts: tuple[str, ...] = PARTS, workers: int = DEFAULT_WORKERS, steps: int = RELIABILITY_STEPS,
        scenarios: tuple[int, ...] = RELIABILITY_SCENARIOS, layouts: int = RANDOM_LAYOUTS,
        baseline: str | None = None) -> list[dict[str, Any]]:
    """The rows of the chosen parts (module docstring); ``baseline`` defaults to $PHYSICAL_BASELINE."""
    unknown = [p for p in parts if p not in PARTS]
    if unknown:
        raise ValueError(f"unknown part(s) {unknown} (known: {list(PARTS)})")
    baseline = baseline if baseline is not None else os.environ.get("PHYSICAL_BASELINE") or None
    rows = []
    if "reliability" in parts:
        rows += episode_rows("reliability", scenarios, RELIABILITY_CONFIG, steps, workers)
        if baseline:
            rows += baseline_rows(baseline, "reliability", scenarios, steps, workers)
    if "random" in parts:
        rows += episode_rows("random", tuple(range(layouts)), RELIABILITY_CONFIG, steps, workers)
        if baseline:
            rows += baseline_rows(baseline, "random", tuple(range(layouts)), steps, workers)
    if "speed" in parts:
        rows += speed_rows(SPEED_CONFIG)
    return rows


def main(argv: list[str] | None = None) -> int:
    """Print the rows (and write them as JSON with ``--out``)."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenarios", type=int, nargs="+", default=list(RELIABILITY_SCENARIOS))
    parser.add_argument("--steps", type=int, default=RELIABILITY_STEPS)
    parser.add_argument("--layouts", type=int, default=RANDOM_LAYOUTS, help="random layouts to run")
    parser.add_argument("--workers", type=int, default=DEFAULT_WORKERS)
    parser.add_argument("--baseline", help="git ref whose code runs the reliability part again")
    parser.add_argument("--part", choices=PARTS, action="append", help="run only this part (repeatable)")
    parser.add_argument("--out", type=Path, help="write the rows here as JSON")
    args = parser.parse_args(argv)
    rows = run(tuple(args.part or PARTS), args.workers, args.steps, tuple(args.scenarios), args.layouts,
               args.baseline)
    for row in rows:
        print(json.dumps(row))
    if args.out:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(json.dumps(rows, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
