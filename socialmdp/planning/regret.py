"""The exact solver's regret of the fast planner's decisions: how much worse, in moves, its action is.

Agreement (`socialmdp.planning.agreement`) counts a different action as an error even where two actions
are worth the same to the last digit but one. Regret measures instead what the fast planner's choice
costs by the exact solver's own values, from the same belief at the same state:

    regret = Q*(s, best) - Q*(s, chosen)          in units of one move's cost (`RewardParams.move_cost`)

so that 1 means "as bad as one wasted move". It is 0 where the fast action is exact-optimal (within
`agreement.TIE`, where agreement counts a match), so the share of zero-regret decisions is the
agreement rate. Both come from the same `agreement.compare_decisions` run.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from socialmdp.planning.agreement import TIE, Decision
from socialmdp.world.grid import ACTIONS
from socialmdp.world.layout import Layout

ONE_MOVE = 1.0
"""The regret (in moves) at and above which a decision counts as costly (issue 28's target: >= 99 % of
decisions below it)."""


@dataclass(frozen=True)
class RegretResult:
    """The regret of a set of decisions, in moves.

    Attributes:
        decisions: Decisions compared.
        mean: Mean regret.
        below_one: Share of decisions with regret < `ONE_MOVE`.
        zero: Share with zero regret (within `agreement.TIE`): the agreement rate.
        max: The largest regret.
        by_social: ``{social goal of the deciding robot: (decisions with regret >= 1 move, decisions)}``.
        worst: The decisions with regret > 0, worst first (at most the number asked for).
        move_cost: The reward of one move, the unit.
    """

    decisions: int
    mean: float
    below_one: float
    zero: float
    max: float
    by_social: dict[str, tuple[int, int]]
    worst: tuple[Decision, ...] = field(default=(), repr=False)
    move_cost: float = 1.0

    def moves(self, decision: Decision) -> float:
        """``decision``'s regret in moves."""
        return decision.regret / self.move_cost


def regret_of(decisions: list[Decision], move_cost: float = 1.0, worst: int = 3) -> RegretResult:
    """Summarise ``decisions`` (`agreement.compare_decisions`): mean regret, shares, the ``worst``.

    Args:
        decisions: The decisions, each with the exact Q of its state.
        move_cost: One move's cost in reward units (the fast planner's `RewardParams.move_cost`).
        worst: How many of the costliest decisions to keep (those with regret > 0 only).
    """
    if not move_cost > 0:
        raise ValueError(f"move_cost must be positive, got {move_cost}")
    r = np.array([d.regret for d in decisions], dtype=float) / move_cost        # [N] moves, >= 0
    by_social: dict[str, list[int]] = {}
    for d, x in zip(decisions, r):
        tally = by_social.setdefault(d.social, [0, 0])
        tally[0] += bool(x >= ONE_MOVE)
        tally[1] += 1
    order = np.argsort(-r, kind="stable")
    kept = tuple(decisions[i] for i in order[:worst] if not decisions[i].optimal)
    n = len(decisions)
    return RegretResult(n, float(r.mean()) if n else 0.0, float((r < ONE_MOVE).mean()) if n else 1.0,
                        float(np.mean([d.optimal for d in decisions])) if n else 1.0,
                        float(r.max()) if n else 0.0, {k: (v[0], v[1]) for k, v in by_social.items()},
                        kept, float(move_cost))


def state_label(layout: Layout, cells: tuple[int, ...]) -> str:
    """A state as its entities' (row, col): ``"yellow 2,0  red 2,4  axe 2,2"``."""
    return "  ".join(f"{name} {c // layout.width},{c % layout.width}"
                     for name, c in zip(layout.entity_names, cells))


def decision_row(layout: Layout, result: RegretResult, decision: Decision) -> dict[str, object]:
    """One of the worst decisions as a table row: where, who, the state, the actions and their values."""
    q = np.asarray(decision.exact_q)
    best = [ACTIONS[a] for a in np.flatnonzero(q >= q.max() - TIE)]
    return {"pair": decision.pair, "t": decision.t, "robot": ("yellow", "red")[decision.robot],
            "social": decision.social, "state": state_label(layout, decision.cells),
            "fast": ACTIONS[decision.fast_action], "exact_best": "/".join(best),
            "regret_moves": round(result.moves(decision), 4),
            "exact_q": " ".join(f"{a} {v:.3f}" for a, v in zip(ACTIONS, q))}
