"""Bayesian observers over each robot's (physical goal, social goal) hypotheses, one planner per state.

Both model-based observers (`SocialMDPObserver`, `InverseObserver`) keep, for each robot k,
a joint posterior ``b[k, h]`` over hypotheses ``h = (g_k, xi_k)`` (physical goal major, the
order of `socialmdp.planning.agent.hypothesis_space`: ``h = g * 6 + x``), uniform at t = 0,
and after each step apply Bayes' rule (Eq. 5-6) with the likelihood of k's observed action:

    b[k, h] <- b[k, h] * ((1 - lapse) * pi_h[a_k] + lapse / A)

where ``pi_h`` is robot k's modelled policy at the state before the step. The two robots are
updated from the beliefs held before the step (they act simultaneously). Subclasses say
which policy a hypothesis predicts (`root_policies`). The deterministic transition term T
of Eq. 5 is the same for every hypothesis and cancels.
"""

from __future__ import annotations

from abc import abstractmethod
from collections import OrderedDict

import numpy as np

from socialmdp.inference.observers.observer import SOCIALS, Episode, Observer
from socialmdp.planning.agent import hypothesis_space
from socialmdp.planning.bellman import softmax_policy
from socialmdp.planning.nested import NestedPlanner, PlannerConfig
from socialmdp.rewards import AgentType, PhysicalGoal, SocialGoal
from socialmdp.world.grid import N_ACTIONS
from socialmdp.world.layout import Layout

ACTION_TAU = 10.0
"""Default temperature of a watched robot's own choice: the simulated robots act greedily."""
OBSERVER_HORIZON = 4
"""Default search depth of the observers' planners (each extra step costs ~3.5x: docs/EVALUATION.md)."""


class PlannerCache:
    """`NestedPlanner`s keyed by (layout, state), least recently used dropped beyond ``maxsize``.

    Observers walking one episode in lockstep pass one cache, so each state's graph is built
    once and every policy they have in common is solved once (the planner caches its solves).

    Args:
        config: Planner settings of every planner in the cache.
        maxsize: Planners kept (each holds every policy solved at its state).
    """

    def __init__(self, config: PlannerConfig, maxsize: int = 2):
        self.config = config
        self.maxsize = maxsize
        self._planners: OrderedDict[tuple, NestedPlanner] = OrderedDict()
        self.n_built = 0

    def get(self, layout: Layout, cells: tuple[int, ...]) -> NestedPlanner:
        key = (layout, tuple(int(c) for c in cells))
        if key in self._planners:
            self._planners.move_to_end(key)
            return self._planners[key]
        planner = NestedPlanner(layout, key[1], self.config)
        self.n_built += 1
        self._planners[key] = planner
        while len(self._planners) > self.maxsize:
            self._planners.popitem(last=False)
        return planner


class HypothesisObserver(Observer):
    """Base of the model-based observers (see the module docstring).

    Args:
        config: Planner settings of the observer's models (its own horizon and tau); default:
            the cache's, else horizon `OBSERVER_HORIZON`.
        lapse: Probability that an observed action is a random lapse, so that no single
            surprising action zeroes a hypothesis.
        cache: A planner cache to share with other observers (default: a private one).
        goal_mass: The other robot's physical goal is marginalised over its most probable goals
            up to this much posterior mass (`goal_support`) ...
        max_goals: ... and at most this many of them (cost grows linearly with it).
        action_tau: Temperature of the observed robot's own action choice, ``softmax(action_tau
            Q)`` (None: the planner's tau, Eq. 7). The robots inside the model still model
            each other with the planner's tau; this is only how the observer expects the
            watched robot to pick its action. The simulated robots act greedily (argmax Q), which
            a large ``action_tau`` with the lapse rate matches.
    """

    def __init__(self, config: PlannerConfig | None = None, lapse: float = 0.05,
                 cache: PlannerCache | None = None, goal_mass: float = 0.9, max_goals: int = 3,
                 action_tau: float | None = ACTION_TAU):
        if not 0.0 <= lapse < 1.0:
            raise ValueError(f"lapse must lie in [0, 1), got {lapse}")
        if config is None:
            config = cache.config if cache is not None else PlannerConfig(horizon=OBSERVER_HORIZON)
        if not 0.0 < goal_mass <= 1.0 or max_goals < 1:
            raise ValueError(f"need 0 < goal_mass <= 1 and max_goals >= 1, got {goal_mass}, {max_goals}")
        self.config = config
        self.lapse = lapse
        self.goal_mass = goal_mass
        self.max_goals = max_goals
        self.action_tau = config.tau if action_tau is None else float(action_tau)
        if self.action_tau <= 0:
            raise ValueError(f"action_tau must be positive, got {self.action_tau}")
        self.cache = cache if cache is not None else PlannerCache(config)
        if self.cache.config != config:
            raise ValueError("the shared planner cache was built with another PlannerConfig")
        self.episode: Episode | None = None
        self.hypotheses: list[AgentType] = []
        self.belief = np.zeros((2, 0))

    # ----- marginals ---------------------------------------------------------------------------
    @property
    def n_goals(self) -> int:
        return len(self.hypotheses) // len(SOCIALS)

    def _grid(self) -> np.ndarray:
        """Belief as ``[2, G, 6]``."""
        return self.belief.reshape(2, self.n_goals, len(SOCIALS))

    def marginals(self) -> tuple[np.ndarray, np.ndarray]:
        """``(social [2, 6], goal [2, G])`` of the current joint belief."""
        grid = self._grid()
        return grid.sum(axis=1), grid.sum(axis=2)

    def point_estimate(self, k: int) -> AgentType:
        """The observer's point estimate of robot k: its most probable goal and social goal (marginals).

        Ties go to the first in order (so a uniform belief reads "neutral", the goal set's first
        goal).
        """
        social, goal = self.marginals()
        return AgentType(self.goals[int(np.argmax(goal[k]))], SOCIALS[int(np.argmax(social[k]))])

    def goal_support(self, k: int) -> list[tuple[PhysicalGoal, float]]:
        """Robot k's most probable physical goals and their renormalised weights.

        The smallest set of goals, most probable first (ties: first in order), whose mass
        reaches ``goal_mass``, cut at ``max_goals``.
        """
        _, goal = self.marginals()
        order = np.argsort(-goal[k], kind="stable")
        n = int(np.searchsorted(np.cumsum(goal[k][order]), self.goal_mass - 1e-12) + 1)
        keep = order[:min(n, self.max_goals)]
        w = goal[k][keep] / goal[k][keep].sum()
        return [(self.goals[int(i)], float(x)) for i, x in zip(keep, w, strict=True)]

    # ----- the loop ----------------------------------------------------------------------------
    def reset(self, episode: Episode) -> tuple[np.ndarray, np.ndarray]:
        self.episode = episode
        self.goals: tuple[PhysicalGoal, ...] = self.goals_for(episode)
        self.hypotheses = hypothesis_space(self.goals, SOCIALS)
        self.belief = np.full((2, len(self.hypotheses)), 1.0 / len(self.hypotheses))
        return self.marginals()

    def update(self, t: int) -> tuple[np.ndarray, np.ndarray]:
        ep = self.episode
        planner = self.cache.get(ep.layout, tuple(ep.cells[t]))
        like = np.empty_like(self.belief)
        for k in (0, 1):
            pi = self.root_policies(planner, k)                          # [H, A]
            like[k] = (1.0 - self.lapse) * pi[:, ep.actions[t, k]] + self.lapse / N_ACTIONS
        post = self.belief * like
        self.belief = post / post.sum(axis=1, keepdims=True)
        return self.marginals()

    @abstractmethod
    def root_policies(self, planner: NestedPlanner, k: int) -> np.ndarray:
        """Each hypothesis' predicted policy of robot k at the planner's root: ``[H, A]``."""


def root_policy(planner: NestedPlanner, level: int, k: int, own: AgentType, other: AgentType,
                tau: float) -> np.ndarray:
    """``softmax(tau Q[root])`` ``[A]`` of robot k at ``level``, type ``own``, sure the other is ``other``."""
    return softmax_policy(planner.q_values(level, k, own, other)[:1], tau)[0]


def no_social(goal: PhysicalGoal) -> AgentType:
    """A type with a physical goal and no social goal."""
    return AgentType(goal, SocialGoal.NONE)
