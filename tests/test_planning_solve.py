import itertools

import numpy as np
import pytest

from planning.dacmdp import DACMDPConfig, PaddedMDP, build_mdp
from planning.solve import (evaluate_policy, policy_iteration, q_values, solve,
                            value_iteration)
from planning.toy_worlds import random_walks


def random_mdp(S, A, k, seed, reward_low=-1.0, reward_high=1.0):
    rng = np.random.default_rng(seed)
    weight = rng.random((S, A, k))
    return PaddedMDP(next_state=rng.integers(S, size=(S, A, k)),
                     weight=weight / weight.sum(axis=-1, keepdims=True),
                     reward=rng.uniform(reward_low, reward_high, size=(S, A, k)))


def dense(mdp):
    S, A, _ = mdp.next_state.shape
    P = np.zeros((S, A, S))
    np.add.at(P, (np.arange(S)[:, None, None], np.arange(A)[None, :, None], mdp.next_state),
              mdp.weight)
    return P, (mdp.weight * mdp.reward).sum(-1)


def brute_force_optimum(mdp, gamma):
    """V* as the elementwise best of every deterministic policy's exact value (numpy solve)."""
    P, R = dense(mdp)
    S, A = R.shape
    best = np.full(S, -np.inf)
    for policy in itertools.product(range(A), repeat=S):
        rows = np.arange(S), np.array(policy)
        V = np.linalg.solve(np.eye(S) - gamma * P[rows], R[rows])
        best = np.maximum(best, V)
    return best


def dense_policy_value(mdp, policy, gamma):
    P, R = dense(mdp)
    rows = np.arange(len(policy)), policy
    return np.linalg.solve(np.eye(len(policy)) - gamma * P[rows], R[rows])


@pytest.mark.parametrize("gamma", [0.0, 0.5, 0.9, 0.99])
@pytest.mark.parametrize("seed", [0, 1])
def test_solvers_match_brute_force_oracle(gamma, seed):
    mdp = random_mdp(S=6, A=3, k=2, seed=seed)
    V_star = brute_force_optimum(mdp, gamma)
    for sol in (value_iteration(mdp, gamma, eps=1e-8),
                policy_iteration(mdp, gamma, linear_solver="direct"),
                policy_iteration(mdp, gamma, linear_solver="bicgstab")):
        np.testing.assert_allclose(sol.V, V_star, atol=1e-6)
        # The returned policy is optimal, not just the values.
        np.testing.assert_allclose(dense_policy_value(mdp, sol.policy, gamma), V_star, atol=1e-6)


@pytest.mark.parametrize("gamma", [0.9, 0.99, 0.999])
def test_bellman_optimality_and_agreement_on_larger_mdps(gamma):
    mdp = random_mdp(S=300, A=4, k=5, seed=7)
    P, R = dense(mdp)
    vi = value_iteration(mdp, gamma, eps=1e-7)
    pi = policy_iteration(mdp, gamma, linear_solver="direct")
    for sol in (vi, pi):
        Q = R + gamma * P @ sol.V  # dense numpy, independent of the solver's sparse code
        np.testing.assert_allclose(Q, sol.Q, atol=1e-9)
        assert np.max(np.abs(Q.max(axis=1) - sol.V)) < 1e-6
        assert sol.residual < 1e-6 and sol.converged
    np.testing.assert_allclose(vi.V, pi.V, atol=1e-6)


def test_all_negative_rewards_do_not_stop_after_one_backup():
    # Every reward is negative, so V only decreases from 0: the signed max(V_new - V) is
    # negative after the first backup and a signed stopping rule would return V = R.max(1).
    mdp = random_mdp(S=50, A=3, k=3, seed=3, reward_low=-2.0, reward_high=-1.0)
    gamma, eps = 0.9, 1e-6
    one_backup = mdp.expected_reward.max(axis=1)
    assert np.max(one_backup - 0.0) < eps * (1 - gamma) / (2 * gamma)  # signed rule: stop
    sol = value_iteration(mdp, gamma, eps=eps)
    assert sol.iterations > 50
    oracle = policy_iteration(mdp, gamma, linear_solver="direct")
    np.testing.assert_allclose(sol.V, oracle.V, atol=eps)
    assert np.all(sol.V < one_backup - 1.0)  # far below the one-backup answer


def test_constant_negative_reward_has_geometric_value():
    S, A, k = 20, 2, 3
    rng = np.random.default_rng(0)
    mdp = PaddedMDP(next_state=rng.integers(S, size=(S, A, k)), weight=np.full((S, A, k), 1 / k),
                    reward=np.full((S, A, k), -1.0))
    sol = value_iteration(mdp, 0.99, eps=1e-6)
    np.testing.assert_allclose(sol.V, -100.0, atol=1e-6)


def test_policy_iteration_is_fast_at_gamma_0999_on_a_dac_mdp():
    mdp = build_mdp(random_walks(4000, d=4, n_actions=4, seed=2), DACMDPConfig())
    sol = policy_iteration(mdp, 0.999)
    assert sol.converged and sol.iterations < 30 and sol.residual < 1e-8
    direct = policy_iteration(mdp, 0.999, linear_solver="direct")
    np.testing.assert_allclose(sol.V, direct.V, atol=1e-6)
    # The values are the exact values of the returned policy.
    V, bound = evaluate_policy(mdp, sol.policy, 0.999, linear_solver="direct")
    np.testing.assert_allclose(sol.V, V, atol=1e-6)


def test_vi_and_pi_agree_on_a_dac_mdp():
    mdp = build_mdp(random_walks(2000, d=3, n_actions=4, seed=4), DACMDPConfig())
    for gamma in (0.9, 0.99):
        vi, pi = value_iteration(mdp, gamma, eps=1e-7), policy_iteration(mdp, gamma)
        np.testing.assert_allclose(vi.V, pi.V, atol=1e-6)
        np.testing.assert_allclose(q_values(mdp, pi.V, gamma).max(axis=1), pi.V, atol=1e-8)


def test_auto_picks_policy_iteration_for_large_gamma():
    mdp = build_mdp(random_walks(500, d=2, n_actions=2, seed=0), DACMDPConfig(gamma=0.99))
    assert solve(mdp).method == "policy_iteration" and solve(mdp).gamma == 0.99
    assert solve(mdp, gamma=0.9).method == "value_iteration"
    with pytest.raises(ValueError, match="method"):
        solve(mdp, method="simplex")
    with pytest.raises(ValueError, match="gamma"):
        value_iteration(mdp, 1.0)


def test_value_iteration_reports_non_convergence():
    mdp = random_mdp(S=30, A=2, k=3, seed=0)
    sol = value_iteration(mdp, 0.99, eps=1e-9, max_iter=5)
    assert not sol.converged and sol.iterations == 5
