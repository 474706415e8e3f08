"""Bellman backups on a `StateGraph` with the other robot's policy fixed (Eq. 3-4).

One shape convention throughout, from the solving agent's point of view ("own first"):

    succ[s, a_i, a_j]   successor state index         int   [N, A, A]
    R[s, a_i, a_j]      immediate reward              float [N, A, A]
    pi_j[s, a_j]        the other's policy            float [N, A]   (rows sum to 1)
    Rbar[s, a_i]        = sum_j pi_j[s, a_j] R[s, a_i, a_j]
    Q[s, a_i]           = Rbar[s, a_i] + gamma * sum_j pi_j[s, a_j] V[succ[s, a_i, a_j]]
    V[s]                = max_a Q[s, a]

`finite_horizon_q` runs H synchronous sweeps over the interior states with leaf values held
fixed (an H-step lookahead at the root, exact values beyond); `exact_q` solves the infinite-horizon MDP on a
closed graph by policy iteration, each evaluation the closed form (I - gamma P_pi)^-1 R_pi.
"""

from __future__ import annotations

import numpy as np
from scipy.sparse import csr_matrix, identity
from scipy.sparse.linalg import spsolve


def check_policy(pi: np.ndarray, name: str = "pi") -> None:
    """Raise ValueError unless ``pi`` is a finite row-stochastic ``[N, A]`` array."""
    if pi.ndim != 2:
        raise ValueError(f"{name} must be [N, A], got shape {pi.shape}")
    if not np.all(np.isfinite(pi)) or np.any(pi < 0):
        raise ValueError(f"{name} has negative or non-finite entries")
    bad = np.flatnonzero(np.abs(pi.sum(axis=1) - 1.0) > 1e-6)
    if bad.size:
        raise ValueError(f"{name} rows must sum to 1; row {bad[0]} sums to {pi[bad[0]].sum():.6f}")


def row_max(Q: np.ndarray) -> np.ndarray:
    """``max_a Q[s, a]`` ``[N]`` of ``Q [N, A]``, one column at a time.

    The same numbers as ``Q.max(axis=1)`` (a maximum rounds nothing), about 15 times faster on
    the planner's ``[N, 5]`` arrays: numpy reduces a short contiguous axis row by row.
    """
    out = Q[:, 0].copy()
    for a in range(1, Q.shape[1]):
        np.maximum(out, Q[:, a], out=out)
    return out


def expected_reward(R: np.ndarray, pi_j: np.ndarray) -> np.ndarray:
    """``Rbar[s, a_i] = sum_j pi_j[s, a_j] R[s, a_i, a_j]``."""
    return np.einsum("sij,sj->si", R, pi_j)


def backup(V: np.ndarray, succ: np.ndarray, Rbar: np.ndarray, pi_j: np.ndarray, gamma: float) -> np.ndarray:
    """One Bellman backup: ``Q[s, a_i] = Rbar[s, a_i] + gamma sum_j pi_j[s, a_j] V[succ[s, a_i, a_j]]``."""
    return Rbar + gamma * np.einsum("sij,sj->si", gather(V, succ), pi_j)


def gather(V: np.ndarray, succ: np.ndarray) -> np.ndarray:
    """``V[succ]`` ``[N, A, A]``, laid out in memory as ``succ`` is.

    Red's own-first successors are a transposed view of the graph's; numpy gathers through such a
    view about three times slower than through the contiguous array and gives the same array as
    gathering through that one and transposing back, which is what this does.
    """
    if succ.ndim == 3 and not succ.flags.c_contiguous and succ.transpose(0, 2, 1).flags.c_contiguous:
        return V[succ.transpose(0, 2, 1)].transpose(0, 2, 1)
    return V[succ]


def loop_probability(succ: np.ndarray, pi_j: np.ndarray) -> np.ndarray:
    """``p[s, a_i] = sum_j pi_j[s, a_j] 1[succ[s, a_i, a_j] = s]``: the chance of coming back to s at once
    (e.g. both robots waiting), ``[M, A]`` for the ``M = succ.shape[0]`` interior states."""
    home = succ == np.arange(succ.shape[0])[:, None, None]
    return np.einsum("sij,sj->si", home, pi_j)


def close_loops(Q: np.ndarray, V: np.ndarray, p: np.ndarray, gamma: float) -> np.ndarray:
    """A backup ``Q [M, A]`` with each state's self-loop solved in closed form.

    ``Q[s, a] = c[s, a] + gamma p[s, a] V[s]``, where ``c`` is the rest of the backup, has the fixed point
    ``V*(s) = max_a c[s, a] / (1 - gamma p[s, a])`` in ``V[s]``; returns ``c + gamma p V*``. A state that
    the modelled robots leave unchanged is thus valued as staying for ever, not by a lookahead one step
    shallower than its other actions'."""
    m = Q.shape[0]
    c = Q - gamma * p * V[:m, None]
    v_star = row_max(c / (1.0 - gamma * p))
    return c + gamma * p * v_star[:, None]


def finite_horizon_q(succ: np.ndarray, Rbar: np.ndarray, pi_j: np.ndarray, leaf_values: np.ndarray,
                     gamma: float, sweeps: int, closed_loops: bool = False) -> np.ndarray:
    """Q of the interior states after ``sweeps`` backups from ``V = leaf_values``, leaves held there.

    The states are ``N = leaf_values.size``; the first ``M = succ.shape[0]`` are interior (their
    successors known), the rest are leaves, whose value stays ``leaf_values`` (a leaf's own Q is
    never needed: beyond the search only its estimated value counts). Every backup is
    ``Q[s, a_i] = Rbar[s, a_i] + gamma sum_j pi_j[s, a_j] V[succ[s, a_i, a_j]]`` over the interior,
    then ``V[:M] = max_a Q``.

    Args:
        succ: ``[M, A, A]`` own-first successors, indices into the N states.
        Rbar: ``[M, A]`` expected immediate reward.
        pi_j: ``[M, A]`` the other's policy.
        leaf_values: ``[N]`` values beyond the horizon (used as the initial V everywhere).
        gamma: Discount.
        sweeps: Number of backups (the horizon).
        closed_loops: Solve each state's self-loop in closed form in every backup (`close_loops`).

    Returns:
        ``[M, A]`` Q values of the interior states.
    """
    m = succ.shape[0]
    p = loop_probability(succ, pi_j) if closed_loops else None

    def sweep(V: np.ndarray) -> np.ndarray:
        Q = backup(V, succ, Rbar, pi_j, gamma)
        return Q if p is None else close_loops(Q, V, p, gamma)

    V = leaf_values.astype(float).copy()
    Q = sweep(V)
    for _ in range(sweeps - 1):
        V[:m] = row_max(Q)
        Q = sweep(V)
    return Q


def policy_evaluation(succ: np.ndarray, Rbar: np.ndarray, pi_j: np.ndarray, policy: np.ndarray,
                      gamma: float) -> np.ndarray:
    """Closed form ``V = (I - gamma P_pi)^-1 R_pi`` for a deterministic own policy ``[N]``."""
    n, a = Rbar.shape
    rows = np.arange(n)
    nxt = succ[rows, policy, :]                                  # [N, A_j]
    P = csr_matrix((pi_j.ravel(), (np.repeat(rows, pi_j.shape[1]), nxt.ravel())), shape=(n, n))
    A = (identity(n, format="csc") - gamma * P.tocsc())
    return np.asarray(spsolve(A, Rbar[rows, policy]))


def exact_q(succ: np.ndarray, Rbar: np.ndarray, pi_j: np.ndarray, gamma: float,
            init_values: np.ndarray | None = None, max_iter: int = 200) -> np.ndarray:
    """Infinite-horizon Q on a closed graph (no leaves) by policy iteration.

    Each iteration evaluates the current greedy policy exactly and improves it; a state keeps
    its action unless another is better by more than 1e-10, so the loop ends.
    """
    V = np.zeros(succ.shape[0]) if init_values is None else init_values.astype(float)
    Q = backup(V, succ, Rbar, pi_j, gamma)
    policy = Q.argmax(axis=1)
    for _ in range(max_iter):
        V = policy_evaluation(succ, Rbar, pi_j, policy, gamma)
        Q = backup(V, succ, Rbar, pi_j, gamma)
        rows = np.arange(Q.shape[0])
        better = row_max(Q) > Q[rows, policy] + 1e-10
        if not better.any():
            return Q
        policy = np.where(better, Q.argmax(axis=1), policy)
    raise RuntimeError(f"policy iteration did not converge in {max_iter} iterations")


def softmax_policy(Q: np.ndarray, tau: float) -> np.ndarray:
    """Eq. 7: ``psi[s, a] = exp(tau Q[s, a]) / sum_b exp(tau Q[s, b])``."""
    z = tau * (Q - row_max(Q)[:, None])
    e = np.exp(z)
    return e / e.sum(axis=1, keepdims=True)
