"""Compile a solved DAC-MDP policy into an FSM description (a plain, YAML-ready dict).

Two exports, both pure functions of a LiftedPolicy:
- `policy_fsm`: one decision state `decide` that queries the lifted policy (saved separately
  with LiftedPolicy.save, referred to by file name) every `decision_period` seconds. Exact.
- `cluster_fsm`: a readable approximation: k-means clusters of the core states, each a state
  running its majority action; a transition to cluster j fires when j's centre is the nearest
  to the current features (distances in the planner's scaled feature space).
The dicts are engine-neutral; planning.fsm_bridge builds the FSM engine's own machine for a
task's plan (what `mhc plan` writes).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from sklearn.cluster import KMeans

from planning.policy import LiftedPolicy

DECIDE = "decide"
START = "start"


@dataclass(frozen=True)
class FSMExportConfig:
    decision_period: float = 0.5  # seconds between policy queries / nearest-centre tests
    policy_file: str = "policy.npz"  # where the caller saved the LiftedPolicy
    n_clusters: int = 8
    seed: int = 0  # k-means initialisation, for reproducible exports
    name: str = "dacmdp_plan"

    def __post_init__(self) -> None:
        if self.decision_period <= 0:
            raise ValueError(f"decision_period must be > 0, got {self.decision_period}")
        if self.n_clusters < 1:
            raise ValueError(f"n_clusters must be >= 1, got {self.n_clusters}")


def _header(policy: LiftedPolicy, config: FSMExportConfig, kind: str, initial: str) -> dict:
    return {"name": config.name, "kind": kind, "initial": initial,
            "decision_period": float(config.decision_period),
            "features": list(policy.feature_names), "actions": list(policy.action_names)}


def policy_fsm(policy: LiftedPolicy, config: FSMExportConfig = FSMExportConfig()) -> dict:
    """One state that re-queries the lifted policy every decision_period seconds."""
    fsm = _header(policy, config, "dacmdp_policy", DECIDE)
    fsm["states"] = {DECIDE: {
        "policy": {"file": config.policy_file, "features": list(policy.feature_names),
                   "actions": list(policy.action_names),
                   "decision_period": float(config.decision_period)},
        # Re-entering the state is what triggers the next query.
        "transitions": [{"to": DECIDE, "after": float(config.decision_period)}],
    }}
    return fsm


def _majority(actions: np.ndarray, n_actions: int) -> tuple[int, float]:
    counts = np.bincount(actions, minlength=n_actions)
    best = int(counts.argmax())  # ties go to the lowest action index
    return best, float(counts[best] / counts.sum())


def cluster_fsm(policy: LiftedPolicy, config: FSMExportConfig = FSMExportConfig()) -> dict:
    """k-means clusters of the core states as states, each running its majority action."""
    scaled = policy.core_states / policy.feature_scale
    distinct = len(np.unique(scaled, axis=0))
    n_clusters = min(config.n_clusters, distinct)
    kmeans = KMeans(n_clusters=n_clusters, n_init=10, random_state=config.seed).fit(scaled)
    labels = kmeans.labels_
    centres = kmeans.cluster_centers_ * policy.feature_scale  # back in feature units
    names = [f"cluster_{j}" for j in range(n_clusters)]
    core_actions = policy.core_policy[:len(policy.core_states)]  # the terminal has no action

    def to_nearest(exclude: str | None) -> list[dict]:
        return [{"to": name, "guard": {"nearest_centre": name},
                 "every": float(config.decision_period)} for name in names if name != exclude]

    states = {START: {"transitions": to_nearest(None)}}  # route to the first nearest cluster
    for j, name in enumerate(names):
        action, share = _majority(core_actions[labels == j], policy.n_actions)
        states[name] = {"action": policy.action_names[action],
                        "agreement": share,  # fraction of the cluster's core states agreeing
                        "size": int(np.sum(labels == j)),
                        "transitions": to_nearest(name)}

    fsm = _header(policy, config, "dacmdp_clusters", START)
    fsm["centres"] = {name: [float(v) for v in centre] for name, centre in zip(names, centres)}
    # nearest_centre(j) holds when j minimises |(phi - centre_j) / feature_scale|.
    fsm["feature_scale"] = [float(v) for v in policy.feature_scale]
    fsm["states"] = states
    return fsm
