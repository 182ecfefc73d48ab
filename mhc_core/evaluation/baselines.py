"""Baseline controllers for the evaluation tables. These are reference points, never results of ours.

`pd`: PD tracking of the reference hinge angles with no policy at all. With the environment's
residual action mode the PD target of every hinge the directive gives is the directive's next
angle plus `residual_scale * action`, so zero actions track the reference joint angles exactly;
the root is unactuated (free), so the character balances only as long as the reference pose
happens to keep it up. Hinges the directive does not give (keypoint masks) get the ASE default
target (the middle of the range), so the baseline has nothing to follow there.
"""
from __future__ import annotations

import dataclasses

import torch

from mhc_core.sim.env import EnvConfig

BASELINES = ("pd",)


class ZeroPolicy:
    """A stand-in for ActorCritic with act_mean returning zeros: the PD baseline."""

    name = "pd"

    def __init__(self, n_actions: int = 31):
        self.n_actions = n_actions

    def act_mean(self, obs: torch.Tensor) -> torch.Tensor:
        return torch.zeros(obs.shape[0], self.n_actions, dtype=torch.float32)

    def eval(self) -> "ZeroPolicy":
        return self


def baseline(name: str, env_cfg: EnvConfig | None = None) -> tuple[ZeroPolicy, EnvConfig]:
    """The baseline controller and the environment it needs (residual actions, whatever the
    checkpoint's own action mode: zeros in `absolute` mode would hold the range midpoints)."""
    if name not in BASELINES:
        raise ValueError(f"unknown baseline '{name}'; baselines: {list(BASELINES)}")
    cfg = env_cfg or EnvConfig()
    actions = dataclasses.replace(cfg.actions, mode="residual")
    return ZeroPolicy(), dataclasses.replace(cfg, actions=actions)
