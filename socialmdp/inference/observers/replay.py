"""The Social MDP observer by replay: Algorithm 1 run for every hypothesis about each robot.

A robot of the model is its type ``h_k = (g_k, xi_k)``, its level, the planner settings and its
belief about the other robot, which it updates from the other's actions (Eq. 5-6). Given the
history of both robots' actions, that belief is a deterministic function of ``h_k``, so an
observer that knows the settings can recompute it: for every hypothesis it runs a
`SocialAgent` of that type through the watched episode, feeding it the other robot's observed
actions, and scores robot k's observed action at step t by that agent's own choice,

    P(a_k,t | h_k, history) = (1 - lapse) softmax(action_tau Q_h(s_t))[a_k,t] + lapse / A

with ``Q_h`` the agent's mixture Q (Eq. 4) under the belief it holds at t. Robot k's action
depends on the other's type only through the history, which is observed, so the joint posterior
over both robots' types factorises exactly into the two per-robot posteriors kept here
(`HypothesisObserver`): no point estimate of the other robot is needed, unlike
`SocialMDPObserver`. This is the inverse of the generator itself when the observer uses the
generating planner settings and levels, which is its default use in the evaluation.

Cost per step: the step's planner is shared by all 2 x 36 replayed agents (one state graph, and
each distinct nested MDP solved once); each agent adds its mixture solve. Hypotheses whose
posterior falls below ``prune_below`` stop being replayed (their likelihood is the lapse alone
from then on, so they stay dead).
"""

from __future__ import annotations

import numpy as np

from socialmdp.inference.observers.hypotheses import ACTION_TAU, HypothesisObserver, PlannerCache
from socialmdp.inference.observers.observer import Episode
from socialmdp.planning.agent import SocialAgent
from socialmdp.planning.bellman import softmax_policy
from socialmdp.planning.nested import NestedPlanner, PlannerConfig
from socialmdp.rewards import check_level
from socialmdp.world.grid import N_ACTIONS


def _checked_levels(levels) -> tuple[int, int]:
    """``(yellow, red)`` levels, each in 1..MAX_LEVEL; ValueError naming the robot and the value otherwise."""
    if len(levels) != 2:
        raise ValueError(f"levels must be (yellow, red), got {levels!r}")
    out = (check_level(levels[0], "yellow's level"), check_level(levels[1], "red's level"))
    if min(out) < 1:
        raise ValueError(f"the replay observer needs robots of level >= 1, got levels {out}")
    return out


class ReplayObserver(HypothesisObserver):
    """Bayesian inversion of the Social MDP by replaying one agent per hypothesis (module docstring).

    Args:
        levels: Level of each robot ``(yellow, red)``; None takes the episode's own levels.
        config: Planner settings of the replayed agents (default: the generator's defaults).
        lapse: Lapse probability of the observer's action likelihood.
        agent_lapse: The replayed agents' own lapse in their belief updates (None: `SocialAgent`'s default,
            the generating robots' own).
        action_tau: Temperature of the watched robot's choice.
        prune_below: Posterior below which a hypothesis is no longer replayed.
        cache: A planner cache (its config must be ``config``).
        name: The observer's name in results.
    """

    def __init__(self, levels: tuple[int, int] | None = None, config: PlannerConfig | None = None,
                 lapse: float = 0.05, agent_lapse: float | None = None, action_tau: float | None = ACTION_TAU,
                 prune_below: float = 1e-4, cache: PlannerCache | None = None,
                 name: str = "social_mdp_replay"):
        config = config if config is not None else (cache.config if cache is not None else PlannerConfig())
        if config.known_types:
            raise ValueError("known_types=True: the replay observer replays robots that infer each other's "
                             "type; robots told it hold no belief to replay")
        super().__init__(config, lapse, cache, action_tau=action_tau)
        if levels is not None:
            levels = _checked_levels(levels)
        if not 0.0 <= prune_below < 1.0:
            raise ValueError(f"prune_below must lie in [0, 1), got {prune_below}")
        self.levels = levels
        self.agent_lapse = agent_lapse
        self.prune_below = prune_below
        self.name = name
        self.agents: list[list[SocialAgent]] = [[], []]
        self._live = np.zeros((2, 0), dtype=bool)

    def reset(self, episode: Episode) -> tuple[np.ndarray, np.ndarray]:
        prior = super().reset(episode)
        levels = self.levels or episode.levels
        if levels is None:
            raise ValueError("the replay observer needs the robots' levels: the episode records none")
        levels = _checked_levels(levels)
        lapse = {} if self.agent_lapse is None else {"lapse": self.agent_lapse}
        self.agents = [[SocialAgent(k, h, levels[k], self.goals, self.config, **lapse)
                        for h in self.hypotheses] for k in (0, 1)]
        self._live = np.ones((2, len(self.hypotheses)), dtype=bool)
        return prior

    def root_policies(self, planner: NestedPlanner, k: int) -> np.ndarray:
        pi = np.zeros((len(self.hypotheses), N_ACTIONS))                # dead: the lapse alone
        self._live[k] &= self.belief[k] >= self.prune_below
        for i in np.flatnonzero(self._live[k]):
            pi[i] = softmax_policy(self.agents[k][i].consider(planner)[None, :], self.action_tau)[0]
        return pi

    def update(self, t: int) -> tuple[np.ndarray, np.ndarray]:
        out = super().update(t)
        for k in (0, 1):
            other_action = int(self.episode.actions[t, 1 - k])
            for i in np.flatnonzero(self._live[k]):
                self.agents[k][i].observe(other_action, int(self.episode.actions[t, k]))
        return out
