"""One value function per type of the other, and two steps in belief space (readings not adopted).

``--reading qmdp``, ``lookahead`` and ``lookahead-shared`` (docs/READINGS.md; the records are in
docs/research/). The models of the other and the belief update are the same as under `SharedMixture`.
"""

from __future__ import annotations

import numpy as np

from socialmdp.planning.bellman import expected_reward, row_max
from socialmdp.planning.mixtures import Hypothesis, Mixture, SharedMixture
from socialmdp.rewards import LinearReward
from socialmdp.world.grid import N_ACTIONS

Type = tuple[float, np.ndarray, "np.ndarray | None", LinearReward]
"""``(p_k, psi_k [M, A], Q_k [M, A] or None, R_k)``: a type of the other in a belief-space search."""


class QmdpMixture:
    """Each hypothesis solved as if sure of it, ``Q = (1 - w) sum_h b_h Q_h + w Q_stay``: the other keeps
    its type, the standard QMDP approximation of a POMDP over types (a tracked policy is solved the same
    way)."""

    name = "qmdp"

    def q(self, planner, mix: Mixture) -> np.ndarray:
        """``Q [M, A]``."""
        return self.solve(planner, mix)[0]

    def solve(self, planner, mix: Mixture) -> tuple[np.ndarray, list[Type]]:
        """``(Q [M, A], the types for a belief-space search, "the other stays" among them)``."""
        q_types = np.zeros((planner.n_interior, N_ACTIONS))
        types: list[Type] = []
        for hyp in mix.live:
            q_h = type_q(planner, mix, hyp)
            q_types += hyp.weight * q_h
            types.append((hyp.weight, hyp.policy, q_h, hyp.reward))
        if mix.inert > 0:
            R_stay, pi_stay, leaf_stay = planner.stay_terms(mix)
            q_stay = planner.solve_mdp(mix.agent, R_stay, pi_stay, leaf_stay)
            q_types = (1 - mix.inert) * q_types + mix.inert * q_stay
            types = with_stay(types, mix.inert, pi_stay, q_stay)
        return q_types, types


class LookaheadMixture(QmdpMixture):
    """QMDP one step further on: two joint steps in belief space from the decision state, the belief
    Bayes-updated on each predicted move of the other, QMDP at the states two steps on (`lookahead_q`)."""

    name = "lookahead"

    def q(self, planner, mix: Mixture) -> np.ndarray:
        Q, types = self.solve(planner, mix)
        row = lookahead_q(planner, mix.agent, mix.state, types)
        if row is not None:
            Q[mix.state] = row
        return Q


class LookaheadSharedMixture(SharedMixture):
    """The same search, ending with one more decision at the states two steps on and then the shared
    mixture's values, which expect to learn nothing."""

    name = "lookahead_shared"

    def q(self, planner, mix: Mixture) -> np.ndarray:
        Q, leaf, stay = self.solve(planner, mix)
        values = leaf.copy()
        values[:planner.n_interior] = row_max(Q)
        types: list[Type] = [(h.weight, h.policy, None, h.reward) for h in mix.live]
        if stay is not None:
            types = with_stay(types, mix.inert, stay[1], None)
        row = lookahead_q(planner, mix.agent, mix.state, types, values)
        if row is not None:
            Q[mix.state] = row
        return Q


def type_q(planner, mix: Mixture, hyp: Hypothesis) -> np.ndarray:
    """Q ``[M, A]`` of the acting robot sure the other is ``hyp`` (`NestedPlanner.q_values`), or, for a
    tracked policy, that MDP solved against it."""
    if not hyp.tracked:
        return planner.q_values(mix.level, mix.agent, mix.own, hyp.other)
    leaf = planner.leaf_values(hyp.reward, model=hyp.model)
    Rbar = expected_reward(planner.reward_array(hyp.reward, mix.agent), hyp.policy)
    return planner.solve_mdp(mix.agent, Rbar, hyp.policy, leaf)


def with_stay(types: list[Type], inert: float, pi_stay: np.ndarray, q_stay: np.ndarray | None) -> list[Type]:
    """``types`` with "the other stays" among them: the hypotheses' weights times ``1 - inert``, and the
    inert hypothesis with weight ``inert``, its no-op policy, its Q (or None) and the belief-weighted
    reward it keeps."""
    believed = sum((b * r for b, _, _, r in types), LinearReward())
    return [((1 - inert) * b, pi_h, q_h, r) for b, pi_h, q_h, r in types] + \
        [(inert, pi_stay, q_stay, believed)]


def lookahead_q(planner, agent: int, state: int, types: list[Type], values: np.ndarray | None = None
                ) -> np.ndarray | None:
    """Q ``[A]`` at ``state`` of a search in belief space.

    ``types``: `Type` per type k of the other (the live hypotheses and "the other stays"). With
    s1 = succ(s, a, a_j), s2 = succ(s1, a', a_j') and s3 = succ(s2, a'', a_j''):

        p1_k(a_j)  ∝ p_k psi_k(a_j | s)                       (Bayes on the other's first move)
        p2_k(a_j') ∝ p1_k psi_k(a_j' | s1)                    (and on its second)
        U(s2)      = max_a'' sum_k p2_k Q_k(s2, a'')                                   (values None)
                   = max_a'' sum_k p2_k sum_j'' psi_k(a_j''|s2) [R_k(s2, a'', a_j'') + gamma V(s3)]
        W(s1)      = max_a' sum_k p1_k sum_j' psi_k(a_j' | s1) [R_k(s1, a', a_j') + gamma U(s2)]
        Q(s, a)    = sum_k p_k sum_j psi_k(a_j | s) [R_k(s, a, a_j) + gamma W(s1)]

    The first form ends on QMDP (the type known from s2 on), the second, given ``values`` = V ``[N]`` of
    the shared mixture, decides once more at s2 and then expects to learn nothing. None when s2 is not an
    interior state of the graph (searches shallower than 3 steps): the caller keeps its own row.
    """
    succ = planner.successors(agent)
    s1 = succ[state]                                                 # [A, Aj]
    if s1.max() >= planner.n_interior or succ[s1].max() >= planner.n_interior:
        return None
    s2 = succ[s1]                                                    # [A, Aj, A', Aj']
    gamma = planner.config.params.gamma
    p = np.array([t[0] for t in types])                              # [K]
    psi = np.stack([t[1] for t in types])                            # [K, M, Aj]
    psi0, psi1 = psi[:, state], psi[:, s1]                           # [K, Aj], [K, A, Aj, Aj']
    joint0 = p[:, None] * psi0                                       # [K, Aj]
    P0 = joint0.sum(0)
    p1 = joint0 / np.maximum(P0, 1e-300)                             # [K, Aj]
    joint1 = p1[:, None, :, None] * psi1                             # [K, A, Aj, Aj']
    P1 = joint1.sum(0)                                               # [A, Aj, Aj']
    p2 = joint1 / np.maximum(P1, 1e-300)
    if values is None:
        Q2 = np.stack([t[2][s2] for t in types])                     # [K, A, Aj, A', Aj', A'']
        U = np.einsum("kaij,kaibjc->aibjc", p2, Q2).max(-1)          # [A, Aj, A', Aj']
    else:
        U = _decide_at(planner, agent, s2, types, p2, psi[:, s2], values)
    inner = (np.einsum("kaij,kaibj->aib", joint1, _rewards_at(planner, agent, s1, types))
             + gamma * np.einsum("aij,aibj->aib", P1, U))            # [A, Aj, A']
    W = inner.max(-1)                                                # [A, Aj]
    R0 = _rewards_at(planner, agent, np.array([state]), types)[:, 0]  # [K, A, Aj]
    return np.einsum("kj,kaj->a", joint0, R0) + gamma * (P0[None, :] * W).sum(-1)


def _rewards_at(planner, agent: int, rows: np.ndarray, types: list[Type]) -> np.ndarray:
    """Each type's reward at the interior states ``rows``: ``[K, *rows.shape, A, Aj]``."""
    return np.stack([planner.reward_array(t[3], agent, rows.ravel()).reshape(rows.shape + (N_ACTIONS,) * 2)
                     for t in types])


def _decide_at(planner, agent: int, s2: np.ndarray, types: list[Type], p2: np.ndarray, psi2: np.ndarray,
               values: np.ndarray) -> np.ndarray:
    """`lookahead_q`'s U(s2) = max_a'' sum_k p2_k sum_j'' psi_k(a_j''|s2) [R_k + gamma V(s3)], as
    ``[A, Aj, A', Aj']`` (``p2`` ``[K, A, Aj, Aj']``, ``psi2`` ``[K, A, Aj, A', Aj', Aj'']``, V = ``values``
    ``[N]``)."""
    w2 = p2[:, :, :, None, :, None] * psi2                           # [K, A, Aj, A', Aj', Aj'']
    R2 = _rewards_at(planner, agent, s2, types)                      # [K, A, Aj, A', Aj', A'', Aj'']
    V3 = values[planner.successors(agent)[s2]]                       # [A, Aj, A', Aj', A'', Aj'']
    q2 = (np.einsum("kaibjl,kaibjcl->aibjc", w2, R2)
          + planner.config.params.gamma * np.einsum("aibjl,aibjcl->aibjc", w2.sum(0), V3))
    return q2.max(-1)
