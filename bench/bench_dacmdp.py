"""DAC-MDP build and solve timings; prints one JSON line per measurement. Not a test.

    python bench/bench_dacmdp.py              # N = 10k, 50k, 100k transitions, |A| = 8, k = 5
    python bench/bench_dacmdp.py --n 10000    # one size
    python bench/bench_dacmdp.py --nn         # cKDTree vs sklearn on 100k x 8 (the index choice)

Data: planning.toy_worlds.random_walks, 8 continuous features, 8 actions, a goal ball.
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))

from planning.dacmdp import DACMDPConfig, build_mdp  # noqa: E402
from planning.solve import policy_iteration, value_iteration  # noqa: E402
from planning.toy_worlds import random_walks  # noqa: E402

SOLVES = [("value_iteration", 0.9), ("value_iteration", 0.99),
          ("policy_iteration", 0.99), ("policy_iteration", 0.999)]


def emit(**record) -> None:
    print(json.dumps(record), flush=True)


def timed(fn):
    """Wall seconds; the CPU seconds go to `last_cpu`, to spot a contended machine."""
    start, cpu = time.perf_counter(), time.process_time()
    result = fn()
    timed.last_cpu = round(time.process_time() - cpu, 3)
    return result, time.perf_counter() - start


def bench_solvers(n: int, d: int = 8, n_actions: int = 8, k: int = 5) -> None:
    data = random_walks(n, d=d, n_actions=n_actions, seed=0)
    mdp, seconds = timed(lambda: build_mdp(data, DACMDPConfig(k=k)))
    _, csr_seconds = timed(lambda: mdp.transitions)
    emit(n=n, gamma=None, method="build", seconds=round(seconds + csr_seconds, 3),
         iterations=None, states=mdp.n_states)
    for method, gamma in SOLVES:
        solver = value_iteration if method == "value_iteration" else policy_iteration
        sol, seconds = timed(lambda: solver(mdp, gamma))
        emit(n=n, gamma=gamma, method=method, seconds=round(seconds, 3),
             iterations=sol.iterations, residual=float(f"{sol.residual:.3g}"),
             cpu_seconds=timed.last_cpu)


def bench_neighbours(n: int = 100_000, d: int = 8, n_actions: int = 8, k: int = 5) -> None:
    from scipy.spatial import cKDTree
    from sklearn.neighbors import NearestNeighbors

    rng = np.random.default_rng(0)
    states, queries = rng.random((n, d)), rng.random((n, d))
    actions = rng.integers(n_actions, size=n)

    def per_action(fit_query):
        return timed(lambda: [fit_query(states[actions == a]) for a in range(n_actions)])[1]

    for workers in (1, -1):
        emit(n=n, method=f"cKDTree(workers={workers})",
             seconds=round(per_action(lambda x: cKDTree(x).query(queries, k=k,
                                                                 workers=workers)), 3))
    for algorithm in ("kd_tree",):  # brute force (13-25 s) and ball_tree (29 s) lost as well
        emit(n=n, method=f"sklearn.NearestNeighbors({algorithm})",
             seconds=round(per_action(lambda x: NearestNeighbors(
                 n_neighbors=k, algorithm=algorithm).fit(x).kneighbors(queries)), 3))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, nargs="*", default=[10_000, 50_000, 100_000])
    parser.add_argument("--nn", action="store_true", help="time the neighbour indexes instead")
    args = parser.parse_args()
    if args.nn:
        bench_neighbours()
        return
    for n in args.n:
        bench_solvers(n)


if __name__ == "__main__":
    main()
