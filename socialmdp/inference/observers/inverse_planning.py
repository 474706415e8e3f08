"""Inverse planning (Ullman et al. 2009, "Help or Hinder"): Bayesian inversion of level-1 models only.

Robot k's hypothesis ``h_k = (g_k, xi_k)`` predicts k's level-1 softmax policy: the reward is
Table I's level-1 column, ``r(g_k) + xi^1 - c`` with the other robot j reduced to its
physical goal and modelled at level 0 (a plain MDP facing a random partner); as in the
Social MDP observer, j's goal is averaged over the observer's few most probable goals of j.
The model cannot reason about what j wants socially.

What Table I's level-1 column lets it distinguish (exactly, not approximately: the
hypotheses share one reward and one policy, so their posteriors stay equal at every step):

- cooperation ``+r(g~_j)``: its own class;
- conflict and competition are both ``-r(g~_j)``: indistinguishable;
- coercion ``+r(g_i)`` doubles the own goal: distinct from neutral only by a sharper policy;
- exchange is N/A at level 1 (``xi = 0``), the neutral reward: indistinguishable from neutral.

So exchange and competition are at best ties; Table II scoring splits a tie's credit evenly.
"""

from __future__ import annotations

import numpy as np

from socialmdp.inference.observers.hypotheses import (
    ACTION_TAU,
    HypothesisObserver,
    PlannerCache,
    no_social,
    root_policy,
)
from socialmdp.planning.nested import NestedPlanner, PlannerConfig


class InverseObserver(HypothesisObserver):
    """Level-1 Bayesian inverse planning (see the module docstring).

    Args:
        config: The observer's planner settings (default: the cache's, else horizon 4).
        lapse: Lapse probability of the action likelihood.
        cache: A planner cache shared with other observers.
        name: The observer's name in results.
        goal_mass: See `HypothesisObserver`.
        max_goals: See `HypothesisObserver`.
        action_tau: See `HypothesisObserver`.
    """

    def __init__(self, config: PlannerConfig | None = None, lapse: float = 0.05,
                 cache: PlannerCache | None = None, name: str = "inverse_planning",
                 goal_mass: float = 0.9, max_goals: int = 3, action_tau: float | None = ACTION_TAU):
        super().__init__(config, lapse, cache, goal_mass, max_goals, action_tau)
        self.name = name

    def root_policies(self, planner: NestedPlanner, k: int) -> np.ndarray:
        pi = np.zeros((len(self.hypotheses), planner.graph.succ.shape[1]))
        for goal, w in self.goal_support(1 - k):
            other = no_social(goal)
            pi += w * np.stack([root_policy(planner, 1, k, h, other, self.action_tau)
                                for h in self.hypotheses])
        return pi
