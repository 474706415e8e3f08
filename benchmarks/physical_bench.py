"""Physical episodes: push reliability, plan-vs-physics agreement, and simulation speed against bare mj_step.

What it measures (``python -m benchmarks.physical_bench [--part reliability|speed]``):

- **reliability**, on a documented subset (running all 72 scenarios physically is too slow for now):
  `RELIABILITY_SCENARIOS` (different and same physical goals, every social goal of yellow, levels 2 and 1)
  for `RELIABILITY_STEPS` steps each, in closed loop. Per scenario and in total: the share of pushes the
  discrete transition carries out whose object ends in the intended cell (target >= 97 %), and the share of
  steps whose observed state equals the discrete transition's prediction (target >= 95 %).
- **speed**, one `SPEED_STEPS`-step episode without rendering: simulated seconds per wall second of the
  physics loop (planning excluded, reported apart; target >= 20x), and that loop against bare ``mj_step`` over
  the same simulated time, side by side in one run (target: within 1.5x). The loop is timed by replaying
  the episode's decided actions through `PhysicalWorld` (bridge, controllers, frame clock and pose records,
  discretisation: everything but planning); the bare run replays the loop's logged actuator commands with
  ``mj_step`` alone, which reproduces the same physics (checked: same final ``qpos``). Loop and bare runs
  alternate, `SPEED_REPEATS` times each; ``loop_over_bare`` is the median of the back-to-back pairs'
  ratios (the machine is shared and its load drifts), ``realtime_factor`` uses the fastest loop, and
  ``episode_realtime_factor`` the episode's own physics time.
"""

from __future__ import annotations

import argparse
import json
import time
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

RELIABILITY_SCENARIOS = (1, 8, 15, 22, 29, 36, 43, 50, 57, 64)
"""Paper scenarios run for reliability: every seventh, so yellow's six social goals and both goal kinds."""
RELIABILITY_STEPS = 10
"""Discrete steps per reliability episode."""
SPEED_SCENARIO = 35
"""The speed episode's scenario (an exchange: both robots push)."""
SPEED_STEPS = 30
"""Discrete steps of the speed episode."""
SPEED_REPEATS = 5
"""Timed repetitions of the loop and of bare stepping, alternating."""
RELIABILITY_CONFIG = PlannerConfig()
"""Planner of the reliability episodes: the default horizon, as a user runs it."""
SPEED_CONFIG = PlannerConfig(horizon=4)
"""Planner of the speed episode: a short horizon, since planning is timed apart anyway."""
PUSH_TARGET = 0.97
MATCH_TARGET = 0.95
SPEED_TARGET = 20.0
LOOP_OVERHEAD_TARGET = 1.5


def planning_seconds(traj: Trajectory) -> float:
    """Wall seconds the robots spent deciding (graph building included) over an episode."""
    return sum(sum(s.seconds) + s.graph_seconds for s in traj.steps)


def _settings(config: PlannerConfig, seed: int, steps: int) -> Settings:
    return Settings(planner=config, physics=PhysicsSettings(compare_discrete=False), seed=seed, steps=steps)


def reliability_rows(config: PlannerConfig, scenarios: tuple[int, ...] = RELIABILITY_SCENARIOS,
                     steps: int = RELIABILITY_STEPS, seed: int = 0) -> list[dict[str, Any]]:
    """One row per scenario run physically, then a ``total`` row with the rates and their targets."""
    rows = []
    for number in scenarios:
        traj = run_physical(paper_scenario(number), _settings(config, seed, steps))
        tot = traj.physical_report["totals"]
        rows.append({"bench": "reliability", "scenario": number, "steps": tot["steps"],
                     "matching_steps": tot["matching_steps"], "observed_steps": tot["observed_steps"],
                     "pushes": tot["pushes"], "pushes_delivered": tot["pushes_delivered"],
                     "pushes_partial": tot["pushes_partial"], "pushes_failed": tot["pushes_failed"],
                     "held_moves": tot["held_moves"],
                     "time_limit_steps": tot["time_limit_steps"], "ended": traj.ended,
                     "divergences": traj.physical_report["divergences"],
                     "sim_seconds": traj.physical["sim_time"],
                     "physics_wall_seconds": round(sum(traj.wall_seconds), 3),
                     "planning_seconds": round(planning_seconds(traj), 3)})
    pushes = sum(r["pushes"] for r in rows)
    delivered = sum(r["pushes_delivered"] for r in rows)
    observed = sum(r["observed_steps"] for r in rows)
    matching = sum(r["matching_steps"] for r in rows)
    push_rate = delivered / pushes if pushes else None
    match_rate = matching / observed if observed else None
    rows.append({"bench": "reliability", "scenario": "total", "scenarios": list(scenarios),
                 "steps_each": steps, "horizon": config.horizon, "pushes": pushes,
                 "pushes_delivered": delivered, "push_success_rate": push_rate, "push_target": PUSH_TARGET,
                 "push_ok": push_rate is not None and push_rate >= PUSH_TARGET,
                 "observed_steps": observed, "matching_steps": matching, "match_rate": match_rate,
                 "match_target": MATCH_TARGET,
                 "match_ok": match_rate is not None and match_rate >= MATCH_TARGET,
                 "held_moves": sum(r["held_moves"] for r in rows),
                 "time_limit_steps": sum(r["time_limit_steps"] for r in rows)})
    return rows


def _replay(scenario: Scenario, traj: Trajectory, log: list | None = None) -> tuple[PhysicalWorld, float]:
    """Drive a fresh `PhysicalWorld` through an episode's decided actions; returns it and the wall seconds.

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
    t0 = time.perf_counter()
    cells, _, _ = observed_state(scene, world.data)
    for t, record in enumerate(traj.steps):
        tasks = tasks_for_step(scene, cells, record.actions, infeasible=p["infeasible"],
                               hold_time=p["hold_time"])
        world.execute(tasks, p["step_time_limit"], t)
        cells, _, _ = observed_state(scene, world.data)
        pose_snapshot(scene, world.data)
    return world, time.perf_counter() - t0


def _bare(model: mujoco.MjModel, log: list) -> tuple[mujoco.MjData, float]:
    """Bare ``mj_step`` through logged actuator commands; returns the data and the wall seconds."""
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    t0 = time.perf_counter()
    for nsteps, ctrl in log:
        data.ctrl[:] = ctrl
        mujoco.mj_step(model, data, nstep=nsteps)
    return data, time.perf_counter() - t0


def speed_rows(config: PlannerConfig, scenario_number: int = SPEED_SCENARIO, steps: int = SPEED_STEPS,
               repeats: int = SPEED_REPEATS, seed: int = 0) -> list[dict[str, Any]]:
    """The speed episode: its planning time, then loop and bare stepping side by side."""
    scenario = paper_scenario(scenario_number)
    t0 = time.perf_counter()
    traj = run_physical(scenario, _settings(config, seed, steps))
    episode_wall = time.perf_counter() - t0
    sim = traj.physical["sim_time"]
    log: list = []
    world, _ = _replay(scenario, traj, log)
    same_run = world.frames == traj.frames  # the replay is the episode's physics, frame for frame
    loop_times, bare_times = [], []
    same_physics = True
    for _ in range(repeats):
        w, seconds = _replay(scenario, traj)
        loop_times.append(seconds)
        data, seconds = _bare(w.model, log)
        bare_times.append(seconds)
        same_physics &= bool(np.array_equal(data.qpos, w.data.qpos))
    loop, bare = min(loop_times), min(bare_times)
    ratio = float(np.median(np.array(loop_times) / np.array(bare_times)))  # pairs run back to back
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
             "loop_over_bare_target": LOOP_OVERHEAD_TARGET, "loop_ok": ratio <= LOOP_OVERHEAD_TARGET,
             "replay_matches_episode": bool(same_run), "bare_matches_loop": same_physics,
             "loop_times": [round(x, 3) for x in loop_times],
             "bare_times": [round(x, 3) for x in bare_times]}]


PARTS = ("reliability", "speed")
"""The benchmark's parts, in the order `run` runs them."""


def run(reliability_config: PlannerConfig = RELIABILITY_CONFIG, speed_config: PlannerConfig = SPEED_CONFIG,
        scenarios: tuple[int, ...] = RELIABILITY_SCENARIOS, steps: int = RELIABILITY_STEPS,
        speed_steps: int = SPEED_STEPS, parts: tuple[str, ...] = PARTS) -> list[dict[str, Any]]:
    """The rows of the chosen parts: reliability per scenario and in total, then speed."""
    unknown = [p for p in parts if p not in PARTS]
    if unknown:
        raise ValueError(f"unknown part(s) {unknown} (known: {list(PARTS)})")
    rows = []
    if "reliability" in parts:
        rows += reliability_rows(reliability_config, scenarios, steps)
    if "speed" in parts:
        rows += speed_rows(speed_config, steps=speed_steps)
    return rows


def main(argv: list[str] | None = None) -> int:
    """Print the rows (and write them as JSON with ``--out``)."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--horizon", type=int, default=RELIABILITY_CONFIG.horizon,
                        help="planner horizon of the reliability episodes")
    parser.add_argument("--speed-horizon", type=int, default=SPEED_CONFIG.horizon,
                        help="planner horizon of the speed episode")
    parser.add_argument("--scenarios", type=int, nargs="+", default=list(RELIABILITY_SCENARIOS))
    parser.add_argument("--steps", type=int, default=RELIABILITY_STEPS)
    parser.add_argument("--speed-steps", type=int, default=SPEED_STEPS)
    parser.add_argument("--part", choices=PARTS, action="append", help="run only this part (repeatable)")
    parser.add_argument("--out", type=Path, help="write the rows here as JSON")
    args = parser.parse_args(argv)
    rows = run(PlannerConfig(horizon=args.horizon), PlannerConfig(horizon=args.speed_horizon),
               tuple(args.scenarios), args.steps, args.speed_steps, tuple(args.part or PARTS))
    for row in rows:
        shown = {k: v for k, v in row.items() if k != "divergences"}
        print(json.dumps(shown))
        for d in row.get("divergences", []):
            print(f"    scenario {row['scenario']} step {d['t']}: {d['entities']}")
    if args.out:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(json.dumps(rows, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
