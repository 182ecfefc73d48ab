"""One nearest-neighbour index per action over the data tuples' (scaled) states.

scipy's cKDTree, chosen by measurement: 8 per-action trees over 100k tuples x 8 features,
queried with 100k points at k=5, took 10.0 s (1 worker) / 5.9 s (2 workers) against 17.9 s for
sklearn's kd_tree, 28.7 s for its ball_tree and 13.2 s for brute force (bench/bench_dacmdp.py
reproduces it).
"""
from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree


class ActionNeighbors:
    def __init__(self, states: np.ndarray, actions: np.ndarray, n_actions: int) -> None:
        states = np.asarray(states, dtype=np.float64)
        self.members = [np.flatnonzero(actions == a) for a in range(n_actions)]
        self.trees = [cKDTree(states[m]) if len(m) else None for m in self.members]

    def count(self, action: int) -> int:
        return len(self.members[action])

    def query(self, action: int, points: np.ndarray, k: int) -> tuple[np.ndarray, np.ndarray]:
        """Distances (B, k) and tuple indices (B, k) of the k nearest tuples taking `action`."""
        if not 1 <= k <= self.count(action):
            raise ValueError(f"action {action} has {self.count(action)} samples, cannot take "
                             f"{k} neighbours")
        dist, local = self.trees[action].query(np.asarray(points, dtype=np.float64), k=k,
                                               workers=-1)
        dist, local = dist.reshape(len(points), k), local.reshape(len(points), k)
        return dist, self.members[action][local]
