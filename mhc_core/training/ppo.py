"""The PPO update (clipped surrogate, clipped value loss), CleanRL-style."""
from __future__ import annotations

from dataclasses import dataclass

import torch
from torch import nn

from mhc_core.training.networks import ActorCritic
from mhc_core.training.storage import RolloutStorage


@dataclass(frozen=True)
class PPOConfig:
    steps_per_env: int = 32
    epochs: int = 5
    minibatch: int = 4096
    lr: float = 2e-4
    gamma: float = 0.98
    lam: float = 0.95
    clip: float = 0.2
    value_coef: float = 1.0
    bound_coef: float = 10.0  # keeps action means inside [-1, 1]
    max_grad_norm: float = 1.0
    # rsl_rl's adaptive step: after each minibatch, lr /= 1.5 when KL > 2 desired, *= 1.5 when
    # KL < desired / 2 (within lr_min..lr_max). None keeps lr fixed.
    desired_kl: float | None = None
    lr_min: float = 1e-5
    lr_max: float = 1e-3


def ppo_update(model: ActorCritic, opt: torch.optim.Optimizer, storage: RolloutStorage, cfg: PPOConfig,
               generator: torch.Generator) -> dict[str, float]:
    stats = {"policy_loss": 0.0, "value_loss": 0.0, "approx_kl": 0.0, "clip_frac": 0.0}
    n = 0
    for _ in range(cfg.epochs):
        for obs, act, old_logp, adv, ret, old_v in storage.minibatches(cfg.minibatch, generator):
            dist = model.distribution(obs)
            logp = dist.log_prob(act).sum(-1)
            ratio = (logp - old_logp).exp()
            pg = -torch.min(ratio * adv, ratio.clamp(1 - cfg.clip, 1 + cfg.clip) * adv).mean()
            v = model.value(obs)
            v_clip = old_v + (v - old_v).clamp(-cfg.clip, cfg.clip)
            v_loss = torch.max((v - ret) ** 2, (v_clip - ret) ** 2).mean()
            bound = (dist.mean.abs() - 1.0).clamp(min=0).pow(2).sum(-1).mean()
            loss = pg + cfg.value_coef * v_loss + cfg.bound_coef * bound
            opt.zero_grad(set_to_none=True)
            loss.backward()
            # clipped apart: the critic's large early value errors must not shrink the actor's step
            nn.utils.clip_grad_norm_(model.actor.parameters(), cfg.max_grad_norm)
            nn.utils.clip_grad_norm_(model.critic.parameters(), cfg.max_grad_norm)
            opt.step()
            with torch.no_grad():
                kl = approx_kl(logp, old_logp)
                stats["policy_loss"] += pg.item()
                stats["value_loss"] += v_loss.item()
                stats["approx_kl"] += kl
                stats["clip_frac"] += ((ratio - 1).abs() > cfg.clip).float().mean().item()
            n += 1
            if cfg.desired_kl is not None:
                adapt_lr(opt, kl, cfg)
    out = {k: v / max(n, 1) for k, v in stats.items()}
    out["lr"] = opt.param_groups[0]["lr"]
    return out


def approx_kl(logp: torch.Tensor, old_logp: torch.Tensor) -> float:
    """The k3 estimator of KL(old || new) from log-probabilities of the old policy's actions."""
    diff = logp - old_logp
    return ((diff.exp() - 1) - diff).mean().item()


def adapt_lr(opt: torch.optim.Optimizer, kl: float, cfg: PPOConfig) -> None:
    lr = opt.param_groups[0]["lr"]
    if kl > 2.0 * cfg.desired_kl:
        lr = max(cfg.lr_min, lr / 1.5)
    elif kl < 0.5 * cfg.desired_kl:
        lr = min(cfg.lr_max, lr * 1.5)
    for group in opt.param_groups:
        group["lr"] = lr
