"""Bellman backups against closed forms and brute force on tiny MDPs."""

import numpy as np
import pytest

from socialmdp.planning.bellman import (
    check_policy,
    exact_q,
    expected_reward,
    finite_horizon_q,
    gather,
    policy_evaluation,
    row_max,
    softmax_policy,
)


def tiny_mdp(seed=0, n=7, a=3):
    rng = np.random.default_rng(seed)
    succ = rng.integers(0, n, size=(n, a, a))
    R = rng.normal(size=(n, a, a))
    pi_j = rng.dirichlet(np.ones(a), size=n)
    return succ, R, pi_j


def test_policy_evaluation_matches_the_closed_form():
    succ, R, pi_j = tiny_mdp()
    gamma = 0.9
    n = succ.shape[0]
    policy = np.arange(n) % succ.shape[1]
    Rbar = expected_reward(R, pi_j)
    P = np.zeros((n, n))
    for s in range(n):
        for j in range(succ.shape[2]):
            P[s, succ[s, policy[s], j]] += pi_j[s, j]
    closed = np.linalg.solve(np.eye(n) - gamma * P, Rbar[np.arange(n), policy])
    np.testing.assert_allclose(policy_evaluation(succ, Rbar, pi_j, policy, gamma), closed, rtol=1e-10)


def test_exact_q_satisfies_bellman_optimality_and_beats_every_policy():
    succ, R, pi_j = tiny_mdp(seed=3)
    gamma = 0.95
    Rbar = expected_reward(R, pi_j)
    Q = exact_q(succ, Rbar, pi_j, gamma)
    V = Q.max(axis=1)
    backup = Rbar + gamma * np.einsum("sij,sj->si", V[succ], pi_j)
    np.testing.assert_allclose(Q, backup, atol=1e-9)
    # brute force over all deterministic policies of a 7-state, 3-action MDP (3^7 = 2187)
    n, a = Rbar.shape
    best = np.full(n, -np.inf)
    for k in range(a ** n):
        policy = np.array([(k // a ** s) % a for s in range(n)])
        best = np.maximum(best, policy_evaluation(succ, Rbar, pi_j, policy, gamma))
    np.testing.assert_allclose(V, best, atol=1e-9)


def test_finite_horizon_converges_to_the_exact_values():
    succ, R, pi_j = tiny_mdp(seed=5)
    gamma = 0.8
    Rbar = expected_reward(R, pi_j)
    exact = exact_q(succ, Rbar, pi_j, gamma)
    Q = finite_horizon_q(succ, Rbar, pi_j, np.zeros(succ.shape[0]), gamma, sweeps=200)
    np.testing.assert_allclose(Q, exact, atol=1e-8)
    # one sweep from zero values is the immediate reward
    Q1 = finite_horizon_q(succ, Rbar, pi_j, np.zeros(succ.shape[0]), gamma, sweeps=1)
    np.testing.assert_allclose(Q1, Rbar)


def test_leaves_keep_their_values():
    """The last rows are leaves: only the interior is backed up, and it sees the leaves' fixed values."""
    succ, R, pi_j = tiny_mdp(seed=1)
    n, m, gamma = succ.shape[0], 4, 0.9
    values = np.arange(n, dtype=float)
    Rbar = expected_reward(R, pi_j)
    Q = finite_horizon_q(succ[:m], Rbar[:m], pi_j[:m], values, gamma, sweeps=1)
    assert Q.shape == (m, succ.shape[1])
    expected = Rbar[0] + gamma * (values[succ[0]] * pi_j[0][None, :]).sum(axis=1)
    np.testing.assert_allclose(Q[0], expected)
    # three sweeps over the interior = three full-size sweeps with the leaves reset after each
    V = values.copy()
    for _ in range(3):
        full = Rbar + gamma * np.einsum("sij,sj->si", V[succ], pi_j)
        V = np.where(np.arange(n) < m, full.max(axis=1), values)
    Q3 = finite_horizon_q(succ[:m], Rbar[:m], pi_j[:m], values, gamma, sweeps=3)
    np.testing.assert_array_equal(Q3, full[:m])


def test_gather_is_fancy_indexing_with_the_same_layout():
    succ, _, _ = tiny_mdp(seed=4, n=9, a=5)
    V = np.random.default_rng(4).normal(size=9)
    for index in (succ, succ.transpose(0, 2, 1), succ[:4].transpose(0, 2, 1)):
        out, ref = gather(V, index), V[index]
        np.testing.assert_array_equal(out, ref)
        assert out.strides == ref.strides                 # einsum sums in an order that follows strides


def test_row_max_is_the_row_maximum():
    Q = np.random.default_rng(3).normal(size=(50, 5))
    Q[7] = [-0.0, -1.0, np.inf, 2.0, 2.0]
    np.testing.assert_array_equal(row_max(Q), Q.max(axis=1))
    np.testing.assert_array_equal(row_max(Q[:, :1]), Q[:, 0])


def test_softmax_policy_rows_and_temperature():
    Q = np.array([[1.0, 2.0, 3.0], [0.0, 0.0, 0.0]])
    pi = softmax_policy(Q, tau=2.0)
    check_policy(pi)
    assert pi[0, 2] == pytest.approx(np.exp(6) / np.exp([2, 4, 6]).sum())
    np.testing.assert_allclose(pi[1], 1 / 3)
    with pytest.raises(ValueError, match="row 0 sums to"):
        check_policy(np.array([[0.5, 0.6]]))
