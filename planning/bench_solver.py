"""Solver benchmark: DAC-MDP build and solve times, and each solve's error (`mhc bench solver`).

For every world and size N (core states) an MDP is built from planning.toy_worlds.random_walks
(N transitions, `dim` features, |A| actions, k neighbours), then solved at each gamma by policy
iteration (our fastest exact method: inexact-then-exact sparse evaluations) and by plain value
iteration, both to eps (VI is capped at `vi_max_seconds` and then reported with capped=true).
One more MDP per world with `wide_actions` actions is solved at min(100k, max N). Worlds:
'goal' ends the episode at the goal ball, so values settle within the few dozen steps it takes
to get there; 'stay' pays every step inside the ball and never ends, so values settle only
over ~1/(1 - gamma) steps, which is what makes plain VI slow. Every row holds:

- seconds / cpu_seconds: the solve's wall and CPU time (time.process_time, all threads), and
  build_seconds / build_cpu_seconds: build_mdp plus the CSR model, for the MDP it solved;
- sweeps: VI's sweeps, or PI's policy evaluations (with linear_iterations, bicgstab's);
- max_value_error: max |V - V_ref|, V_ref from exact policy iteration (eps = 0) started from
  the solve's policy, whose Bellman residual is reference_residual;
- residual: the Bellman residual max |max_a Q(V) - V| of the solve (max |V - V*| is at most
  residual / (1 - gamma));
- toolbox_error: max |V - V_toolbox| against pymdptoolbox's PolicyIteration (an independent
  solver; dense S x S, so only for MDPs of at most TOOLBOX_MAX_STATES states), else null.

Wall time includes waiting for the CPU on a shared machine; CPU seconds do not.
"""
from __future__ import annotations

import time
import warnings
from dataclasses import dataclass, replace
from typing import Callable, Iterator

import numpy as np
import scipy.sparse as sp

from planning.dacmdp import DACMDPConfig, PaddedMDP, build_mdp
from planning.solve import Solution, policy_iteration, value_iteration
from planning.toy_worlds import random_walks

DEFAULT_SIZES = (1_000, 10_000, 100_000, 1_000_000)
QUICK_SIZES = (1_000, 10_000)
QUICK_VI_MAX_SECONDS = 10.0
WORLDS = {"goal": True, "stay": False}  # name -> random_walks' goal_ends_episode
WIDE_MAX_SIZE = 100_000  # the |A| = wide_actions MDP: one size, at most this large
TOOLBOX_MAX_STATES = 2_000  # pymdptoolbox's PolicyIteration solves a dense S x S system


@dataclass(frozen=True)
class BenchConfig:
    sizes: tuple[int, ...] = DEFAULT_SIZES
    worlds: tuple[str, ...] = tuple(WORLDS)
    n_actions: int = 8
    wide_actions: int = 16
    k: int = 5
    dim: int = 3  # features: b1/b2's abstract state has 3 (docs/planning.md)
    gammas: tuple[float, ...] = (0.99, 0.999)
    eps: float = 1e-3
    vi_max_seconds: float = 120.0
    seed: int = 0

    def __post_init__(self) -> None:
        if not self.sizes or min(self.sizes) < 10:
            raise ValueError(f"sizes must be a non-empty list of counts >= 10, got {self.sizes}")
        if not self.worlds or not set(self.worlds) <= set(WORLDS):
            raise ValueError(f"worlds must be some of {list(WORLDS)}, got {self.worlds}")
        if self.n_actions < 1 or self.wide_actions < 0 or self.k < 1 or self.dim < 1:
            raise ValueError("n_actions, k and dim must be >= 1 and wide_actions >= 0")
        if not all(0 < g < 1 for g in self.gammas) or not self.gammas:
            raise ValueError(f"gammas must lie in (0, 1), got {self.gammas}")
        if not self.eps > 0 or not self.vi_max_seconds > 0:
            raise ValueError("eps and vi_max_seconds must be positive")

    @classmethod
    def quick(cls, **overrides) -> "BenchConfig":
        return replace(cls(sizes=QUICK_SIZES, vi_max_seconds=QUICK_VI_MAX_SECONDS), **overrides)


def timed(fn: Callable):
    """fn()'s result, wall seconds and CPU seconds (all threads of this process)."""
    wall, cpu = time.perf_counter(), time.process_time()
    result = fn()
    return result, time.perf_counter() - wall, time.process_time() - cpu


def build_random_walk_mdp(world: str, n: int, n_actions: int, config: BenchConfig):
    """The MDP and its build wall / CPU seconds (build_mdp and the CSR model, not the data)."""
    data = random_walks(n, d=config.dim, n_actions=n_actions, seed=config.seed,
                        goal_ends_episode=WORLDS[world])

    def build():
        mdp = build_mdp(data, DACMDPConfig(k=config.k))
        _ = mdp.transitions, mdp.expected_reward  # cached properties every solver needs
        return mdp
    return timed(build)


# -- the independent solver -------------------------------------------------------------------

def toolbox_arrays(mdp: PaddedMDP) -> tuple[list[sp.csr_matrix], np.ndarray]:
    """P as pymdptoolbox wants it (one (S, S) matrix per action) and R (S, A), from our MDP."""
    A = mdp.n_actions
    P = []
    for a in range(A):
        P_a = sp.csr_matrix(mdp.transitions[a::A])  # rows s * A + a
        P_a.sum_duplicates()
        P.append(P_a)
    return P, np.array(mdp.expected_reward)


def toolbox_values(mdp: PaddedMDP, gamma: float) -> np.ndarray:
    """V* by pymdptoolbox's PolicyIteration (each policy evaluated by a dense linear solve).

    Its ValueIteration is no oracle for values: it stops on the span of the change, which
    fixes the policy but leaves V off by up to a constant.
    """
    if mdp.n_states > TOOLBOX_MAX_STATES:
        raise ValueError(f"pymdptoolbox solves dense systems; {mdp.n_states} states is more "
                         f"than TOOLBOX_MAX_STATES={TOOLBOX_MAX_STATES}")
    from mdptoolbox.mdp import PolicyIteration

    P, R = toolbox_arrays(mdp)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", sp.SparseEfficiencyWarning)  # its (P >= 0) check
        solver = PolicyIteration(P, R, gamma, max_iter=1000)
        solver.run()
    return np.asarray(solver.V, dtype=np.float64).reshape(-1)


def _toolbox_or_none(mdp: PaddedMDP, gamma: float) -> np.ndarray | None:
    if mdp.n_states > TOOLBOX_MAX_STATES:
        return None
    try:
        return toolbox_values(mdp, gamma)
    except ImportError:
        warnings.warn("pymdptoolbox is not installed (pip install -e '.[test]'): "
                      "toolbox_error is null", RuntimeWarning, stacklevel=2)
        return None


# -- rows -------------------------------------------------------------------------------------

def _row(world: str, mdp: PaddedMDP, config: BenchConfig, sol: Solution, wall: float,
         cpu: float, build: tuple[float, float], reference: Solution,
         toolbox: np.ndarray | None) -> dict:
    capped = sol.method == "value_iteration" and not sol.converged
    return {
        "world": world, "n_states": mdp.n_states, "n_actions": mdp.n_actions, "k": config.k,
        "dim": config.dim, "gamma": sol.gamma, "eps": config.eps, "method": sol.method,
        "seconds": round(wall, 3), "cpu_seconds": round(cpu, 3),
        "build_seconds": round(build[0], 3), "build_cpu_seconds": round(build[1], 3),
        "sweeps": sol.iterations, "linear_iterations": sol.linear_iterations,
        "converged": sol.converged, "capped": capped,
        "max_value_error": _sig(np.max(np.abs(sol.V - reference.V))),
        "residual": _sig(sol.residual), "reference_residual": _sig(reference.residual),
        "toolbox_error": None if toolbox is None else _sig(np.max(np.abs(sol.V - toolbox))),
    }


def _sig(x: float) -> float:
    return float(f"{float(x):.3g}")


def solve_rows(world: str, mdp: PaddedMDP, config: BenchConfig, build: tuple[float, float],
               gamma: float) -> Iterator[dict]:
    """Our solver's row, then plain VI's, at one gamma, against one reference."""
    ours, wall, cpu = timed(lambda: policy_iteration(mdp, gamma, eps=config.eps))
    reference = policy_iteration(mdp, gamma, policy0=ours.policy)  # exact, and cheap from here
    toolbox = _toolbox_or_none(mdp, gamma)
    yield _row(world, mdp, config, ours, wall, cpu, build, reference, toolbox)
    vi, wall, cpu = timed(lambda: value_iteration(mdp, gamma, eps=config.eps,
                                                  max_seconds=config.vi_max_seconds))
    yield _row(world, mdp, config, vi, wall, cpu, build, reference, toolbox)


def run_bench(config: BenchConfig = BenchConfig()) -> Iterator[dict]:
    """Rows as they are measured: per world every size at n_actions, then one at wide_actions."""
    plan = [(n, config.n_actions) for n in config.sizes]
    if config.wide_actions:
        plan.append((min(WIDE_MAX_SIZE, max(config.sizes)), config.wide_actions))
    for world in config.worlds:
        for n, n_actions in plan:
            mdp, build_wall, build_cpu = build_random_walk_mdp(world, n, n_actions, config)
            for gamma in config.gammas:
                yield from solve_rows(world, mdp, config, (build_wall, build_cpu), gamma)
            del mdp  # the next (larger) model must not sit beside this one


def format_row(row: dict) -> str:
    """One human-readable line per row."""
    errors = f"error {row['max_value_error']:.2g}, residual {row['residual']:.2g}"
    if row["toolbox_error"] is not None:
        errors += f", vs pymdptoolbox {row['toolbox_error']:.2g}"
    return (f"{row['world']:<4} N={row['n_states']:>8} |A|={row['n_actions']:>2} "
            f"gamma={row['gamma']:<5} "
            f"{row['method']:<16} {row['seconds']:>8.2f} s ({row['cpu_seconds']:.2f} s CPU, "
            f"build {row['build_seconds']:.2f} s) sweeps {row['sweeps']:>6}"
            f"{' CAPPED' if row['capped'] else ''}  {errors}")
