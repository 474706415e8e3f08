"""The Social MDP observer: the nested model itself, watching both robots as a third party.

Factorisation. Exact joint inference over both robots' types is 36 x 36 hypotheses, each
pair a nested solve. Instead the observer keeps one posterior per robot (`HypothesisObserver`)
and, to score robot k's hypothesis ``h_k = (g_k, xi_k)``, uses k's level-l softmax policy
(Eq. 7, the observer's tau) in which k is sure the other robot j has the observer's most
probable social goal of j (``argmax_xi P(xi_j)`` from the marginals held before the step;
ties: first in order, so at t = 0 j reads "neutral") and one of its probable physical goals:
the likelihood is averaged over j's goals g weighted by the observer's ``P(g_j = g)``, over the
few goals that hold most of the mass (`HypothesisObserver.goal_support`). (A single most
probable goal of j made early mistakes fatal: while j's goal is still misread, helping j
looks like hindering it, and the true hypothesis is lost for good.) Inside that model j
(level l - 1) models k as ``h_k`` (the planner's point belief). One exception, for exchange: Table I
makes an exchanger whose partner does not exchange abort (xi = 0), i.e. behave exactly like
a neutral robot, so with a non-exchanging point estimate of j the exchange hypothesis would
be a copy of the neutral one and could never be told apart. An exchange hypothesis for k is
therefore scored against ``(g_j estimate, exchange)``: "k attempts the exchange" (the
abort is what the neutral hypothesis already predicts). Cost per step: about 6 level-0, 6
level-1 and <= 36 level-2 solves per robot on one shared state graph (`PlannerCache`).
"""

from __future__ import annotations

import numpy as np

from socialmdp.inference.hypotheses import HypothesisObserver, PlannerCache
from socialmdp.planning.nested import NestedPlanner, PlannerConfig
from socialmdp.rewards import AgentType, SocialGoal


class SocialMDPObserver(HypothesisObserver):
    """Bayesian inversion of the nested Social MDP (see the module docstring).

    Args:
        levels: Level at which each robot ``(yellow, red)`` is modelled (>= 1).
        config: The observer's planner settings (default: the cache's, else horizon 4).
        lapse: Lapse probability of the action likelihood.
        cache: A planner cache shared with other observers.
        name: The observer's name in results.
        goal_mass: See `HypothesisObserver`.
        max_goals: See `HypothesisObserver`.
    """

    def __init__(self, levels: tuple[int, int] = (2, 2),
                 config: PlannerConfig | None = None,
                 lapse: float = 0.05, cache: PlannerCache | None = None, name: str = "social_mdp",
                 goal_mass: float = 0.9, max_goals: int = 3):
        if len(levels) != 2 or min(levels) < 1:
            raise ValueError(f"levels must be two levels >= 1, got {levels}")
        super().__init__(config, lapse, cache, goal_mass, max_goals)
        self.levels = tuple(int(x) for x in levels)
        self.name = name

    def root_policies(self, planner: NestedPlanner, k: int) -> np.ndarray:
        level = self.levels[k]
        social = self.point_estimate(1 - k).social
        pi = np.zeros((len(self.hypotheses), planner.graph.succ.shape[1]))
        for goal, w in self.goal_support(1 - k):
            est, exchanger = AgentType(goal, social), AgentType(goal, SocialGoal.EXCHANGE)
            for i, h in enumerate(self.hypotheses):
                other = exchanger if level >= 2 and h.social is SocialGoal.EXCHANGE else est
                pi[i] += w * planner.policy(level, k, h, other)[0]
        return pi
