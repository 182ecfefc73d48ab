"""Exact solvers for a PaddedMDP: value iteration and policy iteration.

Value iteration stops on the sup norm of the change, max |V_new - V| < eps (1 - gamma) / (2 gamma),
which makes the greedy policy eps-optimal. (The DAC-MDP authors' code stopped on the signed
max(V_new - V): with all-negative rewards V only decreases, so it ended after one backup.)
Plain VI needs ~1/(1 - gamma) log(1/eps) sweeps, ~13,000 at gamma = 0.999, on tasks that never
end (where every episode ends within a few dozen steps, about that many: docs/planning.md,
'Solver performance'); policy iteration evaluates each policy with one sparse linear solve of
(I - gamma P_pi) V = R_pi and needs a handful of iterations, so `solve` picks it for
gamma >= 0.99. The solves are inexact while the policy is still changing (an inexact Newton
method: each to a fraction of the last Bellman residual) and exact at the end;
`mhc bench solver` (planning/bench_solver.py) times both methods.
"""
from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Literal

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import bicgstab, spsolve
from threadpoolctl import threadpool_limits

from planning.dacmdp import PaddedMDP

Method = Literal["auto", "value_iteration", "policy_iteration"]
LinearSolver = Literal["auto", "direct", "bicgstab"]
PI_MIN_GAMMA = 0.99  # 'auto' switches from value iteration to policy iteration here
BICGSTAB_RTOL = 1e-12
BICGSTAB_MAXITER = 10_000
# While the policy still changes, an evaluation stops once its residual's RMS over the states is
# this fraction of the last Bellman residual (max norm): a policy that will change anyway needs
# no exact value. 1e-4 took 2-4x fewer bicgstab iterations than exact solves (100k-1M states,
# gamma 0.99-0.999) in as many PI steps; at 1M states 1e-3 took 3x the steps and 1e-2 7x.
INEXACT_FORCING = 1e-4
INEXACT_MAX_STEPS = 30  # policy changes on inexact values; exact evaluations after that


@dataclass
class Solution:
    V: np.ndarray  # (S,)
    Q: np.ndarray  # (S, A) = R + gamma P V for the returned V
    policy: np.ndarray  # (S,) greedy action
    iterations: int  # VI sweeps or PI policy evaluations
    residual: float  # Bellman residual max_s |max_a Q(s, a) - V(s)|
    converged: bool
    method: str
    gamma: float
    linear_iterations: int = 0  # bicgstab iterations over all of PI's evaluations


def _check_gamma(gamma: float) -> None:
    if not 0 <= gamma < 1:
        raise ValueError(f"gamma must lie in [0, 1), got {gamma}")


def q_values(mdp: PaddedMDP, V: np.ndarray, gamma: float) -> np.ndarray:
    """One Bellman backup: Q = R + gamma P V, (S, A)."""
    return mdp.expected_reward + gamma * (mdp.transitions @ V).reshape(mdp.n_states, -1)


def _finish(mdp: PaddedMDP, V: np.ndarray, gamma: float, iterations: int, converged: bool,
            method: str, policy: np.ndarray | None = None, Q: np.ndarray | None = None,
            linear_iterations: int = 0) -> Solution:
    Q = q_values(mdp, V, gamma) if Q is None else Q
    if policy is None:
        policy = Q.argmax(axis=1)
    residual = float(np.max(np.abs(Q.max(axis=1) - V)))
    return Solution(V=V, Q=Q, policy=policy, iterations=iterations, residual=residual,
                    converged=converged, method=method, gamma=gamma,
                    linear_iterations=linear_iterations)


def value_iteration(mdp: PaddedMDP, gamma: float, eps: float = 1e-6,
                    max_iter: int = 100_000, V0: np.ndarray | None = None,
                    max_seconds: float | None = None) -> Solution:
    """Synchronous VI from V0 (zeros) until the sup norm of the change is small enough.

    Stops unconverged after max_iter sweeps or, if given, max_seconds of wall time.
    """
    _check_gamma(gamma)
    if max_seconds is not None and not max_seconds > 0:
        raise ValueError(f"max_seconds must be positive, got {max_seconds}")
    threshold = eps * (1 - gamma) / (2 * gamma) if gamma > 0 else np.inf
    V = np.zeros(mdp.n_states) if V0 is None else np.array(V0, dtype=np.float64)
    P, R = mdp.transitions, mdp.expected_reward.reshape(-1)
    deadline = None if max_seconds is None else time.perf_counter() + max_seconds
    for sweep in range(1, max_iter + 1):
        V_new = (R + gamma * (P @ V)).reshape(mdp.n_states, -1).max(axis=1)
        change = float(np.max(np.abs(V_new - V)))  # the sup norm, never the signed max
        V = V_new
        if change < threshold:
            return _finish(mdp, V, gamma, sweep, True, "value_iteration")
        if deadline is not None and time.perf_counter() > deadline:
            return _finish(mdp, V, gamma, sweep, False, "value_iteration")
    return _finish(mdp, V, gamma, max_iter, False, "value_iteration")


def policy_system(mdp: PaddedMDP, policy: np.ndarray,
                  gamma: float) -> tuple[sp.csr_matrix, np.ndarray]:
    """(I - gamma P_pi) as CSR and R_pi, straight from the padded arrays.

    Row s holds the diagonal and then the policy's k successors (a self-loop repeats a column;
    products add repeats up). Slicing mdp.transitions and subtracting it from an identity took
    15% of policy iteration's time at 1M states.
    """
    S, A, k = mdp.next_state.shape
    policy = np.asarray(policy)
    if policy.shape != (S,) or policy.min() < 0 or policy.max() >= A:
        raise ValueError(f"policy must be ({S},) action indices in [0, {A})")
    states = np.arange(S)
    rows = states * A + policy  # take() on (S*A, k) views gathers whole rows at once
    index_dtype = np.int32 if S * (k + 1) < 2**31 else np.int64
    successors = np.take(mdp.next_state.reshape(S * A, k), rows, axis=0)
    columns = np.hstack([states[:, None], successors], dtype=index_dtype)
    values = np.take(mdp.weight.reshape(S * A, k), rows, axis=0)
    values *= -gamma
    values = np.hstack([np.ones((S, 1)), values])
    indptr = np.arange(0, S * (k + 1) + 1, k + 1, dtype=index_dtype)
    system = sp.csr_matrix((values.reshape(-1), columns.reshape(-1), indptr), shape=(S, S))
    return system, np.take(mdp.expected_reward.reshape(-1), rows)


def _check_linear_solver(linear_solver: str) -> None:
    if linear_solver not in ("auto", "direct", "bicgstab"):
        raise ValueError(f"linear_solver must be 'auto', 'direct' or 'bicgstab', "
                         f"got {linear_solver!r}")


def _inexact_atol(residual: float, n_states: int) -> float:
    """bicgstab's atol (a 2-norm) for an RMS residual of INEXACT_FORCING * residual."""
    return INEXACT_FORCING * residual * np.sqrt(n_states)


def _solve_system(system: sp.csr_matrix, R_pi: np.ndarray, gamma: float,
                  linear_solver: LinearSolver, V0: np.ndarray | None,
                  atol: float = 0.0) -> tuple[np.ndarray, float, int]:
    """V, the rigorous bound on max |V - V_pi|, and the bicgstab iterations it took.

    atol > 0 lets bicgstab stop once the residual's 2-norm is that small (an inexact
    evaluation); 0 solves to BICGSTAB_RTOL.
    """
    V, iterations = None, 0
    if linear_solver != "direct":
        def count(_):
            nonlocal iterations
            iterations += 1
        V, info = bicgstab(system, R_pi, x0=V0, rtol=BICGSTAB_RTOL, atol=atol,
                           maxiter=BICGSTAB_MAXITER, callback=count)
        if info != 0 and linear_solver == "bicgstab":
            raise RuntimeError(f"bicgstab did not converge (info={info}); "
                               f"use linear_solver='direct' or 'auto'")
        V = V if info == 0 else None
    if V is None:
        system = system.copy()
        system.sum_duplicates()  # SuperLU wants one entry per position
        V = spsolve(system.tocsc(), R_pi)
    V = np.asarray(V, dtype=np.float64)
    error_bound = float(np.max(np.abs(system @ V - R_pi))) / (1 - gamma)
    return V, error_bound, iterations


def evaluate_policy(mdp: PaddedMDP, policy: np.ndarray, gamma: float,
                    linear_solver: LinearSolver = "auto",
                    V0: np.ndarray | None = None) -> tuple[np.ndarray, float]:
    """V_pi from (I - gamma P_pi) V = R_pi, and a bound on max |V - V_pi|.

    'direct' is scipy's spsolve (SuperLU): exact, but its fill-in explodes on kNN graphs of
    high-dimensional features (5 s per solve at 10k states with 8 features, out of reach at
    100k). 'bicgstab' is a Krylov solve warm-started from V0 (0.3 s at 100k states, gamma
    0.999). 'auto' uses bicgstab and falls back to spsolve when it does not converge. The bound
    is rigorous: |V - V_pi| <= |(I - gamma P_pi) V - R_pi| / (1 - gamma).
    """
    _check_linear_solver(linear_solver)
    _check_gamma(gamma)
    system, R_pi = policy_system(mdp, policy, gamma)
    V, error_bound, _ = _solve_system(system, R_pi, gamma, linear_solver, V0)
    return V, error_bound


def policy_iteration(mdp: PaddedMDP, gamma: float, max_iter: int = 1000,
                     policy0: np.ndarray | None = None,
                     linear_solver: LinearSolver = "auto", eps: float = 0.0) -> Solution:
    """Howard's policy iteration; starts from the greedy policy of R unless policy0 is given.

    eps = 0 runs until no action improves on exactly evaluated values. eps > 0 also stops once
    the Bellman residual is at most eps (1 - gamma), which bounds max |V - V*| by eps.
    """
    _check_gamma(gamma)
    _check_linear_solver(linear_solver)
    if not eps >= 0:
        raise ValueError(f"eps must be >= 0, got {eps}")
    if max_iter < 1:
        raise ValueError(f"max_iter must be >= 1, got {max_iter}")
    # bicgstab's vector dot products are too small for threaded BLAS: on 2 busy cores OpenBLAS
    # threads made a 10k-state solve take 0.5-19 s instead of 0.1 s (an earlier
    # bench/bench_dacmdp.py timed it).
    with threadpool_limits(limits=1, user_api="blas"):
        return _policy_iteration(mdp, gamma, max_iter, policy0, linear_solver, eps)


def _policy_iteration(mdp: PaddedMDP, gamma: float, max_iter: int,
                      policy0: np.ndarray | None, linear_solver: LinearSolver,
                      eps: float) -> Solution:
    R = mdp.expected_reward
    policy = R.argmax(axis=1) if policy0 is None else np.asarray(policy0, dtype=np.int64)
    states = np.arange(mdp.n_states)
    target = eps * (1 - gamma)
    # The first evaluation's scale: the Bellman residual of V = 0. A direct solve is exact.
    residual = float(np.max(np.abs(R.max(axis=1))))
    exact = linear_solver == "direct"
    V, Q, linear_iterations, inexact_steps = None, None, 0, 0
    for iteration in range(1, max_iter + 1):
        system, R_pi = policy_system(mdp, policy, gamma)
        atol = 0.0 if exact else _inexact_atol(residual, mdp.n_states)
        V, error_bound, n = _solve_system(system, R_pi, gamma, linear_solver, V, atol)
        linear_iterations += n
        Q = q_values(mdp, V, gamma)
        residual = float(np.max(np.abs(Q.max(axis=1) - V)))
        if residual <= target:  # then max |V - V*| <= eps
            return _finish(mdp, V, gamma, iteration, True, "policy_iteration", policy, Q,
                           linear_iterations)
        best = Q.argmax(axis=1)
        # Switch only on an improvement larger than rounding and, once evaluations are exact,
        # the evaluation error: ties between equally good actions must not make PI cycle.
        rounding = 1e-12 * np.maximum(1.0, np.abs(V))
        margin = np.maximum(rounding, 4 * error_bound) if exact else rounding
        improves = Q[states, best] > Q[states, policy] + margin
        if not improves.any():
            if exact:
                return _finish(mdp, V, gamma, iteration, True, "policy_iteration", policy, Q,
                               linear_iterations)
            exact = True  # stable under inexact values: evaluate exactly to confirm
            continue
        policy = np.where(improves, best, policy)
        # After INEXACT_MAX_STEPS changes it is plain PI, so noisy values cannot make it cycle.
        inexact_steps += 1
        exact = exact or inexact_steps >= INEXACT_MAX_STEPS
    return _finish(mdp, V, gamma, max_iter, False, "policy_iteration", policy, Q,
                   linear_iterations)


def solve(mdp: PaddedMDP, gamma: float | None = None, method: Method = "auto",
          eps: float = 1e-6, linear_solver: LinearSolver = "auto") -> Solution:
    """Solve with mdp.config.gamma by default; 'auto' uses PI for gamma >= 0.99, else VI.

    eps is VI's stopping tolerance; PI always runs to its exact fixed point here.
    """
    if gamma is None:
        if not hasattr(mdp, "config"):
            raise ValueError("gamma is required for an MDP without a DACMDPConfig")
        gamma = mdp.config.gamma
    if method == "auto":
        method = "policy_iteration" if gamma >= PI_MIN_GAMMA else "value_iteration"
    if method == "policy_iteration":
        return policy_iteration(mdp, gamma, linear_solver=linear_solver)
    if method == "value_iteration":
        return value_iteration(mdp, gamma, eps)
    raise ValueError(f"method must be 'auto', 'value_iteration' or 'policy_iteration', "
                     f"got {method!r}")
