"""DAC-MDP (DeepAveragers, Shrestha et al., ICLR 2021): a finite MDP from a transition dataset.

Core states are the distinct next states s'_i plus one absorbing terminal state of value 0.
For core state s and action a, the k nearest data tuples taking a (distances d_i in the scaled
feature space) give R(s, a) = sum_i w_i (r_i - C d_i) and T(s, a, .) = sum_i w_i [s'_i], with
done tuples leading to the terminal state. See /work/shared/docs/dacmdp-reference.md.
"""
from __future__ import annotations

import warnings
from dataclasses import asdict, dataclass
from functools import cached_property
from typing import Literal

import numpy as np
import scipy.sparse as sp

from planning.dataset import TransitionDataset
from planning.neighbors import ActionNeighbors

Weighting = Literal["uniform", "inverse_distance"]
Scale = Literal["diameter", "none", "std"]
UnknownAction = Literal["refuse", "absorb"]
INVERSE_DISTANCE_EPS = 1e-8


@dataclass(frozen=True)
class DACMDPConfig:
    k: int = 5  # neighbours per (core state, action) in the model
    C: float = 1.0  # cost per unit of (scaled) distance: penalises trusting far-away data
    k_pi: int = 11  # neighbours per action when lifting the policy to new states
    gamma: float = 0.99
    weighting: Weighting = "uniform"
    scale: Scale = "diameter"  # divide distances by the data's diameter so C*d is in reward units
    unknown_action: UnknownAction = "refuse"  # an action with fewer than k samples
    unknown_reward: float = -1e3  # its reward under 'absorb' (then it ends in the terminal state)

    def __post_init__(self) -> None:
        if self.k < 1 or self.k_pi < 1:
            raise ValueError(f"k and k_pi must be >= 1, got k={self.k}, k_pi={self.k_pi}")
        if self.C < 0:
            raise ValueError(f"C must be >= 0, got {self.C}")
        if not 0 <= self.gamma < 1:
            raise ValueError(f"gamma must lie in [0, 1), got {self.gamma}")
        for name, allowed in (("weighting", ("uniform", "inverse_distance")),
                              ("scale", ("diameter", "none", "std")),
                              ("unknown_action", ("refuse", "absorb"))):
            if getattr(self, name) not in allowed:
                raise ValueError(f"{name} must be one of {allowed}, got {getattr(self, name)!r}")

    def to_dict(self) -> dict:
        return asdict(self)


class UnknownActionError(ValueError):
    """An action has too few samples to be modelled and the config says to refuse it."""


# -- distance scale ---------------------------------------------------------------------------

def data_diameter(points: np.ndarray, max_candidates: int = 8192) -> float:
    """The largest pairwise Euclidean distance, exact, usually in a few O(N d) passes.

    A point p can end a pair longer than the best found so far only if |p - c| + R exceeds it
    (c: bounding-box centre, R: max |q - c|), so points are scanned farthest-from-centre first
    and the scan stops once that bound falls below the best. Data concentrated on a sphere
    defeats the pruning; after `max_candidates` points the best so far (a lower bound, at
    least half the diameter) is returned with a warning.
    """
    x = np.unique(np.asarray(points, dtype=np.float64), axis=0)  # repeats defeat the pruning
    if len(x) < 2:
        return 0.0
    x = x - (x.min(axis=0) + x.max(axis=0)) / 2  # centring also keeps the dot products accurate
    sq = np.einsum("ij,ij->i", x, x)
    radius = np.sqrt(sq)
    order = np.argsort(-radius, kind="stable")
    far = int(np.argmax(((x - x[order[0]]) ** 2).sum(axis=1)))  # a double sweep: a good start
    best = float(np.sqrt(((x - x[far]) ** 2).sum(axis=1).max()))
    block = max(1, (1 << 22) // len(x))  # bounded memory: block x N distances at a time
    for start in range(0, len(x), block):
        rows = order[start:start + block]
        if radius[rows[0]] + radius[order[0]] <= best:
            return best
        if start >= max_candidates:
            warnings.warn(f"data_diameter: stopped after {start} candidates; returning a lower "
                          f"bound {best:.6g}", RuntimeWarning, stacklevel=2)
            return best
        d2 = sq[rows, None] + sq[None, :] - 2.0 * (x[rows] @ x.T)
        i, j = np.unravel_index(int(np.argmax(d2)), d2.shape)
        best = max(best, float(np.linalg.norm(x[rows[i]] - x[j])))  # exact, not the expansion
    return best


def feature_scale(states: np.ndarray, mode: Scale) -> np.ndarray:
    """Per-feature divisors (d,) applied before every distance computation."""
    d = states.shape[1]
    if mode == "none":
        return np.ones(d)
    if mode == "std":
        std = states.std(axis=0).astype(np.float64)
        return np.where(std > 0, std, 1.0)
    diameter = data_diameter(states)
    return np.full(d, diameter if diameter > 0 else 1.0)


# -- the model --------------------------------------------------------------------------------

@dataclass
class PaddedMDP:
    """A finite MDP as padded (S, A, k) successor / weight / reward arrays.

    Q(s, a) = sum_j weight[s, a, j] * (reward[s, a, j] + gamma V(next_state[s, a, j])).
    """

    next_state: np.ndarray  # (S, A, k) int
    weight: np.ndarray  # (S, A, k) float64, rows sum to 1
    reward: np.ndarray  # (S, A, k) float64

    @property
    def n_states(self) -> int:
        return self.next_state.shape[0]

    @property
    def n_actions(self) -> int:
        return self.next_state.shape[1]

    @cached_property
    def expected_reward(self) -> np.ndarray:
        """R(s, a) = sum_j w_j r_j, (S, A)."""
        return np.einsum("sak,sak->sa", self.weight, self.reward)

    @cached_property
    def transitions(self) -> sp.csr_matrix:
        """P as one CSR matrix (S*A, S), row s*A + a; duplicate columns add up in products."""
        S, A, k = self.next_state.shape
        return sp.csr_matrix((self.weight.reshape(-1), self.next_state.reshape(-1),
                              np.arange(0, S * A * k + 1, k)), shape=(S * A, S))


@dataclass
class DACMDP(PaddedMDP):
    config: DACMDPConfig
    core_states: np.ndarray  # (n_core, d) float32 features of the non-terminal states
    feature_scale: np.ndarray  # (d,) distances are computed on features / feature_scale
    known_actions: np.ndarray  # (A,) bool: False for unknown actions absorbed as configured
    tuple_s: np.ndarray  # (N, d) float32: the data tuples, kept for lifting the policy
    tuple_a: np.ndarray  # (N,)
    tuple_r: np.ndarray  # (N,)
    tuple_next: np.ndarray  # (N,) core index of s'_i, or the terminal index when done_i
    action_names: list[str]
    feature_names: list[str]
    neighbors: ActionNeighbors | None = None  # the per-action index over scaled tuple_s

    @property
    def terminal(self) -> int:
        return self.n_states - 1


def _core_states(s2: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Distinct next states (sorted, so independent of data order) and each tuple's index."""
    core, inverse = np.unique(s2 + np.float32(0.0), axis=0, return_inverse=True)  # -0.0 -> 0.0
    return core, inverse.reshape(-1)


def _z_order(points: np.ndarray) -> np.ndarray:
    """A permutation that sorts points along a Z-order (Morton) curve over their bounding box.

    Neighbouring queries then visit the same kd-tree nodes while they are in cache: at 1M
    queries x 5 features the per-action queries took 27% less CPU than in np.unique's
    lexicographic order. The order only affects speed, never which neighbours are found.
    """
    dims = min(points.shape[1], 63)
    bits = 63 // dims
    low, high = points[:, :dims].min(axis=0), points[:, :dims].max(axis=0)
    span = np.where(high > low, high - low, 1.0)
    cells = ((points[:, :dims] - low) / span * (2**bits - 1)).astype(np.uint64)
    code = np.zeros(len(points), dtype=np.uint64)
    for bit in range(bits - 1, -1, -1):
        for j in range(dims):
            code = (code << np.uint64(1)) | ((cells[:, j] >> np.uint64(bit)) & np.uint64(1))
    return np.argsort(code, kind="stable")


def _weights(dist: np.ndarray, weighting: Weighting) -> np.ndarray:
    if weighting == "uniform":
        return np.full_like(dist, 1.0 / dist.shape[-1])
    inverse = 1.0 / (dist + INVERSE_DISTANCE_EPS)
    return inverse / inverse.sum(axis=-1, keepdims=True)


def build_mdp(dataset: TransitionDataset, config: DACMDPConfig = DACMDPConfig()) -> DACMDP:
    if len(dataset) == 0:
        raise ValueError("cannot build a DAC-MDP from an empty dataset")
    core, core_index = _core_states(dataset.s2)
    n_core, k, A = len(core), config.k, dataset.n_actions
    terminal = n_core
    tuple_next = np.where(dataset.done, terminal, core_index).astype(np.int64)

    scale = feature_scale(np.concatenate([dataset.s, dataset.s2]), config.scale)
    neighbors = ActionNeighbors(dataset.s / scale, dataset.a, A)
    known = np.array([neighbors.count(a) >= k for a in range(A)])
    if config.unknown_action == "refuse" and not known.all():
        counts = {dataset.action_names[a]: neighbors.count(a) for a in np.flatnonzero(~known)}
        raise UnknownActionError(f"actions with fewer than k={k} samples cannot be modelled: "
                                 f"{counts}; collect more data, lower k, or use "
                                 f"unknown_action='absorb'")

    index_dtype = np.int32 if n_core + 1 < 2**31 else np.int64
    # Every row starts as "go to the terminal with reward 0": the terminal's self-loop, and the
    # unknown actions (which then get unknown_reward once).
    next_state = np.full((n_core + 1, A, k), terminal, dtype=index_dtype)
    weight = np.full((n_core + 1, A, k), 1.0 / k)
    reward = np.zeros((n_core + 1, A, k))
    reward[:n_core, ~known] = config.unknown_reward
    order = _z_order(core / scale)
    queries, rows = core[order] / scale, order  # query in Z-order, write back to core order
    for a in np.flatnonzero(known):
        dist, idx = neighbors.query(a, queries, k)
        next_state[rows, a] = tuple_next[idx]
        weight[rows, a] = _weights(dist, config.weighting)
        reward[rows, a] = dataset.r[idx] - config.C * dist

    return DACMDP(next_state=next_state, weight=weight, reward=reward, config=config,
                  core_states=core, feature_scale=scale, known_actions=known,
                  tuple_s=dataset.s, tuple_a=dataset.a, tuple_r=dataset.r,
                  tuple_next=tuple_next, action_names=list(dataset.action_names),
                  feature_names=list(dataset.feature_names), neighbors=neighbors)
