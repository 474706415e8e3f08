"""How the acting robot mixes its hypotheses about the other robot (Eq. 4): the mixture strategies.

`Mixture` holds what every strategy starts from (the live hypotheses, their models of the other and the
inert hypothesis); `SharedMixture` is the paper's Eq. 4 and the default. The readings measured and not
adopted (one value function per type, searches in belief space) are in `socialmdp.planning.experimental`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from socialmdp.planning.bellman import check_policy, expected_reward
from socialmdp.planning.leaves import LeafModel
from socialmdp.rewards import AgentType, LinearReward


@dataclass(frozen=True, eq=False)
class Hypothesis:
    """One live hypothesis h about the other robot.

    Attributes:
        index: Its position in the list of hypotheses.
        weight: ``b_h``, its pruned and renormalised belief.
        other: The other's type under it.
        reward: The acting robot's reward under it (Table I).
        policy: ``psi_h [M, A]``, the other's modelled policy (Eq. 7, or the tracked one).
        tracked: ``policy`` is a tracked partner's (`PlannerConfig.partner_belief`), not the nested model's.
        model: Whose values beyond the search its solve needs.
    """

    index: int
    weight: float
    other: AgentType
    reward: LinearReward
    policy: np.ndarray
    tracked: bool
    model: LeafModel


@dataclass(frozen=True, eq=False)
class Mixture:
    """The acting robot's problem at one decision: Q under its belief over the other's type.

    Attributes:
        level, agent, own: The acting robot's level, index and type.
        state: The interior graph state the decision is taken at.
        inert: Its posterior that the other has stopped for good (w).
        live: The hypotheses solved (belief at least `PlannerConfig.prune_below`).
        grouped: ``{model of the other: (psi [M, A], belief-weighted reward)}``: hypotheses that model the
            other alike share one expected reward.
        hypotheses, belief: The whole list and its pruned belief (for `NestedPlanner.mixture_leaf`).
    """

    level: int
    agent: int
    own: AgentType
    state: int
    inert: float
    live: tuple[Hypothesis, ...]
    grouped: dict
    hypotheses: tuple[AgentType, ...]
    belief: np.ndarray

    @property
    def stay_model(self) -> LeafModel:
        """The model beyond the search under "the other stays"."""
        return LeafModel(self.level, self.agent, self.own.goal, None)

    def believed_reward(self) -> LinearReward:
        """The belief-weighted reward (the inert hypothesis keeps it)."""
        total = LinearReward()
        for _, weighted in self.grouped.values():
            total = total + weighted
        return total


class SharedMixture:
    """Eq. 4 with one value function: the other's type in effect drawn anew at every future step.

    ``Q[s, a_i] = sum_h b_h sum_j psi_h[s, a_j] (R_h[s, a_i, a_j] + gamma V[succ[s, a_i, a_j]])``, the
    belief held fixed while planning. With ``inert`` = w > 0 the other is, with probability w, a robot
    that stays: ``psi = (1 - w) psi_bar + w [no-op]``, ``Rbar = (1 - w) Rbar + w R[:, :, no-op]`` and
    beyond the search ``(1 - w) leaf + w leaf(the other stays)`` (`NestedPlanner.stay_terms`).
    """

    name = "shared"

    def q(self, planner, mix: Mixture) -> np.ndarray:
        """``Q [M, A]``."""
        return self.solve(planner, mix)[0]

    def solve(self, planner, mix: Mixture) -> tuple[np.ndarray, np.ndarray, tuple | None]:
        """``(Q [M, A], the values beyond the search [N], the inert terms or None)``."""
        m, n_actions = planner.n_interior, planner.n_actions
        Rbar, pi_bar = np.zeros((m, n_actions)), np.zeros((m, n_actions))
        leaf = np.zeros(planner.graph.n_states)
        for hyp in mix.live:
            pi_bar += hyp.weight * hyp.policy
            leaf += hyp.weight * planner.leaf_values(hyp.reward, model=hyp.model)
        for pi_h, weighted in mix.grouped.values():
            Rbar += expected_reward(planner.reward_array(weighted, mix.agent), pi_h)
        stay = planner.stay_terms(mix) if mix.inert > 0 else None
        if stay is not None:
            R_stay, pi_stay, leaf_stay = stay
            w = mix.inert
            Rbar = (1 - w) * Rbar + w * R_stay
            pi_bar = (1 - w) * pi_bar + w * pi_stay
            leaf = (1 - w) * leaf + w * leaf_stay
        check_policy(pi_bar, "mixture policy of the other")
        leaf = planner.mixture_leaf(mix.level, mix.agent, mix.own, list(mix.hypotheses), mix.belief,
                                    mix.state, mix.inert, leaf)
        Q = planner.solve_mdp(mix.agent, Rbar, pi_bar, leaf,
                               warm=("mixture", mix.level, mix.agent, mix.own))
        return Q, leaf, stay
