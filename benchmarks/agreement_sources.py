"""Where the fast planner's disagreement with the exact solver, and its regret, come from (issues 10, 28).

The fast planner differs from the exact one in two places: the values beyond its search (its leaves,
which also start its backups), and its models of the other robot, which are themselves fast solves.
Swapping in the exact solver's version of one part at a time tells them apart, on the worlds and
episodes of the agreement benchmark (`planning_bench.agreement_rows`):

- ``exact_models``: every modelled policy of the other robot (each level of the nesting) is the exact
  solver's;
- ``exact_leaves``: every solve starts from, and holds its leaves at, the exact values of the same MDP
  (for the acting robot's mixture: of the same mixture under the same belief);
- ``both``: the two together. The fast backups then start at the exact fixed point, so the decisions
  differ from the exact ones only where the near-tie rule overrides a no-op (`SocialAgent.act`).

Each row has agreement and, from the same decisions, the exact solver's regret (`planning.regret`: mean,
the share below one move, the decisions of one move or more, the largest), in moves.

Usage: ``python -m benchmarks.agreement_sources [--worlds small5,corridor6] [--json F]``.
"""

from __future__ import annotations

import argparse
import json
import time
from typing import Any

import numpy as np

from benchmarks.planning_bench import AGREEMENT_WORLDS, _agreement_summary, agreement_episodes
from socialmdp.planning.agreement import agreement_of, compare_decisions, exact_planner
from socialmdp.planning.bellman import row_max
from socialmdp.planning.graph import encode
from socialmdp.planning.nested import NestedPlanner, PlannerConfig
from socialmdp.planning.regret import regret_of

VARIANTS = {"fast": (False, False), "exact_models": (True, False), "exact_leaves": (False, True),
            "both": (True, True)}
"""``name: (exact models, exact leaves)``."""


class PartlyExactPlanner(NestedPlanner):
    """The fast planner with its models of the other and/or its leaf values taken from ``exact``
    (a `socialmdp.planning.agreement.exact_planner` of the same world, whose graph holds every state)."""

    def __init__(self, layout, root, config: PlannerConfig, exact: NestedPlanner, models: bool, leaves: bool):
        super().__init__(layout, root, config)
        self.exact, self.exact_models, self.exact_leaves = exact, models, leaves
        keys = encode(layout, exact.graph.cells)
        order = np.argsort(keys)
        self._rows = order[np.searchsorted(keys[order], encode(layout, self.graph.cells))]

    def other_policy(self, level, agent, own, other):
        if not self.exact_models:
            return super().other_policy(level, agent, own, other)
        return self.exact.other_policy(level, agent, own, other)[self._rows[:self.n_interior]]

    def model_leaf(self, level, agent, own, other, reward):
        if not self.exact_leaves:
            return super().model_leaf(level, agent, own, other, reward)
        return row_max(self.exact.q_values(level, agent, own, other))[self._rows]

    def mixture_leaf(self, level, agent, own, hypotheses, belief, state, inert, leaf):
        if not self.exact_leaves:
            return leaf
        q, _ = self.exact.mixture_q(level, agent, own, hypotheses, belief, int(self._rows[state]), inert)
        return row_max(q)[self._rows]


def source_rows(worlds: tuple[str, ...] = AGREEMENT_WORLDS, steps: int = 5,
                config: PlannerConfig = PlannerConfig(), log=None) -> list[dict[str, Any]]:
    """Agreement and regret per world, pairing and `VARIANTS` entry, on the episodes of
    `planning_bench.agreement_episodes`."""
    rows = []
    exacts: dict[str, NestedPlanner] = {}
    for name, layout, pairing, pairs, levels in agreement_episodes(worlds, ("same", "opposed")):
        if name not in exacts:
            exacts[name] = exact_planner(layout, config)
        exact = exacts[name]
        for variant, (models, leaves) in VARIANTS.items():
            t0 = time.perf_counter()

            def make(cells, layout=layout, exact=exact, models=models, leaves=leaves):
                return PartlyExactPlanner(layout, cells, config, exact, models, leaves)
            decided = [compare_decisions(layout, [pair], lv, steps, config, exact=exact, make_planner=make)
                       for pair, lv in zip(pairs, levels)]
            regret = regret_of([d for part in decided for d in part], config.params.move_cost)
            row = {"world": name, "pairing": pairing, "variant": variant,
                   **_agreement_summary([agreement_of(part) for part in decided]),
                   "mean_regret": regret.mean, "below_1_move": regret.below_one,
                   "costly": sum(k for k, _ in regret.by_social.values()), "max_regret": regret.max,
                   "seconds": time.perf_counter() - t0}
            rows.append(row)
            if log is not None:
                log(row)
    return rows


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--worlds", default=",".join(AGREEMENT_WORLDS))
    parser.add_argument("--steps", type=int, default=5)
    parser.add_argument("--json", help="also write the rows to this file")
    args = parser.parse_args(argv)
    rows = source_rows(tuple(args.worlds.split(",")), args.steps, log=lambda row: print(row, flush=True))
    if args.json:
        with open(args.json, "w") as f:
            json.dump(rows, f, indent=1)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
