"""The style reward (paper eq. 1, r = w_track r_track + w_style r_style - energy): part-wise AMP
discriminators over 10-frame windows of ASE's per-frame features.

Pieces, bottom up:
- `frame_features` (one core) and its two front ends, `reference_frame_features` (a clip's
  MotionFeatures: the "real" data) and `sim_frame_features` (the simulation's BodyState: the
  policy's data); identical for the same pose (tested to < 1e-5).
- `PART_FEATURES`: per body part, the indices of the per-frame features that belong to it.
- `ReferenceSampler`: random windows of consecutive clip frames, clips drawn by library.weights.
- `FrameHistory`: per-env rolling window of the last `window` frames, reset with the first frame.
- `PolicyReplay`: ring buffer of past policy windows (float16).
- `StyleDiscriminators`: one MLP per part; BCE (ASE's), gradient penalty on the reference
  inputs, L2 on the output weights (logit regularisation) and on all weights (weight decay).
- `StyleReward`: the whole thing as the env loop sees it (reset / step / update / state_dict);
  with `enabled=False` it builds nothing and returns zeros.

Feature windows are oldest frame first; a discriminator input is the part's slice of every frame
of the window, flattened. Inputs are normalised with the reference data's (static) mean and std
and clipped to +-5 std (rl_games' normaliser clip, which ASE uses).
"""
from __future__ import annotations

import copy
from contextlib import nullcontext
from dataclasses import dataclass

import numpy as np
import torch
import torch.nn.functional as F
from torch import nn

from mhc_core import rotations as R
from mhc_core.motion.features import MotionFeatures, heading_inverse, to_heading_frame
from mhc_core.motion.kinematics import dof_to_local_rot
from mhc_core.skeleton import (BODY_GROUPS, BODY_NAMES, DOF_SLICES, JOINT_BODIES, JOINT_BODY_IDS, KEY_BODIES,
                               LOWER_BODY, body_ids)
from mhc_core.training.networks import native_bf16


@dataclass(frozen=True)
class StyleConfig:
    enabled: bool = False
    window: int = 10  # frames per discriminator input (30 Hz)
    parts: tuple[str, ...] = ("upper_right", "upper_left", "root", "lower", "full")
    hidden: tuple[int, ...] = (256, 128)
    lr: float = 1e-4
    grad_penalty: float = 5.0  # * E_ref |d logit / d input|^2
    logit_reg: float = 0.01  # * |W_out|^2
    weight_decay: float = 1e-4  # * sum |W|^2 over every layer (ASE's disc_weight_decay)
    replay_size: int = 200_000  # policy windows kept (float16: 2.9 kB each at the default sizes)
    replay_fraction: float = 0.5  # share of each policy minibatch drawn from the replay buffer
    batch: int = 1024  # policy windows per minibatch (as many reference windows)
    updates_per_iter: int = 1  # passes over the iteration's new policy windows
    reward_scale: float = 1.0
    bf16: bool = True  # hidden layers under bf16 autocast (output layer fp32) where native, as networks.Tower


# -- per-frame features -------------------------------------------------------------------------
KEY_IDS = body_ids(KEY_BODIES)
_BLOCKS = [("root_h", 1), ("root_rot", 6), ("root_linvel", 3), ("root_angvel", 3)]
_BLOCKS += [(f"rot:{b}", 6) for b, _ in JOINT_BODIES]
_BLOCKS += [(f"dofvel:{b}", len(axes)) for b, axes in JOINT_BODIES]
_BLOCKS += [(f"key:{b}", 3) for b in KEY_BODIES]
FEATURE_SLICES: dict[str, slice] = {}
_start = 0
for _name, _width in _BLOCKS:
    FEATURE_SLICES[_name] = slice(_start, _start + _width)
    _start += _width
FEATURE_SIZE = _start  # 1 + 6 + 3 + 3 + 13*6 + 31 + 7*3 = 143
ROOT_BLOCKS = ("root_h", "root_rot", "root_linvel", "root_angvel")
assert [FEATURE_SLICES[f"dofvel:{b}"].start - FEATURE_SLICES["dofvel:torso"].start for b, _ in JOINT_BODIES] == \
    [DOF_SLICES[b].start for b, _ in JOINT_BODIES]


def frame_features(root_pos, root_rot, root_linvel, root_angvel, dof, dof_vel, key_pos) -> np.ndarray:
    """The one core: (N, FEATURE_SIZE) float32 from world-frame root state (xyzw), hinge angles
    and velocities (N, 31), and key body positions (N, 7, 3) in world coordinates."""
    n = len(root_pos)
    inv = heading_inverse(root_rot)
    joint_rot = dof_to_local_rot(dof, root_rot)[:, JOINT_BODY_IDS]  # what the hinges make: reachable by construction
    parts = [
        root_pos[:, 2:3],
        R.quat_to_6d(R.quat_mul(inv, root_rot)),
        R.quat_rotate(inv, root_linvel),
        R.quat_rotate(inv, root_angvel),
        R.quat_to_6d(joint_rot).reshape(n, -1),
        dof_vel,
        to_heading_frame(root_pos, root_rot, key_pos).reshape(n, -1),
    ]
    return np.concatenate(parts, axis=1).astype(np.float32)


def reference_frame_features(f: MotionFeatures) -> np.ndarray:
    """Features of every frame of a clip (T, FEATURE_SIZE)."""
    return frame_features(f.root_pos, f.root_rot, f.root_linvel, f.root_angvel, f.dof, f.dof_vel,
                          f.body_pos[:, KEY_IDS])


def sim_frame_features(s, ids: np.ndarray | None = None) -> np.ndarray:
    """Features of simulated humanoids (N, FEATURE_SIZE) from a BodyState (or rows `ids` of it).
    Velocities come from qvel (exact state, not the one-substep-old sensors); the free joint's
    angular velocity is body-frame in MuJoCo, turned to world here as the clips' is."""
    sel = slice(None) if ids is None else np.asarray(ids)
    qpos, qvel, pos, rot = s.qpos[sel], s.qvel[sel], s.body_pos[sel], s.body_rot[sel]
    root_rot = rot[:, 0]
    return frame_features(pos[:, 0], root_rot, qvel[:, :3], R.quat_rotate(root_rot, qvel[:, 3:6]), qpos[:, 7:],
                          qvel[:, 6:], pos[:, KEY_IDS])


def part_bodies(part: str) -> tuple[str, ...]:
    if part == "full":
        return BODY_NAMES
    if part == "root":
        return ("pelvis",)
    if part == "lower":
        return LOWER_BODY
    if part in BODY_GROUPS:
        return BODY_GROUPS[part]
    raise KeyError(f"unknown style part '{part}'; known: full, root, lower, {sorted(BODY_GROUPS)}")


def part_feature_ids(part: str) -> np.ndarray:
    """Per-frame feature indices of a part: the root channel if the part holds the pelvis, the
    joint rotations and hinge velocities of its jointed bodies, the positions of its key bodies."""
    bodies = set(part_bodies(part))
    names = list(ROOT_BLOCKS) if "pelvis" in bodies else []
    names += [f"rot:{b}" for b, _ in JOINT_BODIES if b in bodies]
    names += [f"dofvel:{b}" for b, _ in JOINT_BODIES if b in bodies]
    names += [f"key:{b}" for b in KEY_BODIES if b in bodies]
    if not names:
        raise ValueError(f"style part '{part}' has no features")
    return np.concatenate([np.arange(FEATURE_SLICES[k].start, FEATURE_SLICES[k].stop) for k in names])


PART_FEATURES = {p: part_feature_ids(p) for p in StyleConfig.parts}


# -- reference data -----------------------------------------------------------------------------
class ReferenceSampler:
    """Random windows of `window` consecutive frames from the library's clips: a clip by
    library.weights (renormalised over clips at least `window` long), a start uniform in it."""

    def __init__(self, library, window: int, rng: np.random.Generator):
        self.window, self.rng = window, rng
        feats = [reference_frame_features(f) for f in library.features]
        lengths = np.array([len(x) for x in feats])
        self.frames = np.concatenate(feats)  # (total, F) float32
        self.clip_start = np.concatenate([[0], np.cumsum(lengths)[:-1]])
        self.n_starts = lengths - window + 1  # valid starts per clip
        w = np.where(self.n_starts > 0, np.asarray(library.weights, float), 0.0)
        if w.sum() <= 0:
            raise ValueError(f"no clip has {window} frames")
        self.p = w / w.sum()
        self._offsets = np.arange(window)

    def sample_starts(self, n: int) -> np.ndarray:
        clip = self.rng.choice(len(self.p), size=n, p=self.p)
        k = np.floor(self.rng.random(n) * self.n_starts[clip]).astype(np.int64)
        return self.clip_start[clip] + np.minimum(k, self.n_starts[clip] - 1)

    def sample(self, n: int) -> np.ndarray:
        """(n, window, F) float32."""
        return self.frames[self.sample_starts(n)[:, None] + self._offsets]

    def state_dict(self) -> dict:
        return {"rng": copy.deepcopy(self.rng.bit_generator.state)}

    def load_state_dict(self, st: dict) -> None:
        self.rng.bit_generator.state = st["rng"]


def reference_stats(frames: np.ndarray, min_std: float = 1e-2) -> tuple[np.ndarray, np.ndarray]:
    return frames.mean(0).astype(np.float32), np.maximum(frames.std(0), min_std).astype(np.float32)


# -- policy data --------------------------------------------------------------------------------
class FrameHistory:
    """The last `window` frames of each env, oldest first; `reset` fills an env's window with its
    first frame (k, F), or with a whole given window (k, window, F)."""

    def __init__(self, n_envs: int, window: int, feature_size: int):
        self.buf = np.zeros((n_envs, window, feature_size), np.float32)

    def push(self, frames: np.ndarray) -> None:
        self.buf[:, :-1] = self.buf[:, 1:]
        self.buf[:, -1] = frames

    def reset(self, ids: np.ndarray, frames: np.ndarray) -> None:
        frames = np.asarray(frames, np.float32)
        self.buf[ids] = frames if frames.ndim == 3 else frames[:, None, :]

    def windows(self) -> np.ndarray:
        return self.buf.copy()

    def state_dict(self) -> dict:
        return {"buf": self.buf.copy()}

    def load_state_dict(self, st: dict) -> None:
        self.buf[...] = st["buf"]


class PolicyReplay:
    """Ring buffer of policy windows, stored float16 (the discriminator sees bf16 anyway)."""

    def __init__(self, capacity: int, shape: tuple[int, ...]):
        self.capacity, self.shape = int(capacity), tuple(shape)
        self.data = np.zeros((self.capacity, *self.shape), np.float16)
        self.head, self.size = 0, 0  # next slot to write; filled slots

    def __len__(self) -> int:
        return self.size

    def add(self, x: np.ndarray) -> None:
        x = np.clip(np.asarray(x), -6e4, 6e4)[-self.capacity:]
        idx = (self.head + np.arange(len(x))) % self.capacity
        self.data[idx] = x
        self.head = int((self.head + len(x)) % self.capacity)
        self.size = min(self.size + len(x), self.capacity)

    def sample(self, n: int, rng: np.random.Generator) -> np.ndarray:
        return self.data[rng.integers(0, self.size, n)].astype(np.float32)

    def state_dict(self) -> dict:
        return {"data": torch.from_numpy(self.data[:self.size].copy()), "head": self.head, "size": self.size}

    def load_state_dict(self, st: dict) -> None:
        self.head, self.size = int(st["head"]), int(st["size"])
        self.data[:self.size] = st["data"].numpy()


# -- discriminators -----------------------------------------------------------------------------
class PartDiscriminator(nn.Module):
    def __init__(self, size: int, hidden: tuple[int, ...], bf16: bool):
        super().__init__()
        layers, a = [], size
        for b in hidden:
            layers += [nn.Linear(a, b), nn.ReLU()]
            a = b
        self.body = nn.Sequential(*layers)
        self.head = nn.Linear(a, 1)
        self.bf16 = bf16 and native_bf16()

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        ctx = torch.autocast("cpu", dtype=torch.bfloat16) if self.bf16 else nullcontext()
        with ctx:
            h = self.body(x)
        return self.head(h.float()).squeeze(-1)


class StyleDiscriminators(nn.Module):
    """One discriminator per part over (N, window, FEATURE_SIZE) windows; each sees its part's
    feature slice of every frame. Loss per part (ASE's): 0.5 BCE(policy -> 0) + 0.5 BCE(ref -> 1)
    + grad_penalty E_ref|d logit/d x|^2 (x: the normalised reference input) + logit_reg |W_out|^2
    + weight_decay sum|W|^2; parts share nothing, so the summed loss trains each on its own."""

    def __init__(self, part_features: dict[str, np.ndarray], cfg: StyleConfig = StyleConfig(),
                 mean: np.ndarray | None = None, std: np.ndarray | None = None, seed: int = 0):
        super().__init__()
        self.cfg = cfg
        self.parts = list(part_features)
        self._cols = {}  # numpy column indices per part; None where the part is every feature in order
        for p, idx in part_features.items():
            idx = np.asarray(idx, np.int64)
            self.register_buffer(f"idx_{p}", torch.from_numpy(idx.copy()))
            self._cols[p] = None if np.array_equal(idx, np.arange(FEATURE_SIZE)) else idx
        mean = np.zeros(FEATURE_SIZE) if mean is None else mean
        std = np.ones(FEATURE_SIZE) if std is None else std
        self.register_buffer("mean", torch.as_tensor(mean, dtype=torch.float32))
        self.register_buffer("std", torch.as_tensor(std, dtype=torch.float32))
        with torch.random.fork_rng(devices=[]):  # leave the caller's torch RNG (policy init) alone
            torch.manual_seed(seed)
            self.nets = nn.ModuleDict({p: PartDiscriminator(cfg.window * len(idx), cfg.hidden, cfg.bf16)
                                       for p, idx in part_features.items()})
        self.opt = torch.optim.Adam(self.nets.parameters(), lr=cfg.lr)
        self.replay = PolicyReplay(cfg.replay_size, (cfg.window, len(self.mean)))
        self.rng = np.random.default_rng([seed, 7])

    def _idx(self, p: str) -> torch.Tensor:
        return getattr(self, f"idx_{p}")

    def part_input(self, windows: np.ndarray, p: str) -> torch.Tensor:
        """(N, window * n_p): the part's features of every frame, normalised, clipped, flattened.
        (numpy gathers the feature columns 5-10x faster than torch.index_select on the last axis.)"""
        idx, cols = self._idx(p), self._cols[p]
        sel = windows if cols is None else np.ascontiguousarray(windows[:, :, cols])
        x = (torch.from_numpy(sel) - self.mean[idx]) / self.std[idx]
        return x.clamp(-5.0, 5.0).reshape(len(sel), -1)

    def logits(self, windows) -> dict[str, torch.Tensor]:
        windows = np.asarray(windows, np.float32)
        return {p: self.nets[p](self.part_input(windows, p)) for p in self.parts}

    @torch.no_grad()
    def reward(self, windows) -> np.ndarray:
        """(N,) float32: reward_scale * mean over parts of -log(max(1 - sigmoid(logit), 1e-4))."""
        lg = self.logits(windows)
        r = torch.stack([-torch.log((1.0 - torch.sigmoid(x)).clamp(min=1e-4)) for x in lg.values()]).mean(0)
        return (self.cfg.reward_scale * r).numpy().astype(np.float32)

    def loss_terms(self, policy_windows, reference_windows) -> dict[str, torch.Tensor]:
        cfg = self.cfg
        xp, xr = np.asarray(policy_windows, np.float32), np.asarray(reference_windows, np.float32)
        total = bce_sum = gp_sum = 0.0
        lp_all, lr_all = [], []
        for p in self.parts:
            net = self.nets[p]
            ip = self.part_input(xp, p)
            ir = self.part_input(xr, p).requires_grad_(True)  # the penalty's gradient is taken here
            lp, lr = net(ip), net(ir)
            bce = 0.5 * (F.binary_cross_entropy_with_logits(lp, torch.zeros_like(lp))
                         + F.binary_cross_entropy_with_logits(lr, torch.ones_like(lr)))
            g = torch.autograd.grad(lr.sum(), ir, create_graph=True)[0]
            gp = g.pow(2).sum(-1).mean()
            weights = [m.weight for m in net.modules() if isinstance(m, nn.Linear)]
            total = total + bce + cfg.grad_penalty * gp + cfg.logit_reg * net.head.weight.pow(2).sum() \
                + cfg.weight_decay * sum(w.pow(2).sum() for w in weights)
            bce_sum, gp_sum = bce_sum + bce, gp_sum + gp
            lp_all.append(lp)
            lr_all.append(lr)
        k = len(self.parts)
        return {"loss": total, "bce": bce_sum / k, "grad_penalty": gp_sum / k,
                "logit_policy": torch.stack(lp_all), "logit_reference": torch.stack(lr_all)}

    def n_policy_split(self) -> tuple[int, int]:
        """(new, replayed) policy windows per minibatch."""
        n_rep = int(round(self.cfg.batch * self.cfg.replay_fraction)) if len(self.replay) > 0 else 0
        return max(self.cfg.batch - n_rep, 1), n_rep

    def update(self, policy_windows: np.ndarray, reference) -> dict[str, float]:
        """Train on this iteration's policy windows (M, W, F) (+ replayed ones), then store them.
        `reference`: an array of reference windows (drawn from with replacement) or an object
        with `.sample(n)` (a ReferenceSampler: fresh windows every minibatch)."""
        policy_windows = np.asarray(policy_windows, np.float32)
        m = len(policy_windows)
        n_new, n_rep = self.n_policy_split()
        sums: dict[str, float] = {}
        steps = 0
        for _ in range(self.cfg.updates_per_iter):
            perm = self.rng.permutation(m)
            for s in range(0, m, n_new):
                pol = policy_windows[perm[s:s + n_new]]
                if n_rep:
                    pol = np.concatenate([pol, self.replay.sample(n_rep, self.rng)])
                if hasattr(reference, "sample"):
                    ref = reference.sample(len(pol))
                else:
                    ref = reference[self.rng.integers(0, len(reference), len(pol))]
                t = self.loss_terms(pol, ref)
                self.opt.zero_grad(set_to_none=True)
                t["loss"].backward()
                self.opt.step()
                with torch.no_grad():
                    lp, lr = t["logit_policy"], t["logit_reference"]
                    row = {"disc_loss": t["loss"].item() / len(self.parts), "disc_bce": t["bce"].item(),
                           "disc_grad_penalty": t["grad_penalty"].item(),
                           "disc_acc_policy": (lp < 0).float().mean().item(),
                           "disc_acc_reference": (lr > 0).float().mean().item(),
                           "disc_logit_policy": lp.mean().item(), "disc_logit_reference": lr.mean().item()}
                for k_, v in row.items():
                    sums[k_] = sums.get(k_, 0.0) + v
                steps += 1
        self.replay.add(policy_windows)
        return {k_: v / max(steps, 1) for k_, v in sums.items()}

    def full_state_dict(self) -> dict:
        return copy.deepcopy({"nets": self.state_dict(), "opt": self.opt.state_dict(),
                              "rng": self.rng.bit_generator.state}) | {"replay": self.replay.state_dict()}

    def load_full_state_dict(self, st: dict) -> None:
        self.load_state_dict(st["nets"])
        self.opt.load_state_dict(st["opt"])
        self.rng.bit_generator.state = st["rng"]
        self.replay.load_state_dict(st["replay"])


# -- the env-loop facade ------------------------------------------------------------------------
class StyleReward:
    """Style reward for a batched env loop.

    reset(state)                       after env.reset(): every env's window = its first frame
    step(state, done, pre_reset_state) after env.step(): (N,) rewards, before any weight. `state`
        is env.state (after auto-reset); `pre_reset_state` the BodyState before it (equal for envs
        that did not reset). Without it, envs that reset this step repeat their previous reward
        and their window is not used for training.
    update()                           once per iteration: discriminator update on its windows
    state_dict() / load_state_dict()   everything, for a bit-for-bit resume
    """

    def __init__(self, cfg: StyleConfig, library, n_envs: int, seed: int = 0):
        self.cfg, self.n = cfg, n_envs
        self.enabled = cfg.enabled
        if not self.enabled:
            return
        self.sampler = ReferenceSampler(library, cfg.window, np.random.default_rng([seed, 5]))
        mean, std = reference_stats(self.sampler.frames)
        self.disc = StyleDiscriminators({p: part_feature_ids(p) for p in cfg.parts}, cfg, mean, std, seed)
        self.history = FrameHistory(n_envs, cfg.window, FEATURE_SIZE)
        self._pending: list[np.ndarray] = []
        self._last = np.zeros(n_envs, np.float32)

    def reset(self, state) -> None:
        if self.enabled:
            self.history.reset(np.arange(self.n), sim_frame_features(state))
            self._last[:] = 0.0

    def step(self, state, done: np.ndarray, pre_reset_state=None) -> np.ndarray:
        if not self.enabled:
            return np.zeros(self.n, np.float32)
        done = np.asarray(done, bool)
        frames = sim_frame_features(pre_reset_state if pre_reset_state is not None else state)
        self.history.push(frames)
        win = self.history.windows()
        r = self.disc.reward(win)
        if pre_reset_state is None and done.any():
            r[done] = self._last[done]
            self._pending.append(win[~done])
        else:
            self._pending.append(win)
        self._last = r.copy()
        if done.any():
            ids = np.flatnonzero(done)
            self.history.reset(ids, frames[ids] if pre_reset_state is None else sim_frame_features(state, ids))
        return r

    def update(self) -> dict[str, float]:
        if not self.enabled or not self._pending:
            return {}
        policy = np.concatenate(self._pending)
        self._pending = []
        stats = self.disc.update(policy, self.sampler)
        stats["style_reward_policy"] = float(self.disc.reward(policy[-self.cfg.batch:]).mean())
        stats["style_reward_reference"] = float(self.disc.reward(self.sampler.sample(self.cfg.batch)).mean())
        return stats

    def state_dict(self) -> dict:
        if not self.enabled:
            return {"enabled": False}
        pending = np.concatenate(self._pending) if self._pending else \
            np.zeros((0, self.cfg.window, FEATURE_SIZE), np.float32)
        return {"enabled": True, "disc": self.disc.full_state_dict(), "sampler": self.sampler.state_dict(),
                "history": self.history.state_dict(), "pending": pending, "last": self._last.copy()}

    def load_state_dict(self, st: dict) -> None:
        if bool(st.get("enabled", False)) != self.enabled:
            raise ValueError(f"style state was saved with enabled={st.get('enabled')}, this run has {self.enabled}")
        if not self.enabled:
            return
        self.disc.load_full_state_dict(st["disc"])
        self.sampler.load_state_dict(st["sampler"])
        self.history.load_state_dict(st["history"])
        self._pending = [st["pending"].copy()] if len(st["pending"]) else []
        self._last = st["last"].copy()
