"""Diagnostic: one robot's Q values at one step of a paper scenario, under its belief and under each of its
most likely hypotheses about the other alone.

Answers "why does it wait here?": e.g. in scenario 47 at step 16 red could push the bucket onto the tree,
but a quarter of its belief says yellow is a conflicter who would push it off again, and under those
hypotheses waiting is worth 5 more (docs/research/2026-12-16-issue10-waiting.md, fifth round).

``python -m benchmarks.hypothesis_values --scenario 47 --step 16 --robot red [--top 6]``
"""

from __future__ import annotations

import argparse

import numpy as np

from socialmdp.env.grid_world import run_discrete
from socialmdp.planning.agent import make_agents
from socialmdp.planning.nested import NestedPlanner, PlannerConfig
from socialmdp.scenarios import paper_scenario
from socialmdp.world.grid import ACTIONS
from socialmdp.world.layout import AGENTS


def hypothesis_rows(scenario, step: int, robot: int, top: int, config: PlannerConfig = PlannerConfig()):
    """``(cells, mixture Q [A], [(probability, hypothesis, Q [A], predicted policy [A])])`` of ``robot``
    at the state after ``step`` steps of the default episode, its belief as it was then."""
    agents = make_agents(scenario.layout, scenario.yellow, scenario.red, scenario.levels, config, 0)
    cells = run_discrete(scenario, config, seed=0, steps=step, agents=agents).final_cells
    agent = agents[robot]
    if agent.belief is None:
        raise ValueError(f"{AGENTS[robot]} is at level 0 and holds no belief about the other")
    planner = NestedPlanner(scenario.layout, np.asarray(cells), config)
    hyps, probs = agent.belief.hypotheses, agent.belief.probs
    q, _ = planner.mixture_q(agent.level, robot, agent.agent_type, hyps, probs, 0, agent.belief.inert or 0.0)
    rows = []
    for i in np.argsort(-probs)[:top]:
        one = np.zeros(len(hyps))
        one[i] = 1.0
        qi, psi = planner.mixture_q(agent.level, robot, agent.agent_type, hyps, one, 0, 0.0)
        rows.append((float(probs[i]), hyps[i], qi[0], psi[i]))
    return cells, q[0], rows


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--scenario", type=int, default=47)
    parser.add_argument("--step", type=int, default=16, help="the state after this many steps")
    parser.add_argument("--robot", choices=AGENTS, default="red")
    parser.add_argument("--top", type=int, default=6, help="how many hypotheses, most likely first")
    args = parser.parse_args(argv)
    scenario = paper_scenario(args.scenario)
    cells, q, rows = hypothesis_rows(scenario, args.step, AGENTS.index(args.robot), args.top)

    def acts(values) -> str:
        return " ".join(f"{ACTIONS[a]} {v:.2f}" for a, v in enumerate(values))

    print(scenario.describe())
    print(scenario.layout.render(cells))
    print(f"{args.robot} under its belief: Q {acts(q)}")
    for p, h, qh, psi in rows:
        print(f"  {p:.3f} {h.goal.label} {h.social.value}: Q {acts(qh)}; the other's policy {acts(psi)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
