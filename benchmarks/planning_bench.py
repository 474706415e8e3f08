"""Planner benchmarks: seconds per decision by level, peak memory, fast/exact agreement, the 72 scenarios."""

from __future__ import annotations

import argparse
import resource
import statistics
import time
from typing import Any

from socialmdp.planning.agent import make_agents
from socialmdp.planning.agreement import agreement
from socialmdp.planning.nested import NestedPlanner, PlannerConfig
from socialmdp.rewards import AgentType, SocialGoal, default_goals
from socialmdp.scenarios import paper_scenario, paper_scenarios
from socialmdp.simulate import run_discrete
from socialmdp.world import builtin_layout, default_layout
from socialmdp.world.transition import step


def decision_rows(config: PlannerConfig = PlannerConfig(), steps: int = 8,
                  levels: tuple[int, ...] = (0, 1, 2, 3)) -> list[dict[str, Any]]:
    """Seconds per yellow decision (graph build included) along scenario 35, per level."""
    scenario = paper_scenario(35)
    rows = []
    for level in levels:
        agents = make_agents(default_layout(), scenario.yellow, scenario.red, (level, 0), config)
        cells = scenario.layout.initial_cells()
        seconds = []
        for _ in range(steps):
            t0 = time.perf_counter()
            planner = NestedPlanner(scenario.layout, cells, config)
            a_y = agents[0].act(planner)
            seconds.append(time.perf_counter() - t0)
            a_r = agents[1].act(planner)
            agents[0].observe(a_r)
            cells = step(scenario.layout, cells, (a_y, a_r))
        rows.append({"level": level, "decisions": steps, "median_s": statistics.median(seconds),
                     "max_s": max(seconds), "graph_states": planner.graph.n_states,
                     "peak_rss_mib": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024})
    return rows


def agreement_rows(configs: tuple[PlannerConfig, ...] = (PlannerConfig(),), steps: int = 5,
                   layouts: tuple[str, ...] = ("small5", "corridor6")) -> list[dict[str, Any]]:
    """Share of decisions where the fast action is exact-optimal; yellow takes each social goal.

    Two pairings per layout (each has one object): ``same`` gives both robots the same goal
    (as scenarios 37-72 do), ``opposed`` sends the one object to different landmarks (a tug
    of war the paper's scenarios do not contain, and the hardest case for the planner's
    values beyond its horizon).
    """
    rows = []
    for name in layouts:
        layout = builtin_layout(name)
        goals = default_goals(layout)
        for pairing, red_goal in (("same", goals[0]), ("opposed", goals[1])):
            pairs = [(AgentType(goals[0], x), AgentType(red_goal)) for x in SocialGoal]
            for config in configs:
                t0 = time.perf_counter()
                result = agreement(layout, pairs, (2, 1), steps, config)
                rows.append({"layout": name, "pairing": pairing, "horizon": config.horizon,
                             "sweeps": config.sweeps or "depth", "agreement": result.rate,
                             "decisions": result.decisions,
                             "by_social": {k: f"{m}/{n}" for k, (m, n) in result.by_social.items()},
                             "seconds": time.perf_counter() - t0})
    return rows


def _run_one(number: int, steps: int, config: PlannerConfig) -> float:
    t0 = time.perf_counter()
    run_discrete(paper_scenario(number), config, steps=steps)
    return time.perf_counter() - t0


def scenarios_row(config: PlannerConfig = PlannerConfig(), steps: int = 30,
                  numbers: tuple[int, ...] | None = None, workers: int = 2) -> dict[str, Any]:
    """The 72 scenarios (or ``numbers``), discrete, end to end, on ``workers`` processes."""
    from concurrent.futures import ProcessPoolExecutor

    chosen = [s.number for s in paper_scenarios() if numbers is None or s.number in numbers]
    t0 = time.perf_counter()
    with ProcessPoolExecutor(max_workers=workers) as pool:
        per = list(pool.map(_run_one, chosen, [steps] * len(chosen), [config] * len(chosen)))
    total = time.perf_counter() - t0
    return {"scenarios": len(chosen), "steps": steps, "workers": workers, "wall_seconds": total,
            "cpu_seconds_per_step": sum(per) / (len(chosen) * steps),
            "slowest_scenario_s": max(per)}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--part", choices=("decisions", "agreement", "scenarios"), default="decisions")
    args = parser.parse_args(argv)
    if args.part == "decisions":
        for row in decision_rows():
            print(row)
    elif args.part == "agreement":
        for row in agreement_rows():
            print(row)
    else:
        print(scenarios_row())
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
