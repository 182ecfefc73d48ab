"""The DAC-MDP's neighbour-index benchmark; prints one JSON line per index. Not a test.

    python bench/bench_dacmdp.py              # cKDTree vs sklearn, 8 per-action indexes
    python bench/bench_dacmdp.py --n 20000    # over 20k tuples (default 100k) x 8 features

Build and solve timings (policy vs value iteration, value errors) are `mhc bench solver`
(planning/bench_solver.py).
"""
from __future__ import annotations

import argparse
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))

from planning.bench_solver import timed  # noqa: E402


def emit(**record) -> None:
    print(json.dumps(record), flush=True)


def bench_neighbours(n: int = 100_000, d: int = 8, n_actions: int = 8, k: int = 5) -> None:
    from scipy.spatial import cKDTree
    from sklearn.neighbors import NearestNeighbors

    rng = np.random.default_rng(0)
    states, queries = rng.random((n, d)), rng.random((n, d))
    actions = rng.integers(n_actions, size=n)

    def per_action(fit_query) -> tuple[float, float]:
        _, wall, cpu = timed(lambda: [fit_query(states[actions == a]) for a in range(n_actions)])
        return round(wall, 3), round(cpu, 3)

    for workers in (1, -1):
        wall, cpu = per_action(lambda x: cKDTree(x).query(queries, k=k, workers=workers))
        emit(n=n, method=f"cKDTree(workers={workers})", seconds=wall, cpu_seconds=cpu)
    for algorithm in ("kd_tree",):  # brute force (13-25 s) and ball_tree (29 s) lost as well
        wall, cpu = per_action(lambda x: NearestNeighbors(
            n_neighbors=k, algorithm=algorithm).fit(x).kneighbors(queries))
        emit(n=n, method=f"sklearn.NearestNeighbors({algorithm})", seconds=wall,
             cpu_seconds=cpu)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=100_000, help="tuples (and queries)")
    args = parser.parse_args()
    if args.n < 8 * 5:
        parser.error(f"--n must be at least 40 (5 neighbours per action), got {args.n}")
    bench_neighbours(args.n)


if __name__ == "__main__":
    main()
