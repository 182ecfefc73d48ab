"""Transition data for the DAC-MDP planner: (s, a, r, s', done) plus the raw humanoid states.

Raw states are kept so features, rewards and terminations can be recomputed later (goal
relabelling, another state abstraction). Raw fields come in pairs: `name` holds the state before
the transition and `name2` the state after it (`qpos`/`qpos2`, `heading`/`heading2`, ...).
A raw field without a partner (e.g. a goal or a clip id) is per-transition information that both
the before and the after view see unchanged.
"""
from __future__ import annotations

import os
from dataclasses import dataclass, field
from typing import Callable, Iterable, Mapping, NamedTuple, Sequence

import numpy as np

from planning.npz_io import PlannerFileError, json_field, load_npz, read_json_field, save_npz

FORMAT_VERSION = 1
FILE_KIND = "transition_dataset"
NEXT_SUFFIX = "2"
RAW_PREFIX = "raw__"  # npz key prefix of raw state arrays
_REQUIRED = ("s", "a", "r", "s2", "done", "action_names", "feature_names")

RawStates = Mapping[str, np.ndarray]
FeatureFn = Callable[[RawStates], np.ndarray]  # raw states (N, ...) -> features (N, d)
RewardFn = Callable[[RawStates, RawStates, np.ndarray], np.ndarray]  # (before, after, a) -> (N,)
DoneFn = Callable[[RawStates, RawStates, np.ndarray], np.ndarray]  # (before, after, a) -> (N,)


@dataclass
class TransitionDataset:
    s: np.ndarray  # (N, d) float32 features before the transition
    a: np.ndarray  # (N,) int64 action index into action_names
    r: np.ndarray  # (N,) float64 reward
    s2: np.ndarray  # (N, d) float32 features after the transition
    done: np.ndarray  # (N,) bool: the transition ended the episode (goal reached, fallen, ...)
    action_names: list[str]
    feature_names: list[str]
    raw: dict[str, np.ndarray] = field(default_factory=dict)  # name -> (N, ...) raw states

    def __post_init__(self) -> None:
        self.s = np.ascontiguousarray(self.s, dtype=np.float32)
        self.s2 = np.ascontiguousarray(self.s2, dtype=np.float32)
        self.a = np.asarray(self.a, dtype=np.int64)
        self.r = np.asarray(self.r, dtype=np.float64)
        self.done = np.asarray(self.done, dtype=bool)
        self.action_names = [str(name) for name in self.action_names]
        self.feature_names = [str(name) for name in self.feature_names]
        self.raw = {str(name): np.asarray(value) for name, value in self.raw.items()}
        self._validate()

    def _validate(self) -> None:
        n = len(self.a)
        if self.s.ndim != 2 or self.s2.shape != self.s.shape or self.s.shape[0] != n:
            raise ValueError(f"s {self.s.shape} and s2 {self.s2.shape} must both be (N={n}, d)")
        for name in ("a", "r", "done"):
            if getattr(self, name).shape != (n,):
                raise ValueError(f"{name} has shape {getattr(self, name).shape}, expected ({n},)")
        if len(self.feature_names) != self.s.shape[1]:
            raise ValueError(f"{len(self.feature_names)} feature names for "
                             f"{self.s.shape[1]} features")
        if len(set(self.action_names)) != len(self.action_names) or not self.action_names:
            raise ValueError(f"action names must be distinct and non-empty: {self.action_names}")
        if n and (self.a.min() < 0 or self.a.max() >= len(self.action_names)):
            raise ValueError(f"action indices must lie in [0, {len(self.action_names)})")
        # Non-finite features would silently break the nearest-neighbour model.
        for name in ("s", "s2", "r"):
            if not np.all(np.isfinite(getattr(self, name))):
                raise ValueError(f"{name} contains NaN or inf")
        for name, value in self.raw.items():
            if value.ndim == 0 or value.shape[0] != n:
                raise ValueError(f"raw field '{name}' has shape {value.shape}, "
                                 f"expected (N={n}, ...)")

    def __len__(self) -> int:
        return len(self.a)

    @property
    def n_actions(self) -> int:
        return len(self.action_names)

    @property
    def n_features(self) -> int:
        return self.s.shape[1]

    # -- raw states ---------------------------------------------------------------------------

    def raw_states(self, after: bool = False) -> dict[str, np.ndarray]:
        """The raw state before (or after) each transition, keyed by the unsuffixed name."""
        paired = {name for name in self.raw
                  if not name.endswith(NEXT_SUFFIX) and name + NEXT_SUFFIX in self.raw}
        partners = {name + NEXT_SUFFIX for name in paired}
        view = {name: self.raw[name + NEXT_SUFFIX if after else name] for name in paired}
        view.update({name: value for name, value in self.raw.items()
                     if name not in paired and name not in partners})
        return view

    def relabel(self, feature_fn: FeatureFn, reward_fn: RewardFn, done_fn: DoneFn | None = None,
                feature_names: Sequence[str] | None = None) -> "TransitionDataset":
        """Recompute s, s2, r (and done, unless done_fn is None) from the raw states.

        done_fn replaces the stored flags, so it must include any termination it should keep
        (e.g. falling) besides the new one (e.g. reaching the goal).
        """
        if not self.raw:
            raise ValueError("this dataset has no raw states to relabel from")
        before, after = self.raw_states(after=False), self.raw_states(after=True)
        s, s2 = np.asarray(feature_fn(before)), np.asarray(feature_fn(after))
        names = list(feature_names) if feature_names is not None else (
            self.feature_names if s.shape[1:] == (self.n_features,)
            else [f"f{i}" for i in range(s.shape[1])])
        done = self.done if done_fn is None else done_fn(before, after, self.a)
        return TransitionDataset(s=s, a=self.a, r=reward_fn(before, after, self.a), s2=s2,
                                 done=done, action_names=self.action_names, feature_names=names,
                                 raw=self.raw)

    def subset(self, index: np.ndarray | slice) -> "TransitionDataset":
        return TransitionDataset(s=self.s[index], a=self.a[index], r=self.r[index],
                                 s2=self.s2[index], done=self.done[index],
                                 action_names=self.action_names,
                                 feature_names=self.feature_names,
                                 raw={name: value[index] for name, value in self.raw.items()})

    def with_actions(self, names: Sequence[str]) -> "TransitionDataset":
        """The tuples taking one of the actions `names`, re-indexed into `names`: the data of
        a planner that may only choose those (the others' tuples, next states included, are
        dropped)."""
        names = list(names)
        unknown = [n for n in names if n not in self.action_names]
        if unknown:
            raise ValueError(f"unknown action '{unknown[0]}'; the data's actions are "
                             f"{self.action_names}")
        if names == self.action_names:
            return self
        index = np.full(self.n_actions, -1)
        index[[self.action_names.index(n) for n in names]] = np.arange(len(names))
        keep = index[self.a] >= 0
        return TransitionDataset(s=self.s[keep], a=index[self.a[keep]], r=self.r[keep],
                                 s2=self.s2[keep], done=self.done[keep], action_names=names,
                                 feature_names=self.feature_names,
                                 raw={name: value[keep] for name, value in self.raw.items()})

    # -- files --------------------------------------------------------------------------------

    def save(self, path: str | os.PathLike) -> None:
        save_npz(path, FILE_KIND, FORMAT_VERSION, self.to_arrays())

    @classmethod
    def load(cls, path: str | os.PathLike) -> "TransitionDataset":
        return cls.from_arrays(load_npz(path, FILE_KIND, {FORMAT_VERSION}, _REQUIRED), path)

    def to_arrays(self) -> dict[str, np.ndarray]:
        """The npz fields of this dataset (other file kinds embed them, e.g. planning.collect)."""
        arrays = {"s": self.s, "a": self.a, "r": self.r, "s2": self.s2, "done": self.done,
                  "action_names": json_field(self.action_names),
                  "feature_names": json_field(self.feature_names)}
        arrays.update({RAW_PREFIX + name: value for name, value in self.raw.items()})
        return arrays

    @classmethod
    def from_arrays(cls, data: Mapping[str, np.ndarray],
                    path: str | os.PathLike) -> "TransitionDataset":
        """The inverse of to_arrays; `path` names the file in errors."""
        missing = [name for name in _REQUIRED if name not in data]
        if missing:
            raise PlannerFileError(f"{path}: missing field '{missing[0]}'")
        raw = {name[len(RAW_PREFIX):]: value for name, value in data.items()
               if name.startswith(RAW_PREFIX)}
        try:
            return cls(s=data["s"], a=data["a"], r=data["r"], s2=data["s2"], done=data["done"],
                       action_names=read_json_field(data, "action_names", path),
                       feature_names=read_json_field(data, "feature_names", path), raw=raw)
        except ValueError as exc:
            if isinstance(exc, PlannerFileError):
                raise
            raise PlannerFileError(f"{path}: inconsistent fields: {exc}") from exc


def concatenate(datasets: Iterable[TransitionDataset]) -> TransitionDataset:
    """Stack datasets that share action names, feature names and raw fields."""
    datasets = list(datasets)
    if not datasets:
        raise ValueError("nothing to concatenate")
    first = datasets[0]
    for i, other in enumerate(datasets[1:], start=1):
        for attr in ("action_names", "feature_names"):
            if getattr(other, attr) != getattr(first, attr):
                raise ValueError(f"dataset {i} has {attr} {getattr(other, attr)}, "
                                 f"dataset 0 has {getattr(first, attr)}")
        if set(other.raw) != set(first.raw):
            raise ValueError(f"dataset {i} has raw fields {sorted(other.raw)}, "
                             f"dataset 0 has {sorted(first.raw)}")

    def stack(attr: str) -> np.ndarray:
        return np.concatenate([getattr(d, attr) for d in datasets])

    return TransitionDataset(
        s=stack("s"), a=stack("a"), r=stack("r"), s2=stack("s2"), done=stack("done"),
        action_names=first.action_names, feature_names=first.feature_names,
        raw={name: np.concatenate([d.raw[name] for d in datasets]) for name in first.raw})


class Relabelling(NamedTuple):
    """How one goal turns raw states into features, rewards and terminations."""

    feature_fn: FeatureFn
    reward_fn: RewardFn
    done_fn: DoneFn | None = None
    feature_names: Sequence[str] | None = None


def relabel_goals(dataset: TransitionDataset, goals: Sequence[np.ndarray | float],
                  make_features: Callable[[np.ndarray], Relabelling]) -> TransitionDataset:
    """The same motion data relabelled once per goal: len(goals) * len(dataset) transitions.

    Each copy records its goal in the unpaired raw field 'goal' (N, goal_dim), so the result can
    itself be relabelled again; goal-conditioned features should include the goal.
    """
    if len(goals) == 0:
        raise ValueError("relabel_goals needs at least one goal")
    copies = []
    for goal in goals:
        goal = np.atleast_1d(np.asarray(goal, dtype=np.float64))
        relabelled = dataset.relabel(*make_features(goal))
        relabelled.raw = {**relabelled.raw, "goal": np.broadcast_to(
            goal, (len(dataset),) + goal.shape).copy()}
        copies.append(relabelled)
    return concatenate(copies)
