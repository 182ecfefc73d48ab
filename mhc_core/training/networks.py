"""The MHC policy: an encoder over the masked directive window (+ its mask) to a 64-d embedding,
joined with proprioception; actor and critic MLPs. Hidden layers may run in bf16 where the CPU has
bf16 matrix units (native_bf16); output layers stay fp32, and rollout and update use the same path
so PPO ratios agree."""
from __future__ import annotations

import copy
import math
from contextlib import nullcontext
from dataclasses import dataclass

import torch
from torch import nn

from mhc_core.sim.observations import PROPRIO_SIZE

_LOG_SQRT_2PI = math.log(math.sqrt(2 * math.pi))  # as torch.distributions.Normal.log_prob has it


@dataclass(frozen=True)
class NetworkConfig:
    encoder: tuple[int, ...] = (512,)
    embedding: int = 64
    actor: tuple[int, ...] = (512, 256)
    critic: tuple[int, ...] = (512, 256)
    log_std: float = -2.0  # fixed exploration noise (the paper fixes it too, at -2.9)
    bf16: bool = True  # hidden layers in bf16, where native_bf16() (else fp32)


def native_bf16() -> bool:
    """Whether this CPU multiplies bf16 matrices in hardware (AMX or AVX512-BF16). Elsewhere torch
    emulates them: on a 2-core AVX2 EPYC a 128-humanoid actor step took 31.6 ms in bf16 against
    4.4 ms in fp32, and a training minibatch's forward and backward 1.39 s against 0.14 s."""
    cpu = torch.cpu
    return any(getattr(cpu, probe, lambda: False)() for probe in ("_is_amx_tile_supported", "_is_avx512_bf16_supported"))


def mlp(sizes: list[int]) -> nn.Sequential:
    layers = []
    for a, b in zip(sizes[:-1], sizes[1:]):
        layers += [nn.Linear(a, b), nn.ELU()]
    return nn.Sequential(*layers)


class RunningNorm(nn.Module):
    """Observation normalisation with running mean/variance (saved with the checkpoint)."""

    def __init__(self, size: int, clip: float = 5.0):
        super().__init__()
        self.register_buffer("mean", torch.zeros(size))
        self.register_buffer("var", torch.ones(size))
        self.register_buffer("count", torch.tensor(1e-4))
        self.clip = clip

    @torch.no_grad()
    def update(self, x: torch.Tensor) -> None:
        b_mean, b_var, b_n = x.mean(0), x.var(0, unbiased=False), x.shape[0]
        delta = b_mean - self.mean
        total = self.count + b_n
        self.mean += delta * b_n / total
        self.var.copy_((self.var * self.count + b_var * b_n + delta ** 2 * self.count * b_n / total) / total)
        self.count.copy_(total)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return ((x - self.mean) / torch.sqrt(self.var + 1e-5)).clamp(-self.clip, self.clip)


class Tower(nn.Module):
    """Directive encoder + MLP head over [proprioception, embedding]."""

    def __init__(self, obs_size: int, out: int, hidden: tuple[int, ...], cfg: NetworkConfig):
        super().__init__()
        directive_size = obs_size - PROPRIO_SIZE
        self.encoder = nn.Sequential(mlp([directive_size, *cfg.encoder]), nn.Linear(cfg.encoder[-1], cfg.embedding))
        self.body = mlp([PROPRIO_SIZE + cfg.embedding, *hidden])
        self.head = nn.Linear(hidden[-1], out)
        self.bf16 = cfg.bf16 and native_bf16()

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        if self.bf16 and not torch.is_grad_enabled():
            return self._infer_bf16(obs)
        ctx = torch.autocast("cpu", dtype=torch.bfloat16) if self.bf16 else nullcontext()
        with ctx:
            z = self.encoder(obs[:, PROPRIO_SIZE:])
            h = self.body(torch.cat([obs[:, :PROPRIO_SIZE], z.to(obs.dtype)], dim=1))
        return self.head(h.float())

    def _infer_bf16(self, obs: torch.Tensor) -> torch.Tensor:
        """forward's numbers (the same bf16 casts), with the hidden layers' weights cast once per
        update instead of by autocast at every call (a fifth of a 128-humanoid actor step)."""
        encoder, body = self._bf16_copies()
        bf = torch.bfloat16
        z = encoder(obs[:, PROPRIO_SIZE:].to(bf))
        h = body(torch.cat([obs[:, :PROPRIO_SIZE].to(bf), z], dim=1))
        return self.head(h.float())

    def _bf16_copies(self) -> tuple[nn.Module, nn.Module]:
        # A parameter's _version moves with every in-place change (optimiser step, load_state_dict).
        version = tuple(p._version for p in (*self.encoder.parameters(), *self.body.parameters()))
        cached = self.__dict__.get("_bf16_cache")
        if cached is None or cached[0] != version:
            cached = (version, copy.deepcopy(self.encoder).to(torch.bfloat16), copy.deepcopy(self.body).to(torch.bfloat16))
            self.__dict__["_bf16_cache"] = cached  # not a submodule: never saved
        return cached[1], cached[2]


class ActorCritic(nn.Module):
    def __init__(self, obs_size: int, n_actions: int, cfg: NetworkConfig = NetworkConfig()):
        super().__init__()
        self.cfg = cfg
        self.obs_size, self.n_actions = obs_size, n_actions
        self.norm = RunningNorm(obs_size)
        self.actor = Tower(obs_size, n_actions, cfg.actor, cfg)
        self.critic = Tower(obs_size, 1, cfg.critic, cfg)
        self.register_buffer("log_std", torch.full((n_actions,), cfg.log_std))
        nn.init.uniform_(self.actor.head.weight, -1e-3, 1e-3)  # start near the directive's own pose
        nn.init.zeros_(self.actor.head.bias)

    def act_mean(self, obs: torch.Tensor) -> torch.Tensor:
        return self.actor(self.norm(obs))

    def value(self, obs: torch.Tensor) -> torch.Tensor:
        return self.critic(self.norm(obs)).squeeze(-1)

    def distribution(self, obs: torch.Tensor) -> torch.distributions.Normal:
        return torch.distributions.Normal(self.act_mean(obs), self.log_std.exp())

    @torch.inference_mode()
    def act(self, obs: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """A rollout step's inference: sampled actions and their log-probabilities (the actor only).
        distribution(obs)'s sample and log_prob written out, the same numbers and random draws:
        building the distribution and no_grad's bookkeeping were 0.3-0.4 ms of a 3.3 ms step for
        128 humanoids."""
        mean = self.act_mean(obs)
        scale = self.log_std.exp().expand_as(mean)
        action = torch.normal(mean, scale)
        logp = -((action - mean) ** 2) / (2 * scale ** 2) - scale.log() - _LOG_SQRT_2PI
        return action, logp.sum(-1)
