"""Deterministic batched rollouts of a policy on given directives, recording what metrics need."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np
import torch

from mhc_core.directives.directive import Directive
from mhc_core.sim.env import MHCEnv


@dataclass
class Recording:
    body_pos: np.ndarray  # (T+1, N, 17, 3), index 0 = start
    root_vel: np.ndarray  # (T+1, N, 3)
    qpos: np.ndarray  # (T+1, N, 38)
    fallen: np.ndarray  # (T+1, N) bool


def policy_actions(model, obs: np.ndarray) -> np.ndarray:
    with torch.no_grad():
        return model.act_mean(torch.from_numpy(obs)).numpy()


def policy_steps(env: MHCEnv, model, steps: int, seed: int = 0, sample: bool = True):
    """`steps` StepOutputs of an auto-resetting `env` (a training configuration's episodes) from a
    reset under `model`'s sampled actions, or its mean actions (`sample` False: any stand-in with
    act_mean, such as the PD baseline's ZeroPolicy)."""
    torch.manual_seed(seed)
    obs = env.reset()
    for _ in range(steps):
        if sample:
            with torch.no_grad():
                action = model.act(torch.from_numpy(obs))[0].numpy()
        else:
            action = policy_actions(model, obs)
        out = env.step(action)
        obs = out.obs
        yield out


def run_directives(env: MHCEnv, model, directives: list[Directive], steps: int,
                   init: list[tuple[np.ndarray, np.ndarray]] | None = None, *,
                   on_step: Callable[[int], None] | None = None) -> Recording:
    """Each humanoid i follows directives[i] from its first frame (or from init[i]).
    `on_step(k)`, if given, is called after each step k = 1..steps (progress bars)."""
    n = len(directives)
    assert n == env.n and not env.cfg.auto_reset
    for i, d in enumerate(directives):
        env.set_directive(i, d)
    q0 = np.stack([init[i][0] if init else d.qpos[0] for i, d in enumerate(directives)])
    v0 = np.stack([init[i][1] if init else d.qvel[0] for i, d in enumerate(directives)])
    env.place(np.arange(n), q0, v0)
    rec = [_snapshot(env)]
    obs = env.observe()
    for k in range(steps):
        out = env.step(policy_actions(model, obs))
        obs = out.obs
        rec.append(_snapshot(env))
        if on_step is not None:
            on_step(k + 1)
    return Recording(*(np.stack([r[k] for r in rec]) for k in range(4)))


def _snapshot(env: MHCEnv):
    s = env.state
    return s.body_pos.copy(), s.qvel[:, :3].copy(), s.qpos.copy(), env.is_fallen(s)
