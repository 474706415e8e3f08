"""Planner benchmarks: seconds per decision by level, fast/exact agreement and regret, freezes, the 72.

Every function takes the planner settings to measure, so a baseline and a candidate are measured
side by side in one run (``--compare``). ``python -m benchmarks.planning_bench --part NAME``.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from socialmdp.env.episode import SocialPolicy, run_episode
from socialmdp.env.grid_world import GridWorld, run_discrete
from socialmdp.env.recorders import TrajectoryRecorder
from socialmdp.planning.agent import make_agents
from socialmdp.planning.agreement import Decision, agreement_of, compare_decisions, exact_planner
from socialmdp.planning.nested import NestedPlanner, PlannerConfig
from socialmdp.planning.regret import decision_row, regret_of, state_label
from socialmdp.planning.shared import sharing
from socialmdp.rewards import SOCIAL_GOALS, AgentType, PhysicalGoal, object_goals
from socialmdp.scenarios import PAPER_STEP_CAP, Scenario, paper_scenario, paper_scenarios
from socialmdp.settings import Settings
from socialmdp.world import builtin_layout
from socialmdp.world.arrangements import template_arrangement
from socialmdp.world.freezes import DEFAULT_K, longest_standstill
from socialmdp.world.layout import AGENTS
from socialmdp.world.random_layouts import random_layout
from socialmdp.world.transition import step

AGREEMENT_WORLDS = ("small5", "corridor6")
REPO = Path(__file__).resolve().parents[1]
LEVEL_SETTINGS = ((2, 1), (2, 2))


def decision_rows(config: PlannerConfig = PlannerConfig(), steps: int = 8,
                  levels: tuple[int, ...] = (0, 1, 2, 3, 4)) -> list[dict[str, Any]]:
    """Seconds per yellow decision (graph build included) along scenario 35, per level, red at level 1:
    wall clock (``*_s``) and this process's CPU time (``*_cpu_s``, which a shared machine's load changes
    least)."""
    scenario = paper_scenario(35)
    rows = []
    for level in levels:
        agents = make_agents(scenario.layout, scenario.yellow, scenario.red, (level, 1), config)
        cells = scenario.layout.initial_cells()
        seconds, cpu, states = [], [], []
        for _ in range(steps):
            t0, c0 = time.perf_counter(), time.process_time()
            planner = NestedPlanner(scenario.layout, cells, config)
            a_y = agents[0].act(planner)
            seconds.append(time.perf_counter() - t0)
            cpu.append(time.process_time() - c0)
            states.append(planner.graph.n_states)
            a_r = agents[1].act(planner)
            agents[0].observe(a_r)
            agents[1].observe(a_y)
            cells = step(scenario.layout, cells, (a_y, a_r))
        rows.append({"level": level, "decisions": steps, "median_s": statistics.median(seconds),
                     "max_s": max(seconds), "first_s": seconds[0], "median_cpu_s": statistics.median(cpu),
                     "max_cpu_s": max(cpu), "graph_states_max": max(states),
                     "peak_rss_mib": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024})
    return rows


def agreement_pairs(goal_y, goal_r) -> tuple[list[tuple[AgentType, AgentType]], list[tuple[int, int]]]:
    """Every social goal on each robot in turn, the social robot at level 2 and the other neutral at 1."""
    pairs, levels = [(AgentType(goal_y), AgentType(goal_r))], [(2, 1)]
    for x in SOCIAL_GOALS[1:]:                               # alternating, so a partial run covers both
        pairs += [(AgentType(goal_y, x), AgentType(goal_r)), (AgentType(goal_y), AgentType(goal_r, x))]
        levels += [(2, 1), (1, 2)]
    return pairs, levels


def compared_rows(configs: dict[str, PlannerConfig], steps: int = 5,
                  worlds: tuple[str, ...] = AGREEMENT_WORLDS, log=None,
                  pairings: tuple[str, ...] = ("same", "opposed")):
    """The fast decisions of the agreement episodes with the exact Q of each (`compare_decisions`), per
    world, pairing and planner: yields ``(world, pairing, planner, layout, decisions per episode, seconds)``.

    Pairings (each world has one object): ``same`` gives both robots the same goal (as scenarios
    37-72 do), ``opposed`` sends the object to different landmarks (a tug of war). Each pairing
    runs `agreement_pairs`: 11 episodes of ``steps`` steps, both robots' decisions compared.
    ``log``, if given, is called with a line per episode (progress of a long run).
    """
    exacts: dict[str, NestedPlanner] = {}
    for name, layout, pairing, pairs, levels in agreement_episodes(worlds, pairings):
        if name not in exacts:
            exacts[name] = exact_planner(layout)
        parts: dict[str, list[list[Decision]]] = {label: [] for label in configs}
        seconds = dict.fromkeys(configs, 0.0)
        for pair, lv in zip(pairs, levels):
            for label, config in configs.items():          # interleaved: partial runs stay paired
                t0 = time.perf_counter()
                decided = compare_decisions(layout, [pair], lv, steps, config, exact=exacts[name])
                parts[label].append(decided)
                seconds[label] += time.perf_counter() - t0
                if log is not None:
                    misses = [(d.t, d.robot, d.fast_action, round(d.regret, 4)) for d in decided
                              if not d.optimal]
                    log(f"{name} {pairing} {label} {pair[0].social.value}/{pair[1].social.value} "
                        f"{sum(d.optimal for d in decided)}/{len(decided)} regrets {misses}")
        for label in configs:
            yield name, pairing, label, layout, parts[label], seconds[label]


def agreement_episodes(worlds: tuple[str, ...], pairings: tuple[str, ...]):
    """The agreement and regret benchmarks' episodes: per world (its one object) and pairing, ``same`` (both
    robots send it to one landmark) or ``opposed`` (to different ones), yields ``(world, layout, pairing,
    type pairs, levels)`` of `agreement_pairs`."""
    for name in worlds:
        layout = builtin_layout(name)
        goals = object_goals(layout)
        for pairing, red_goal in (("same", goals[0]), ("opposed", goals[1])):
            if pairing in pairings:
                yield (name, layout, pairing, *agreement_pairs(goals[0], red_goal))


def agreement_rows(configs: dict[str, PlannerConfig], steps: int = 5,
                   worlds: tuple[str, ...] = AGREEMENT_WORLDS, log=None,
                   pairings: tuple[str, ...] = ("same", "opposed")) -> list[dict[str, Any]]:
    """Share of decisions where the fast action is exact-optimal, per world, pairing and planner, on the
    episodes of `compared_rows`."""
    compared = compared_rows(configs, steps, worlds, log, pairings)
    return [{"world": name, "pairing": pairing, "planner": label,
             **_agreement_summary([agreement_of(d) for d in parts]), "seconds": seconds}
            for name, pairing, label, _, parts, seconds in compared]


def regret_rows(configs: dict[str, PlannerConfig], steps: int = 5,
                worlds: tuple[str, ...] = AGREEMENT_WORLDS, log=None,
                pairings: tuple[str, ...] = ("same", "opposed"), worst: int = 3) -> list[dict[str, Any]]:
    """The exact solver's regret of the fast decisions (`socialmdp.planning.regret`), in moves, per world,
    pairing and planner, on the episodes of `compared_rows`, agreement beside it.

    Each row: ``decisions``, ``agreement`` (= the share of zero regret), ``mean_regret``, ``below_1_move``
    (the share of decisions with regret < 1 move), ``costly`` (decisions with regret >= 1 move),
    ``max_regret``, ``costly_by_social`` (of the deciding robot's social goal), ``seconds``, and ``worst``:
    the ``worst`` costliest decisions (`regret.decision_row`: episode, step, robot, state, actions, values),
    ``episode_regret``: each episode's mean regret, for `regret_sign_test`.
    """
    rows = []
    for name, pairing, label, layout, parts, seconds in compared_rows(configs, steps, worlds, log, pairings):
        decisions = [replace(d, pair=i) for i, part in enumerate(parts) for d in part]   # episode i
        move_cost = configs[label].params.move_cost
        result = regret_of(decisions, move_cost, worst)
        rows.append({"world": name, "pairing": pairing, "planner": label, "decisions": result.decisions,
                     "agreement": result.zero, "mean_regret": result.mean, "below_1_move": result.below_one,
                     "costly": sum(k for k, _ in result.by_social.values()), "max_regret": result.max,
                     "costly_by_social": {k: f"{a}/{b}" for k, (a, b) in result.by_social.items()},
                     "seconds": seconds,
                     "worst": [decision_row(layout, result, d) for d in result.worst],
                     "episode_regret": [regret_of(part, move_cost).mean for part in parts]})
    return rows


def regret_sign_test(rows: list[dict[str, Any]], base: str, candidate: str) -> dict[str, Any]:
    """Episode by episode over every row both planners ran (`regret_rows`, whose episodes start alike): wins
    (the candidate's mean regret lower, by more than 1e-9), losses (higher), a two-sided sign test."""
    from scipy.stats import binomtest

    by = {(r["world"], r["pairing"], r["planner"]): r["episode_regret"] for r in rows}
    pairs = [(a, b) for (w, g, p), a in by.items() if p == candidate and (w, g, base) in by
             for a, b in zip(a, by[(w, g, base)], strict=True)]
    wins = sum(a < b - 1e-9 for a, b in pairs)
    losses = sum(a > b + 1e-9 for a, b in pairs)
    return {"base": base, "candidate": candidate, "episodes": len(pairs), "wins": wins, "losses": losses,
            "p": float(binomtest(wins, wins + losses).pvalue) if wins + losses else 1.0}


def plot_regret(rows: list[dict[str, Any]], path: str) -> str:
    """Mean regret per row (world, pairing), one bar per planner on a log scale, each bar labelled with its
    share of decisions below one move, and issue 28's target (0.05 moves) as a line (PNG)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from socialmdp.atomic import atomic_write

    rows = [r for r in rows if "world" in r]
    groups = list(dict.fromkeys((r["world"], r["pairing"]) for r in rows))
    planners = list(dict.fromkeys(r["planner"] for r in rows))
    width = 0.8 / max(len(planners), 1)
    fig, ax = plt.subplots(figsize=(1.6 + 1.9 * len(groups), 4.2))
    for j, planner in enumerate(planners):
        found = {(r["world"], r["pairing"]): r for r in rows if r["planner"] == planner}
        xs = [i + (j - (len(planners) - 1) / 2) * width for i, g in enumerate(groups) if g in found]
        ys = [max(found[g]["mean_regret"], 1e-3) for g in groups if g in found]
        bars = ax.bar(xs, ys, width, label=planner)
        for bar, g in zip(bars, [g for g in groups if g in found], strict=True):
            ax.text(bar.get_x() + bar.get_width() / 2, bar.get_height() * 1.1,
                    f"{found[g]['below_1_move']:.2f}", ha="center", va="bottom", fontsize=6, rotation=90)
    ax.axhline(0.05, color="black", linestyle="--", linewidth=0.8, label="target (0.05)")
    ax.set_yscale("log")
    ax.set_ylim(top=4 * max([r["mean_regret"] for r in rows] + [0.05]))     # room for the labels
    ax.set_xticks(range(len(groups)), [f"{w}\n{p}" for w, p in groups])
    ax.set_ylabel("mean regret (moves a decision)")
    ax.set_title("The exact solver's regret of the fast decisions (labels: share below one move)", fontsize=9)
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    out = atomic_write(path, lambda p: fig.savefig(p, dpi=110, format="png"))
    plt.close(fig)
    return str(out)


def exact_freeze_rows(worlds: tuple[str, ...] = AGREEMENT_WORLDS, steps: int = 30, log=None,
                      pairings: tuple[str, ...] = ("same", "opposed")) -> list[dict[str, Any]]:
    """The freezes of the regret benchmark's episodes (`agreement_pairs`, until the work is over or ``steps``)
    under the fast planner and under the exact solver, the same settings otherwise: one row per episode
    and solver (`_freeze_record`, with the world, pairing, solver, both social goals and each freeze's
    robot's social goal), so that a freeze can be told the model's (it happens under the exact solver) or
    the planner's (under the fast one alone)."""
    rows = []
    for name, layout, pairing, pairs, levels in agreement_episodes(worlds, pairings):
        for (yellow, red), lv in zip(pairs, levels):
            socials = (yellow.social.value, red.social.value)
            label = f"{name} {pairing} {'/'.join(socials)}"
            scenario = Scenario(0, label, layout, yellow, red, lv, steps, until_done=True)
            for solver in ("fast", "exact"):
                t0 = time.perf_counter()
                traj = run_discrete(scenario, PlannerConfig(solver=solver), seed=0)
                states = np.array([s.cells for s in traj.steps] + [traj.final_cells])
                record = _freeze_record(scenario, traj.freezes, states)
                for f in record["freeze_runs"]:
                    f["social"] = socials[AGENTS.index(f["robot"])]
                row = {"world": name, "pairing": pairing, "solver": solver, "socials": "/".join(socials),
                       **record, "seconds": time.perf_counter() - t0}
                rows.append(row)
                if log is not None:
                    runs = [(f["robot"], f["start"], f["length"], f["kind"]) for f in row["freeze_runs"]]
                    log(f"{label} {solver}: {row['steps']} steps, freezes {row['freezes']} {runs}, "
                        f"blocking {row['blocking']}, {row['seconds']:.0f} s")
    return rows


def _agreement_summary(parts: list) -> dict[str, Any]:
    """Totals of several `AgreementResult`: rate, decisions, per robot, per social goal."""
    m = sum(p.matches for p in parts)
    n = sum(p.decisions for p in parts)
    robots = [(sum(p.by_robot[k][0] for p in parts), sum(p.by_robot[k][1] for p in parts)) for k in (0, 1)]
    social: dict[str, list[int]] = {}
    for p in parts:
        for k, (a, b) in p.by_social.items():
            acc = social.setdefault(k, [0, 0])
            acc[0] += a
            acc[1] += b
    return {"agreement": m / max(n, 1), "decisions": n, "yellow": "{}/{}".format(*robots[0]),
            "red": "{}/{}".format(*robots[1]), "by_social": {k: f"{a}/{b}" for k, (a, b) in social.items()}}


@dataclass
class CpuTimed(SocialPolicy):
    """A `SocialPolicy` whose decisions' CPU seconds are kept (``cpu``): the step's shared planner (graph,
    values beyond the search; built by the first robot to ask, counted for each robot) and its choice."""

    cpu: list[float] = field(default_factory=list)

    def act(self, situation) -> int:
        c0 = time.process_time()
        situation.planner(self.agent.config)
        c1 = time.process_time()
        built = situation.__dict__.setdefault("graph_cpu", c1 - c0)
        action = super().act(situation)
        self.cpu.append(built + time.process_time() - c1)
        return action


def _timed_episode(scenario: Scenario, config: PlannerConfig, k: int = DEFAULT_K
                   ) -> tuple[Any, float, float, tuple[list[float], list[float]]]:
    """One discrete episode with a trajectory record: ``(trajectory, wall seconds, CPU seconds, each
    robot's CPU seconds per decision)``."""
    t0, c0 = time.perf_counter(), time.process_time()
    recorder = TrajectoryRecorder(freeze_k=k)
    robots = make_agents(scenario.layout, scenario.yellow, scenario.red, scenario.levels, config)
    agents = [CpuTimed(a) for a in robots]
    run_episode(scenario, agents, GridWorld(scenario, Settings(planner=config)), (recorder,))
    return recorder.trajectory, time.perf_counter() - t0, time.process_time() - c0, (agents[0].cpu,
                                                                                     agents[1].cpu)


def _episode(job: tuple[Scenario, PlannerConfig, int]) -> dict[str, Any]:
    scenario, config, k = job
    traj, seconds, process, cpu = _timed_episode(scenario, config, k)
    decisions = [max(s.seconds) + s.graph_seconds for s in traj.steps]
    level2 = [r for r in (0, 1) if scenario.levels[r] == 2]
    states = np.array([s.cells for s in traj.steps] + [traj.final_cells])
    return {**_freeze_record(scenario, traj.freezes, states), "seconds": seconds, "process_s": process,
            "max_decision_s": max(decisions),
            "level2_s": [s.seconds[r] + s.graph_seconds for s in traj.steps for r in level2],
            "level2_cpu_s": [x for r in level2 for x in cpu[r]],
            "first_level2_cpu_s": [cpu[r][0] for r in level2],
            "rss_mib": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}


def _freeze_record(scenario: Scenario, found: list, states: np.ndarray) -> dict[str, Any]:
    """What `_freeze_row` counts of one episode: its freezes ``found`` (`world.freezes.Freeze`, blocking
    among them, counted apart), its steps and its longest standstill, from its states ``[T + 1, E]``."""
    freezes = [f for f in found if not f.blocking]
    return {"name": scenario.name, "levels": scenario.levels, "freezes": len(freezes),
            "frozen_steps": sum(f.length for f in freezes),
            "cycles": sum(f.kind == "cycle" for f in freezes),
            "blocking": sum(f.blocking for f in found), "steps": len(states) - 1,
            "standstill": longest_standstill(states),
            "freeze_runs": [{**f.to_dict(), "state": state_label(scenario.layout, tuple(states[f.start]))}
                            for f in freezes]}


def published_rows(k: int = DEFAULT_K) -> list[dict[str, Any]]:
    """The freeze rows of the paper's own published runs (the odd half, `inference.experiments.
    paper_videos`), one per yellow level, measured as ours are: what issue 28's definition counts in the
    videos the paper's model made."""
    from socialmdp.inference.experiments.paper_videos import (
        cells_of,
        paper_freezes,
        paper_trajectories,
        parse_run_key,
        run_scenario,
    )

    per: dict[int, list[dict[str, Any]]] = {}
    for key, states in sorted(paper_trajectories().items(), key=lambda kv: parse_run_key(kv[0])):
        scenario = run_scenario(key)
        per.setdefault(scenario.levels[0], []).append(
            _freeze_record(scenario, paper_freezes(key, k), cells_of(scenario.layout, states)))
    return [{"episodes": f"the paper's published runs, yellow level {level}", "planner": "the paper's",
             **_freeze_counts(runs)} for level, runs in sorted(per.items())]


def _freeze_counts(per: list[dict[str, Any]]) -> dict[str, Any]:
    """The counts of a set of episodes' `_freeze_record`s; ``worst``: every freeze, the longest first."""
    frozen = [p["name"] for p in per if p["freezes"]]
    runs = [{"episode": p["name"], "levels": "/".join(map(str, p["levels"])), **f}
            for p in per for f in p.get("freeze_runs", [])]
    return {"n": len(per), "frozen_episodes": len(frozen),
            "frozen_steps": sum(p["frozen_steps"] for p in per),
            "cycle_episodes": sum(1 for p in per if p.get("cycles")),
            "blocking_episodes": sum(1 for p in per if p.get("blocking")),
            "standstill_episodes": sum(1 for p in per if p.get("standstill", 0) >= DEFAULT_K),
            "longest_standstill": max((p.get("standstill", 0) for p in per), default=0),
            "examples": ", ".join(frozen[:4]) or "-", "worst": sorted(runs, key=lambda f: -f["length"])}


def run_episodes(scenarios: list[Scenario], configs: dict[str, PlannerConfig], workers: int = 2,
                 k: int = DEFAULT_K, log=None, shared: bool = False) -> dict[str, list[dict[str, Any]]]:
    """Each scenario under each planner (interleaved, so partial runs stay paired) on ``workers``
    processes; per planner, per-episode freezes and seconds. ``log`` gets a line per episode.

    With ``shared`` the episodes of one layout run one after the other in one process, sharing their
    planners (`socialmdp.planning.shared`: the same trajectories, fewer solves; their seconds are then
    not a decision's alone, and `_freeze_row` leaves them out)."""
    jobs = [(s, config, k) for s in scenarios for config in configs.values()]
    labels = [label for _ in scenarios for label in configs]
    groups: dict[Any, list[int]] = {}
    for i, (s, config, _) in enumerate(jobs):
        groups.setdefault((s.layout, config) if shared else i, []).append(i)
    out: dict[str, list[dict[str, Any]]] = {label: [] for label in configs}
    with ProcessPoolExecutor(max_workers=workers) as pool:
        for members, results in zip(groups.values(), pool.map(_episodes, [[jobs[i] for i in m]
                                                                           for m in groups.values()],
                                                               [shared] * len(groups))):
            for i, result in zip(members, results):
                out[labels[i]].append({**result, "shared": shared})
                if log is not None:
                    log(f"{labels[i]} {result}")
    return out


def _episodes(jobs: list[tuple[Scenario, PlannerConfig, int]], shared: bool) -> list[dict[str, Any]]:
    """`_episode` of each job in turn, in one `sharing` block when ``shared``."""
    with sharing() if shared else contextlib.nullcontext():
        return [_episode(job) for job in jobs]


def _trajectory(job: tuple[Scenario, PlannerConfig]) -> dict[str, Any]:
    """One episode's trajectory JSON (`Trajectory.to_dict` without timings), with its CPU and wall seconds."""
    scenario, config = job
    traj, seconds, process, _ = _timed_episode(scenario, config)
    return {"name": scenario.name, "levels": list(scenario.levels), "cpu_s": process,
            "seconds": seconds, "trajectory": traj.to_dict(timings=False)}


def trajectory_runs(config: PlannerConfig = PlannerConfig(), levels: tuple[int, int] = (2, 2),
                    steps: int = 30, workers: int = 1, numbers: tuple[int, ...] | None = None,
                    log=None) -> list[dict[str, Any]]:
    """The 72 scenarios' (or ``numbers``') trajectories at ``levels``, seed 0 (`compare_trajectories`)."""
    jobs = [(replace(s.with_levels(*levels), steps=steps), config) for s in paper_scenarios()
            if numbers is None or s.number in numbers]
    out = []
    with ProcessPoolExecutor(max_workers=workers) as pool:
        for result in pool.map(_trajectory, jobs):
            out.append(result)
            if log is not None:
                log(f"{result['name']} cpu {result['cpu_s']:.1f} s")
    return out


def discrete(trajectory: dict[str, Any]) -> list:
    """The discrete part of a trajectory JSON: each step's cells and actions, and the final cells."""
    return [[(s["cells"], s["actions"]) for s in trajectory["steps"]], trajectory["final_cells"]]


def compare_trajectories(base: list[dict[str, Any]], new: list[dict[str, Any]]) -> dict[str, Any]:
    """Runs of `trajectory_runs` side by side, scenario by scenario (matched by name and levels).

    Returns:
        ``scenarios`` compared, ``discrete_identical`` (same cells and actions at every step),
        ``json_identical`` (the whole JSON equal, beliefs to the last digit), ``differ`` (the names whose
        discrete trajectories differ), ``missing`` (in one run only), and each run's CPU seconds.
    """
    base, new = json.loads(json.dumps(base)), json.loads(json.dumps(new))   # as read back from files
    index = {(r["name"], tuple(r["levels"])): r for r in base}
    pairs = [(index[key], r) for r in new if (key := (r["name"], tuple(r["levels"]))) in index]
    differ = [b["name"] for b, n in pairs if discrete(b["trajectory"]) != discrete(n["trajectory"])]
    steps = max(sum(len(n["trajectory"]["steps"]) for _, n in pairs), 1)
    cpu_base, cpu_new = sum(b["cpu_s"] for b, _ in pairs), sum(n["cpu_s"] for _, n in pairs)
    return {"scenarios": len(pairs), "discrete_identical": len(pairs) - len(differ),
            "json_identical": sum(b["trajectory"] == n["trajectory"] for b, n in pairs),
            "differ": ", ".join(differ) or "-", "missing": len(base) + len(new) - 2 * len(pairs),
            "cpu_s_base": cpu_base, "cpu_s_new": cpu_new, "cpu_ms_per_step_base": 1000 * cpu_base / steps,
            "cpu_ms_per_step_new": 1000 * cpu_new / steps}


def baseline_trajectory_runs(ref: str, levels: tuple[int, int] = (2, 2), workers: int = 1,
                             numbers: tuple[int, ...] | None = None, planner: str = "default") -> list[dict]:
    """`trajectory_runs` with commit ``ref``'s ``socialmdp`` (this benchmark, run on that code).

    The commit is extracted with ``git archive`` into a temporary folder that goes first on the
    path of a subprocess running this file; the planner ``planner`` is this benchmark's candidate.
    """
    with tempfile.TemporaryDirectory(prefix="planning_baseline_") as tmp:
        archive = subprocess.run(["git", "-C", str(REPO), "archive", ref, "socialmdp"], check=True,
                                 capture_output=True)
        subprocess.run(["tar", "-x", "-C", tmp], input=archive.stdout, check=True)
        out = Path(tmp) / "runs.json"
        cmd = [sys.executable, str(Path(__file__).resolve()), "--part", "trajectories", "--planners", planner,
               "--levels", "/".join(map(str, levels)), "--workers", str(workers), "--runs", str(out)]
        if numbers:
            cmd += ["--numbers", ",".join(map(str, numbers))]
        subprocess.run(cmd, check=True, cwd=tmp, env=dict(os.environ, PYTHONPATH=tmp),
                       stdout=subprocess.DEVNULL)
        return json.loads(out.read_text())


def random_scenarios(n_layouts: int = 50, seed: int = 0, steps: int = 30) -> list[Scenario]:
    """Random layouts x the six social goals of yellow (level 2) against a neutral red (level 1).

    On layout ``i`` both goals are drawn from its own generator: any object to any landmark,
    the same goal for both robots with probability 1/2 (as in the 72 scenarios).
    """
    out = []
    for i in range(n_layouts):
        layout = random_layout(seed, i)
        goals = object_goals(layout)
        rng = np.random.default_rng([seed, i, 1])
        g_y = goals[rng.integers(len(goals))]
        g_r = g_y if rng.random() < 0.5 else goals[rng.integers(len(goals))]
        for x in SOCIAL_GOALS:
            out.append(Scenario(0, f"{layout.name}/{x.value}", layout, AgentType(g_y, x), AgentType(g_r),
                                (2, 1), steps))
    return out


def freeze_rows(configs: dict[str, PlannerConfig], n_layouts: int = 50, workers: int = 2,
                steps: int = 30, level_settings: tuple[tuple[int, int], ...] = LEVEL_SETTINGS,
                log=None, numbers: tuple[int, ...] | None = None) -> list[dict[str, Any]]:
    """Freezes (`world.freezes`, k = 5) on the 72 scenarios at each level setting and on random layouts
    (in all, and by `pairing` of the two robots' goals): episodes with a freeze (waits, paces, cycles; the
    steps they last), with a cycle among them, and with blocking (a wait for a conflicter, competitor or
    coercer), counted apart.

    Per set and planner: ``cpu_s`` sums the episodes' seconds (wall clock inside each worker),
    ``wall_s_all_planners`` is the set's wall time with every planner interleaved on ``workers``
    processes, and
    ``process_ms_per_step`` is the workers' CPU time per episode step (both robots' choices, graph
    included), which a shared machine's load changes least.
    """
    chosen = [s for s in paper_scenarios() if numbers is None or s.number in numbers]
    sets = {f"{len(chosen)} scenarios, levels {a}/{b}":
            [replace(s.with_levels(a, b), steps=steps) for s in chosen] for a, b in level_settings}
    random_set = f"{n_layouts} random layouts x 6 social goals"
    if n_layouts:
        sets[random_set] = random_scenarios(n_layouts, steps=steps)
    return set_rows(configs, sets, workers, log, split=(random_set,))


def set_rows(configs: dict[str, PlannerConfig], sets: dict[str, list[Scenario]], workers: int = 2,
             log=None, split: tuple[str, ...] = (), shared: bool = False) -> list[dict[str, Any]]:
    """`_freeze_row` of each set of episodes under each planner (the sets named in ``split`` also by
    `pairing`), each set run on ``workers`` processes with every planner interleaved (`run_episodes`,
    ``shared`` as there)."""
    rows = []
    for set_name, scenarios in sets.items():
        t0, load = time.perf_counter(), os.getloadavg()[0]
        per_planner = run_episodes(scenarios, configs, workers, log=log, shared=shared)
        wall = time.perf_counter() - t0
        run = {"wall_s_all_planners": wall, "workers": workers, "load_at_start": round(load, 1),
               "load_at_end": round(os.getloadavg()[0], 1)}
        classes = [("", scenarios)]
        if set_name in split:
            classes += [(f": {kind}", [s for s in scenarios if pairing(s) == kind]) for kind in PAIRINGS]
        for label, per in per_planner.items():
            by_name = {p["name"]: p for p in per}
            for suffix, members in classes:
                part = [by_name[s.name] for s in members if s.name in by_name]
                if part:
                    rows.append(_freeze_row(f"{set_name}{suffix}", label, part, run))
    return rows


TEMPLATE_GOALS = ("tree", "construction_site")
"""The landmarks whose goals the template set draws (`template_scenarios`)."""


def template_scenarios(n_arrangements: int = 50, seed: int = 0, first: int = 0) -> list[Scenario]:
    """Template arrangements ``first .. first + n_arrangements - 1`` (`world.arrangements`) x yellow's six
    social goals against a neutral red, both at level 2, each run until the work is over (at most
    `PAPER_STEP_CAP` steps).

    On arrangement ``i`` the goals come from its own generator (docs/research/
    2026-12-23-issue28-paper-world-measures.md): yellow's landmark goal with probability 1/2 each, red's
    the same with probability 1/2, else the other (as the 72 split 36 same, 36 different).
    """
    out = []
    for i in range(first, first + n_arrangements):
        layout = template_arrangement(seed, i)
        rng = np.random.default_rng([seed, i, 1])
        y = int(rng.integers(len(TEMPLATE_GOALS)))
        r = y if rng.random() < 0.5 else 1 - y
        g_y, g_r = (PhysicalGoal.of_landmark(TEMPLATE_GOALS[k]) for k in (y, r))
        for x in SOCIAL_GOALS:
            out.append(Scenario(0, f"{layout.name}/{x.value}", layout, AgentType(g_y, x), AgentType(g_r),
                                (2, 2), PAPER_STEP_CAP, until_done=True))
    return out


def paper_sets(n_arrangements: int = 50, yellow_levels: tuple[int, ...] = (1, 2),
               numbers: tuple[int, ...] | None = None, first: int = 0) -> dict[str, list[Scenario]]:
    """The paper's world's sets of episodes: the 72 (or ``numbers``) at each of yellow's levels, red at
    level 2, and `template_scenarios` from arrangement ``first`` (none when ``n_arrangements`` is 0)."""
    chosen = [s for s in paper_scenarios() if numbers is None or s.number in numbers]
    sets = {f"{len(chosen)} scenarios, yellow level {lv}": [s.with_levels(yellow=lv) for s in chosen]
            for lv in yellow_levels}
    if n_arrangements:
        which = "" if first == 0 else f" ({first}-{first + n_arrangements - 1})"
        sets[f"{n_arrangements} template arrangements{which} x 6 social goals"] = \
            template_scenarios(n_arrangements, first=first)
    return sets


def paper_freeze_rows(configs: dict[str, PlannerConfig], n_arrangements: int = 50, workers: int = 2,
                      yellow_levels: tuple[int, ...] = (1, 2), numbers: tuple[int, ...] | None = None,
                      log=None, shared: bool = False, first: int = 0) -> list[dict[str, Any]]:
    """`set_rows` of `paper_sets`: freezes, cycles, blocking and level-2 decision times (not with
    ``shared``, `run_episodes`) on the paper's world."""
    return set_rows(configs, paper_sets(n_arrangements, yellow_levels, numbers, first), workers, log,
                    shared=shared)


PAIRINGS = ("the same goal", "different objects and landmarks", "different objects, one landmark",
            "one object, two landmarks")
"""How two robots' physical goals relate. The 72 hold the first two only (different goals there are the
axe and the log to different landmarks); random scenarios draw all four, and in the last two the goals
contend for one landmark cell or one object."""


def pairing(scenario: Scenario) -> str:
    """Which of `PAIRINGS` a scenario's two goals are."""
    gy, gr = scenario.yellow.goal, scenario.red.goal
    if gy == gr:
        return PAIRINGS[0]
    if set(gy.objects) & set(gr.objects):
        return PAIRINGS[3]
    return PAIRINGS[2] if gy.landmark == gr.landmark else PAIRINGS[1]


def _freeze_row(name: str, label: str, per: list[dict[str, Any]], run: dict[str, Any]) -> dict[str, Any]:
    """One row of `freeze_rows`: the episodes ``per`` of one set (or one pairing of it) under one planner;
    with the episodes' level-2 decisions (`_episode`), their seconds and the workers' peak RSS, and
    ``worst``: every freeze, the longest first."""
    counts = _freeze_counts(per)
    worst = counts.pop("worst")
    examples = counts.pop("examples")
    row = {"episodes": name, "planner": label, **counts,
           "cpu_s": sum(p["seconds"] for p in per), "wall_s_all_planners": run["wall_s_all_planners"],
           "process_ms_per_step":
               1000 * sum(p["process_s"] for p in per) / max(sum(p["steps"] for p in per), 1),
           "workers": run["workers"], "load_at_start": run["load_at_start"],
           "load_at_end": run["load_at_end"],
           "max_decision_s": max(p["max_decision_s"] for p in per), "examples": examples}
    level2 = [x for p in per for x in p.get("level2_s", [])]
    if level2 and not any(p.get("shared") for p in per):
        cpu = [x for p in per for x in p["level2_cpu_s"]]
        row |= {"level2_decisions": len(level2), "level2_median_s": statistics.median(level2),
                "level2_max_s": max(level2), "level2_median_cpu_s": statistics.median(cpu),
                "level2_p90_cpu_s": float(np.quantile(cpu, 0.9)), "level2_max_cpu_s": max(cpu),
                "level2_first_max_cpu_s": max(x for p in per for x in p["first_level2_cpu_s"]),
                "peak_rss_mib": max(p["rss_mib"] for p in per)}
    if worst or "freeze_runs" in per[0]:
        row["worst"] = worst
    return row


BASELINE = {"leaf_obstacles": False, "noop_margin": 0.0, "inert_hazard": 0.0}
"""The planner before issue 10: lone values that walk through the other objects, plain argmax."""
CANDIDATE_OPTIONS: dict[str, dict] = {
    "baseline": BASELINE, "no_inert": {"inert_hazard": 0.0}, "default": {},
    "robot_obstacle": {"leaf_robot_obstacle": True, "inert_hazard": 0.0},
    "rollout": {"leaf_rollout": 30}, "rollout_contested": {"leaf_rollout": 30, "rollout_contested": True},
    "qmdp": {"mixture": "qmdp"}, "lookahead": {"mixture": "lookahead"},
    "lookahead_shared": {"mixture": "lookahead_shared"}}
"""Each candidate planner as its `PlannerConfig` options (``candidate(name)`` builds it). ``no_inert``: the
default before the belief that the other has stopped (docs/research/2026-12-16-issue10-waiting.md);
``robot_obstacle``: the
option measured against that default; ``rollout``: 30 joint steps beyond the search before the lone values,
``rollout_contested`` only where the two goals contend (docs/research/2026-12-16-issue10-search.md);
``qmdp``: one value function per type (docs/research/2026-12-16-partner-models.md); ``lookahead``:
two steps in belief space before those values, ``lookahead_shared`` before the shared mixture's
(docs/research/2026-12-16-partner-models.md).
Kept as options, so that a ``--baseline`` run on an older commit's package builds only the planner it runs:
options that commit lacks do not stop it from importing this file."""


def candidate(name: str) -> PlannerConfig:
    """The candidate planner ``name``: one of `CANDIDATE_OPTIONS`, or a reading of `socialmdp.readings`
    (docs/READINGS.md; a ``--baseline`` commit before issue 29 has no readings, only the options);
    ValueError naming the known ones."""
    if name in CANDIDATE_OPTIONS:
        return PlannerConfig(**CANDIDATE_OPTIONS[name])
    try:
        from socialmdp.readings import READINGS  # imported here: older commits' packages lack it
    except ImportError:
        READINGS = {}
    if name in READINGS:
        return READINGS[name].config()
    raise ValueError(f"unknown planner {name!r}; known: {', '.join([*CANDIDATE_OPTIONS, *READINGS])}")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--part", choices=("decisions", "agreement", "regret", "freezes", "paper",
                                           "trajectories", "exact-freezes"),
                        default="decisions")
    parser.add_argument("--layouts", type=int, default=50, help="random layouts in --part freezes, template "
                        "arrangements in --part paper")
    parser.add_argument("--first-layout", type=int, default=0, help="--part paper: the first template "
                        "arrangement")
    parser.add_argument("--yellow-levels", default="1,2", help="--part paper: yellow's levels on the 72 "
                        "(empty: none)")
    parser.add_argument("--steps", type=int, default=5, help="agreement and regret episode length")
    parser.add_argument("--worlds", default=",".join(AGREEMENT_WORLDS))
    parser.add_argument("--pairings", default="same,opposed")
    parser.add_argument("--levels", default="2/1,2/2", help="level settings of the 72 in --part freezes")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--shared", action="store_true", help="--part paper: the episodes of one layout "
                        "share their planners in one process (same trajectories; no decision seconds)")
    parser.add_argument("--published", action="store_true", help="--part paper: first the rows of the "
                        "paper's own published runs, measured the same way")
    parser.add_argument("--numbers", help="only these scenarios in --part freezes, e.g. 4,6,35")
    parser.add_argument("--planners", help="which of " + ", ".join(CANDIDATE_OPTIONS) + ", or readings "
                        "(docs/READINGS.md) (default: all options; "
                        "--part trajectories: one, default)")
    parser.add_argument("--json", help="also write the rows to this file")
    parser.add_argument("--plot", help="--part regret: also draw the rows' mean regret to this PNG")
    parser.add_argument("--runs", help="--part trajectories: write the runs (trajectories, CPU seconds) here")
    parser.add_argument("--against", help="--part trajectories: compare with the runs in this file")
    parser.add_argument("--baseline", help="--part trajectories: git ref whose socialmdp runs the same "
                        "scenarios first, to compare with")
    args = parser.parse_args(argv)
    names = args.planners or (",".join(CANDIDATE_OPTIONS) if args.part != "trajectories" else "default")
    configs = {name: candidate(name) for name in names.split(",")}
    settings = tuple(tuple(int(x) for x in lv.split("/")) for lv in args.levels.split(",") if lv)
    numbers = tuple(int(x) for x in args.numbers.split(",")) if args.numbers else None
    if args.part == "decisions":
        rows = [{"planner": name, **row} for name, config in configs.items() for row in decision_rows(config)]
    elif args.part == "agreement":
        rows = agreement_rows(configs, args.steps, tuple(args.worlds.split(",")),
                              log=lambda line: print(line, flush=True),
                              pairings=tuple(args.pairings.split(",")))
    elif args.part == "regret":
        rows = regret_rows(configs, args.steps, tuple(args.worlds.split(",")),
                           log=lambda line: print(line, flush=True), pairings=tuple(args.pairings.split(",")))
        first, *others = configs
        rows += [{"sign_test": regret_sign_test(rows, first, other)} for other in others]
        if args.plot:
            plot_regret(rows, args.plot)
    elif args.part == "exact-freezes":
        rows = exact_freeze_rows(tuple(args.worlds.split(",")), 30, log=lambda line: print(line, flush=True),
                                 pairings=tuple(args.pairings.split(",")))
    elif args.part == "trajectories":
        if len(configs) != 1 or len(settings) != 1:
            parser.error("--part trajectories runs one planner at one level setting (e.g. --levels 2/2)")
        log = None if args.runs and not args.baseline and not args.against else print
        t0, load = time.perf_counter(), os.getloadavg()[0]
        code = subprocess.run(["git", "-C", str(REPO), "rev-parse", "--short", "HEAD"], capture_output=True,
                              text=True).stdout.strip()                 # the commit this code was at
        base = None
        if args.baseline:
            base = baseline_trajectory_runs(args.baseline, settings[0], args.workers, numbers, names)
        runs = trajectory_runs(next(iter(configs.values())), settings[0], 30, args.workers, numbers, log=log)
        if args.runs:
            with open(args.runs, "w") as f:
                json.dump(runs, f)
        if args.against:
            with open(args.against) as f:
                base = json.load(f)
        if base is None:
            return 0
        rows = [{"levels": args.levels, "planner": names, "base": args.baseline or Path(args.against).name,
                 "code": code,
                 **compare_trajectories(base, runs), "workers": args.workers, "load_at_start": round(load, 1),
                 "load_at_end": round(os.getloadavg()[0], 1), "wall_s": time.perf_counter() - t0}]
    elif args.part == "paper":
        yellow_levels = tuple(int(x) for x in args.yellow_levels.split(",") if x)
        rows = paper_freeze_rows(configs, args.layouts, args.workers, yellow_levels, numbers,
                                 log=lambda line: print(line, flush=True), shared=args.shared,
                                 first=args.first_layout)
        rows = (published_rows() if args.published else []) + rows
    else:
        rows = freeze_rows(configs, args.layouts, args.workers, level_settings=settings, numbers=numbers,
                           log=lambda line: print(line, flush=True))
    for row in rows:
        print(row, flush=True)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(rows, f, indent=1, default=str)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
