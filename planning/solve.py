"""Exact solvers for a PaddedMDP: value iteration and policy iteration.

Value iteration stops on the sup norm of the change, max |V_new - V| < eps (1 - gamma) / (2 gamma),
which makes the greedy policy eps-optimal. (The DAC-MDP authors' code stopped on the signed
max(V_new - V): with all-negative rewards V only decreases, so it ended after one backup.)
Plain VI needs ~1/(1 - gamma) log(1/eps) sweeps, ~13,000 at gamma = 0.999; policy iteration
evaluates each policy with one sparse linear solve of (I - gamma P_pi) V = R_pi and needs a
handful of iterations, so `solve` picks it for gamma >= 0.99.
"""
from __future__ import annotations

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


@dataclass
class Solution:
    V: np.ndarray  # (S,)
    Q: np.ndarray  # (S, A) = R + gamma P V for the returned V
    policy: np.ndarray  # (S,) greedy action
    iterations: int  # VI sweeps or PI improvement steps
    residual: float  # Bellman residual max_s |max_a Q(s, a) - V(s)|
    converged: bool
    method: str
    gamma: float


def _check_gamma(gamma: float) -> None:
    if not 0 <= gamma < 1:
        raise ValueError(f"gamma must lie in [0, 1), got {gamma}")


def q_values(mdp: PaddedMDP, V: np.ndarray, gamma: float) -> np.ndarray:
    """One Bellman backup: Q = R + gamma P V, (S, A)."""
    return mdp.expected_reward + gamma * (mdp.transitions @ V).reshape(mdp.n_states, -1)


def _finish(mdp: PaddedMDP, V: np.ndarray, gamma: float, iterations: int, converged: bool,
            method: str, policy: np.ndarray | None = None) -> Solution:
    Q = q_values(mdp, V, gamma)
    if policy is None:
        policy = Q.argmax(axis=1)
    residual = float(np.max(np.abs(Q.max(axis=1) - V)))
    return Solution(V=V, Q=Q, policy=policy, iterations=iterations, residual=residual,
                    converged=converged, method=method, gamma=gamma)


def value_iteration(mdp: PaddedMDP, gamma: float, eps: float = 1e-6,
                    max_iter: int = 100_000, V0: np.ndarray | None = None) -> Solution:
    """Synchronous VI from V0 (zeros) until the sup norm of the change is small enough."""
    _check_gamma(gamma)
    threshold = eps * (1 - gamma) / (2 * gamma) if gamma > 0 else np.inf
    V = np.zeros(mdp.n_states) if V0 is None else np.array(V0, dtype=np.float64)
    P, R = mdp.transitions, mdp.expected_reward.reshape(-1)
    for sweep in range(1, max_iter + 1):
        V_new = (R + gamma * (P @ V)).reshape(mdp.n_states, -1).max(axis=1)
        change = float(np.max(np.abs(V_new - V)))  # the sup norm, never the signed max
        V = V_new
        if change < threshold:
            return _finish(mdp, V, gamma, sweep, True, "value_iteration")
    return _finish(mdp, V, gamma, max_iter, False, "value_iteration")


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
    if linear_solver not in ("auto", "direct", "bicgstab"):
        raise ValueError(f"linear_solver must be 'auto', 'direct' or 'bicgstab', "
                         f"got {linear_solver!r}")
    rows = np.arange(mdp.n_states) * mdp.n_actions + policy
    R_pi = mdp.expected_reward.reshape(-1)[rows]
    system = sp.identity(mdp.n_states, format="csr") - gamma * mdp.transitions[rows]
    V = None
    if linear_solver != "direct":
        V, info = bicgstab(system, R_pi, x0=V0, rtol=BICGSTAB_RTOL, atol=0.0,
                           maxiter=BICGSTAB_MAXITER)
        if info != 0 and linear_solver == "bicgstab":
            raise RuntimeError(f"bicgstab did not converge (info={info}); "
                               f"use linear_solver='direct' or 'auto'")
        V = V if info == 0 else None
    if V is None:
        V = spsolve(system.tocsc(), R_pi)
    V = np.asarray(V, dtype=np.float64)
    error_bound = float(np.max(np.abs(system @ V - R_pi))) / (1 - gamma)
    return V, error_bound


def policy_iteration(mdp: PaddedMDP, gamma: float, max_iter: int = 1000,
                     policy0: np.ndarray | None = None,
                     linear_solver: LinearSolver = "auto") -> Solution:
    """Howard's policy iteration; starts from the greedy policy of R unless policy0 is given."""
    _check_gamma(gamma)
    # bicgstab's vector dot products are too small for threaded BLAS: on 2 busy cores OpenBLAS
    # threads made a 10k-state solve take 0.5-19 s instead of 0.1 s (bench/bench_dacmdp.py).
    with threadpool_limits(limits=1, user_api="blas"):
        return _policy_iteration(mdp, gamma, max_iter, policy0, linear_solver)


def _policy_iteration(mdp: PaddedMDP, gamma: float, max_iter: int,
                      policy0: np.ndarray | None, linear_solver: LinearSolver) -> Solution:
    R = mdp.expected_reward
    policy = R.argmax(axis=1) if policy0 is None else np.asarray(policy0, dtype=np.int64)
    states = np.arange(mdp.n_states)
    V = None
    for iteration in range(1, max_iter + 1):
        V, error_bound = evaluate_policy(mdp, policy, gamma, linear_solver, V0=V)
        Q = q_values(mdp, V, gamma)
        best = Q.argmax(axis=1)
        # Switch only on an improvement larger than rounding and the evaluation error: ties
        # between equally good actions must not make PI cycle.
        tolerance = np.maximum(1e-12 * np.maximum(1.0, np.abs(V)), 4 * error_bound)
        improves = Q[states, best] > Q[states, policy] + tolerance
        if not improves.any():
            return _finish(mdp, V, gamma, iteration, True, "policy_iteration", policy)
        policy = np.where(improves, best, policy)
    return _finish(mdp, V, gamma, max_iter, False, "policy_iteration", policy)


def solve(mdp: PaddedMDP, gamma: float | None = None, method: Method = "auto",
          eps: float = 1e-6, linear_solver: LinearSolver = "auto") -> Solution:
    """Solve with mdp.config.gamma by default; 'auto' uses PI for gamma >= 0.99, else VI."""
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
