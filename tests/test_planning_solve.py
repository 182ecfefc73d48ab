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


# -- against an independent solver (pymdptoolbox, a test dependency) --------------------------

def toolbox_mdps():
    """Small random MDPs, a few seeds, and one DAC-MDP: the MDP objects both solvers get."""
    mdps = [(f"random seed {seed}", random_mdp(S=40, A=3, k=4, seed=seed)) for seed in range(3)]
    dac = build_mdp(random_walks(300, d=2, n_actions=3, seed=5), DACMDPConfig())
    return mdps + [("dac-mdp", dac)]


@pytest.mark.parametrize("gamma", [0.9, 0.99, 0.999])
def test_values_agree_with_pymdptoolbox(gamma):
    from planning.bench_solver import toolbox_values

    for name, mdp in toolbox_mdps():
        reference = toolbox_values(mdp, gamma)
        assert reference.shape == (mdp.n_states,), name
        for sol in (value_iteration(mdp, gamma, eps=1e-7), policy_iteration(mdp, gamma),
                    policy_iteration(mdp, gamma, eps=1e-6)):
            assert sol.converged, (name, sol.method)
            np.testing.assert_allclose(sol.V, reference, atol=1e-6, rtol=0,
                                       err_msg=f"{name}, {sol.method}")


def test_toolbox_arrays_are_our_model():
    from planning.bench_solver import toolbox_arrays

    mdp = random_mdp(S=7, A=3, k=4, seed=1)
    P, R = toolbox_arrays(mdp)
    dense_P, dense_R = dense(mdp)  # np.add.at: repeated successors add up
    assert len(P) == 3 and R.shape == (7, 3)
    for a in range(3):
        np.testing.assert_allclose(P[a].toarray(), dense_P[:, a, :], atol=1e-15)
    np.testing.assert_allclose(R, dense_R, atol=1e-15)


def test_toolbox_refuses_large_mdps():
    from planning.bench_solver import TOOLBOX_MAX_STATES, toolbox_values

    mdp = random_mdp(S=TOOLBOX_MAX_STATES + 1, A=2, k=2, seed=0)
    with pytest.raises(ValueError, match="dense"):
        toolbox_values(mdp, 0.9)


# -- policy iteration's inexact evaluations and stopping rule ---------------------------------

def test_eps_bounds_the_value_error_of_policy_iteration():
    mdp = build_mdp(random_walks(3000, d=3, n_actions=4, seed=6), DACMDPConfig())
    gamma = 0.999
    exact = policy_iteration(mdp, gamma, linear_solver="direct")
    for eps in (1e-1, 1e-3):
        sol = policy_iteration(mdp, gamma, eps=eps)
        assert sol.converged and sol.residual <= eps * (1 - gamma)
        assert np.max(np.abs(sol.V - exact.V)) <= eps


def test_inexact_evaluations_save_linear_iterations(monkeypatch):
    from planning import solve as solve_module

    mdp = build_mdp(random_walks(4000, d=3, n_actions=4, seed=2), DACMDPConfig())
    inexact = policy_iteration(mdp, 0.999)
    monkeypatch.setattr(solve_module, "INEXACT_FORCING", 0.0)  # every evaluation exact
    exact = policy_iteration(mdp, 0.999)
    np.testing.assert_allclose(inexact.V, exact.V, atol=1e-8)
    assert inexact.residual < 1e-8 and exact.residual < 1e-8
    assert inexact.linear_iterations < 0.7 * exact.linear_iterations


def test_evaluations_are_exact_after_inexact_steps_run_out(monkeypatch):
    from planning import solve as solve_module

    tolerances = []
    solve_system = solve_module._solve_system

    def recording(*args):
        tolerances.append(args[5])
        return solve_system(*args)
    monkeypatch.setattr(solve_module, "_solve_system", recording)
    mdp = build_mdp(random_walks(4000, d=3, n_actions=4, seed=2), DACMDPConfig())
    oracle = policy_iteration(mdp, 0.999, linear_solver="direct")
    assert all(atol == 0 for atol in tolerances)  # a direct solve is exact from the start
    for max_steps in (solve_module.INEXACT_MAX_STEPS, 2):
        monkeypatch.setattr(solve_module, "INEXACT_MAX_STEPS", max_steps)
        tolerances.clear()
        sol = policy_iteration(mdp, 0.999)
        assert sol.converged and sol.iterations == len(tolerances)
        np.testing.assert_allclose(sol.V, oracle.V, atol=1e-8)
        inexact = [atol > 0 for atol in tolerances]
        assert inexact[-1] is False  # converged on an exact evaluation
        assert inexact == sorted(inexact, reverse=True)  # never inexact again once exact
        assert sum(inexact) > 2 if max_steps > 2 else sum(inexact) == 2


def test_policy_system_is_i_minus_gamma_p_pi():
    from planning.solve import policy_system

    mdp = random_mdp(S=9, A=3, k=4, seed=8)
    policy = np.random.default_rng(0).integers(3, size=9)
    system, R_pi = policy_system(mdp, policy, 0.9)
    P, R = dense(mdp)
    np.testing.assert_allclose(system.toarray(), np.eye(9) - 0.9 * P[np.arange(9), policy],
                               atol=1e-15)
    np.testing.assert_allclose(R_pi, R[np.arange(9), policy], atol=1e-15)


def test_bad_solver_arguments_are_refused():
    from planning.solve import policy_system

    mdp = random_mdp(S=10, A=2, k=2, seed=0)
    with pytest.raises(ValueError, match="policy must be"):
        policy_system(mdp, np.full(10, 2), 0.9)
    with pytest.raises(ValueError, match="policy must be"):
        policy_system(mdp, np.zeros(9, dtype=int), 0.9)
    with pytest.raises(ValueError, match="eps"):
        policy_iteration(mdp, 0.9, eps=-1.0)
    with pytest.raises(ValueError, match="linear_solver"):
        policy_iteration(mdp, 0.9, linear_solver="cg")
    with pytest.raises(ValueError, match="max_seconds"):
        value_iteration(mdp, 0.9, max_seconds=0)


def test_value_iteration_stops_at_its_time_cap():
    mdp = random_mdp(S=30, A=2, k=3, seed=0)
    sol = value_iteration(mdp, 0.999, eps=1e-12, max_seconds=1e-9)  # over after one sweep
    assert not sol.converged and sol.iterations == 1
