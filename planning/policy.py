"""The DAC-MDP policy lifted to states outside the data, and its .npz file.

Q(s, a) = (1/k_pi) sum over the k_pi nearest data tuples i taking a of
[r_i - C d(s, s_i) + gamma V(s'_i)],  pi(s) = argmax_a Q(s, a)  (uniform weights, as in the
paper, whatever weighting the model used). An action with fewer than k_pi samples (but at least
k) averages over all of them; an unknown action (absorbed) scores unknown_reward.
"""
from __future__ import annotations

import os
from dataclasses import dataclass, field
import numpy as np

from planning.dacmdp import DACMDP, DACMDPConfig
from planning.neighbors import ActionNeighbors
from planning.npz_io import PlannerFileError, json_field, load_npz, read_json_field, save_npz
from planning.solve import Solution

FORMAT_VERSION = 1
FILE_KIND = "dacmdp_policy"
_ARRAYS = ("core_states", "V", "core_policy", "feature_scale", "known_actions",
           "tuple_s", "tuple_a", "tuple_r", "tuple_next")
_REQUIRED = _ARRAYS + ("gamma", "config", "action_names", "feature_names")


@dataclass
class LiftedPolicy:
    config: DACMDPConfig
    gamma: float  # the discount the values were solved with
    core_states: np.ndarray  # (n_core, d) features of the core states
    V: np.ndarray  # (n_core + 1,) values; the last one is the terminal state's (0)
    core_policy: np.ndarray  # (n_core + 1,) the solved greedy action of each core state
    feature_scale: np.ndarray  # (d,)
    known_actions: np.ndarray  # (A,) bool
    tuple_s: np.ndarray  # (N, d) data tuples: state, action, reward, successor core index
    tuple_a: np.ndarray
    tuple_r: np.ndarray
    tuple_next: np.ndarray
    action_names: list[str]
    feature_names: list[str]
    _neighbors: ActionNeighbors | None = field(default=None, repr=False)

    @property
    def n_actions(self) -> int:
        return len(self.action_names)

    @property
    def neighbors(self) -> ActionNeighbors:
        if self._neighbors is None:  # built lazily after loading
            self._neighbors = ActionNeighbors(self.tuple_s / self.feature_scale, self.tuple_a,
                                              self.n_actions)
        return self._neighbors

    def q_values(self, states: np.ndarray) -> np.ndarray:
        """Q (B, A) for a batch of feature vectors (B, d); a single (d,) state gives (A,)."""
        states = np.asarray(states, dtype=np.float64)
        single = states.ndim == 1
        points = np.atleast_2d(states)
        if points.shape[1] != len(self.feature_names):
            raise ValueError(f"states have {points.shape[1]} features, the policy expects "
                             f"{len(self.feature_names)}: {self.feature_names}")
        points = points / self.feature_scale
        Q = np.full((len(points), self.n_actions), float(self.config.unknown_reward))
        successor_value = self.gamma * self.V[self.tuple_next]
        for a in np.flatnonzero(self.known_actions):
            k = min(self.config.k_pi, self.neighbors.count(a))
            dist, idx = self.neighbors.query(a, points, k)
            Q[:, a] = (self.tuple_r[idx] - self.config.C * dist + successor_value[idx]).mean(1)
        return Q[0] if single else Q

    def act(self, states: np.ndarray) -> np.ndarray | int:
        """Greedy action index per state (ties go to the lowest index)."""
        Q = self.q_values(states)
        return int(Q.argmax()) if Q.ndim == 1 else Q.argmax(axis=1)

    def action_name(self, state: np.ndarray) -> str:
        return self.action_names[int(self.act(np.asarray(state, dtype=np.float64).reshape(-1)))]

    # -- files --------------------------------------------------------------------------------

    def save(self, path: str | os.PathLike) -> None:
        arrays = {name: getattr(self, name) for name in _ARRAYS}
        arrays.update(gamma=np.float64(self.gamma), config=json_field(self.config.to_dict()),
                      action_names=json_field(self.action_names),
                      feature_names=json_field(self.feature_names))
        save_npz(path, FILE_KIND, FORMAT_VERSION, arrays)

    @classmethod
    def load(cls, path: str | os.PathLike) -> "LiftedPolicy":
        data = load_npz(path, FILE_KIND, {FORMAT_VERSION}, _REQUIRED)
        try:
            config = DACMDPConfig(**read_json_field(data, "config", path))
        except TypeError as exc:
            raise PlannerFileError(f"{path}: field 'config' does not match DACMDPConfig: "
                                   f"{exc}") from exc
        policy = cls(config=config, gamma=float(data["gamma"]),
                     action_names=read_json_field(data, "action_names", path),
                     feature_names=read_json_field(data, "feature_names", path),
                     **{name: data[name] for name in _ARRAYS})
        policy._check_consistent(path)
        return policy

    def _check_consistent(self, path: str | os.PathLike) -> None:
        n, d = self.tuple_s.shape if self.tuple_s.ndim == 2 else (-1, -1)
        problems = {
            "tuple_s": d != len(self.feature_names),
            "core_states": self.core_states.shape[1:] != (d,),
            "V": self.V.shape != (len(self.core_states) + 1,),
            "core_policy": self.core_policy.shape != self.V.shape,
            "feature_scale": self.feature_scale.shape != (d,),
            "known_actions": self.known_actions.shape != (len(self.action_names),),
            "tuple_a": self.tuple_a.shape != (n,),
            "tuple_r": self.tuple_r.shape != (n,),
            "tuple_next": self.tuple_next.shape != (n,) or (
                n > 0 and not 0 <= self.tuple_next.min() <= self.tuple_next.max() < len(self.V)),
        }
        bad = [name for name, wrong in problems.items() if wrong]
        if bad:
            raise PlannerFileError(f"{path}: field '{bad[0]}' is inconsistent with the others")


def lift_policy(mdp: DACMDP, solution: Solution) -> LiftedPolicy:
    """The policy for arbitrary states from a solved DAC-MDP (reuses the model's index)."""
    if solution.V.shape != (mdp.n_states,):
        raise ValueError(f"solution has {solution.V.shape[0]} values, the MDP {mdp.n_states} "
                         f"states")
    return LiftedPolicy(config=mdp.config, gamma=solution.gamma, core_states=mdp.core_states,
                        V=solution.V, core_policy=solution.policy,
                        feature_scale=mdp.feature_scale, known_actions=mdp.known_actions,
                        tuple_s=mdp.tuple_s, tuple_a=mdp.tuple_a, tuple_r=mdp.tuple_r,
                        tuple_next=mdp.tuple_next, action_names=list(mdp.action_names),
                        feature_names=list(mdp.feature_names), _neighbors=mdp.neighbors)

