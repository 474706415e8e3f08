"""The Social MDP observer: the nested model itself, watching both robots as a third party.

Factorisation. Exact joint inference over both robots' types is 36 x 36 hypotheses, each
pair a nested solve. Instead the observer keeps one posterior per robot (`HypothesisObserver`)
and scores robot k's hypothesis ``h_k = (g_k, xi_k)`` with k's level-l softmax policy (Eq. 7,
the observer's tau) in which k is sure of the other robot j's type, taken from the
observer's current beliefs about j (the marginals held before the step):

- j's social goal: the observer's most probable one when it holds at least
  ``social_confidence`` of the mass, else none (a flat belief about j reads "j is neutral",
  not whichever label leads by a hair);
- j's physical goal: averaged over, weighted by ``P(g_j = g)``, the few goals that hold most
  of the mass (`HypothesisObserver.goal_support`). A single most probable goal made early
  mistakes fatal: while j's goal is misread, helping j looks like hindering it and the true
  hypothesis is lost for good.

Inside that model j (level l - 1) models k as ``h_k`` (the planner's point belief). One
exception, exchange: Table I gates the exchange row on j's social goal (an exchanger whose
partner does not exchange aborts, xi = 0, and behaves exactly like a neutral robot), so
against a non-exchanging point estimate of j the exchange hypothesis would copy the neutral
one and never be told apart, and against an exchanging one it would be a stronger
cooperation. The exchange hypothesis of k is therefore the mixture over that gate: with the
observer's ``P(xi_j = exchange)`` k meets an exchanger (``n r(g~_j) + R~_j``), otherwise it
aborts (the neutral policy).

Cost per step and robot, on one state graph shared with the other observers (`PlannerCache`):
up to 36 level-2 solves per goal of j in the support (1-3), plus the level-1 models of j and
level-0 models of k they need; the planner solves each distinct MDP once.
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
from socialmdp.inference.observers.observer import SOCIALS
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
        action_tau: See `HypothesisObserver`.
        social_confidence: Posterior mass the observer's top social goal of j needs before k's
            model of j uses it (below it, j is modelled as neutral).
    """

    def __init__(self, levels: tuple[int, int] = (2, 2),
                 config: PlannerConfig | None = None,
                 lapse: float = 0.05, cache: PlannerCache | None = None, name: str = "social_mdp",
                 goal_mass: float = 0.9, max_goals: int = 3, social_confidence: float = 0.5,
                 action_tau: float | None = ACTION_TAU):
        if len(levels) != 2 or min(levels) < 1:
            raise ValueError(f"levels must be two levels >= 1, got {levels}")
        super().__init__(config, lapse, cache, goal_mass, max_goals, action_tau)
        self.levels = tuple(int(x) for x in levels)
        self.social_confidence = social_confidence
        self.name = name

    def root_policies(self, planner: NestedPlanner, k: int) -> np.ndarray:
        level = self.levels[k]
        p_social = self.marginals()[0][1 - k]
        top = int(np.argmax(p_social))
        social = SOCIALS[top] if p_social[top] >= self.social_confidence else SocialGoal.NONE
        p_exchange = float(p_social[SOCIALS.index(SocialGoal.EXCHANGE)])
        tau = self.action_tau
        pi = np.zeros((len(self.hypotheses), planner.graph.succ.shape[1]))
        for goal, w in self.goal_support(1 - k):
            est = AgentType(goal, social)
            for i, h in enumerate(self.hypotheses):
                if level >= 2 and h.social is SocialGoal.EXCHANGE:
                    meet = root_policy(planner, level, k, h, AgentType(goal, SocialGoal.EXCHANGE), tau)
                    abort = root_policy(planner, level, k, h, no_social(goal), tau)
                    pi[i] += w * (p_exchange * meet + (1.0 - p_exchange) * abort)
                else:
                    pi[i] += w * root_policy(planner, level, k, h, est, tau)
        return pi
