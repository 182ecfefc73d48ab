"""Checkpoints: a small policy file (shippable) and a full resume file (optimiser, env, RNG)."""
from __future__ import annotations

import dataclasses
import os
from pathlib import Path

import torch

from mhc_core import config as config_io
from mhc_core.sim.env import EnvConfig
from mhc_core.training.networks import ActorCritic, NetworkConfig

POLICY_FORMAT = 1


class CheckpointError(ValueError):
    pass


def atomic_save(obj, path: Path) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(path.suffix + ".tmp")
    torch.save(obj, tmp)
    os.replace(tmp, path)


def save_policy(model: ActorCritic, env_cfg: EnvConfig, path: Path, meta: dict | None = None) -> None:
    atomic_save({"format": POLICY_FORMAT, "network": dataclasses.asdict(model.cfg), "env": dataclasses.asdict(env_cfg),
                 "obs_size": model.obs_size, "n_actions": model.n_actions,
                 "state_dict": model.state_dict(),
                 "meta": meta or {}}, path)


def load_policy(path: str | Path) -> tuple[ActorCritic, EnvConfig, dict]:
    """The policy and the environment configuration it was trained with."""
    path = Path(path)
    if not path.is_file():
        raise CheckpointError(f"{path}: checkpoint not found")
    try:
        ck = torch.load(path, map_location="cpu", weights_only=False)
    except Exception as exc:
        raise CheckpointError(f"{path}: not a readable checkpoint (corrupt or truncated?): {exc}") from None
    if not isinstance(ck, dict) or ck.get("format") != POLICY_FORMAT:
        raise CheckpointError(f"{path}: field 'format' is {ck.get('format') if isinstance(ck, dict) else None}, "
                              f"expected {POLICY_FORMAT}")
    for key in ("network", "env", "obs_size", "n_actions", "state_dict"):
        if key not in ck:
            raise CheckpointError(f"{path}: missing field '{key}'")
    env_cfg = config_io.build(EnvConfig, ck["env"], str(path))
    net_cfg = config_io.build(NetworkConfig, ck["network"], str(path))
    model = ActorCritic(ck["obs_size"], ck["n_actions"], net_cfg)
    if env_cfg.obs_size != ck["obs_size"]:
        raise CheckpointError(f"{path}: obs_size {ck['obs_size']} does not match its env config ({env_cfg.obs_size})")
    try:
        model.load_state_dict(ck["state_dict"])
    except RuntimeError as exc:
        raise CheckpointError(f"{path}: weights do not fit the network: {exc}") from None
    model.eval()
    return model, env_cfg, ck.get("meta", {})


def world_differences(a: EnvConfig, b: EnvConfig) -> list[str]:
    """The env fields, of those that give an action and an observation their meaning, in which a and b differ."""
    return [field for field in ("physics", "actions", "window") if getattr(a, field) != getattr(b, field)]


def blend_policies(first: str | Path, second: str | Path, weight: float) -> tuple[ActorCritic, EnvConfig, dict]:
    """The policy whose every weight and normaliser statistic is (1 - weight) * first's + weight *
    second's (WiSE-FT's interpolation of a model with its own fine-tune: along the line between
    the two, a fine-tune's new skills can come at less cost to the old ones). Both must be the same
    network over the same observations and actions; the blend keeps second's env configuration and
    exploration noise (network.log_std: not a weight, and the deployed policy acts by its mean)."""
    if not 0.0 <= weight <= 1.0:
        raise CheckpointError(f"blend weight must be in [0, 1], got {weight}")
    a, env_a, meta_a = load_policy(first)
    b, env_b, meta_b = load_policy(second)
    if dataclasses.replace(a.cfg, log_std=b.cfg.log_std) != b.cfg or (a.obs_size, a.n_actions) != (b.obs_size, b.n_actions):
        raise CheckpointError(f"{second}: network {b.cfg} ({b.obs_size} -> {b.n_actions}) is not {first}'s "
                              f"{a.cfg} ({a.obs_size} -> {a.n_actions}): only the same network blends")
    differ = world_differences(env_a, env_b)
    if differ:
        raise CheckpointError(f"{second}: env.{differ[0]} differs from {first}'s: the policies act in different worlds")
    sa, sb = a.state_dict(), b.state_dict()
    b.load_state_dict({k: torch.lerp(sa[k], sb[k], weight) if sb[k].is_floating_point() and k != "log_std" else sb[k]
                       for k in sb})
    meta = {"blend": {"first": str(first), "second": str(second), "weight": weight},
            "samples": meta_b.get("samples"), "first_meta": meta_a, "second_meta": meta_b}
    return b, env_b, meta
