"""Rollout storage for PPO: (T, N) arrays, GAE with truncation bootstrapping."""
from __future__ import annotations

import torch


class RolloutStorage:
    def __init__(self, steps: int, n_envs: int, obs_size: int, n_actions: int):
        self.steps, self.n = steps, n_envs
        self.obs = torch.zeros(steps, n_envs, obs_size)
        self.actions = torch.zeros(steps, n_envs, n_actions)
        self.log_probs = torch.zeros(steps, n_envs)
        self.values = torch.zeros(steps, n_envs)
        self.rewards = torch.zeros(steps, n_envs)
        self.dones = torch.zeros(steps, n_envs)
        self.advantages = torch.zeros(steps, n_envs)
        self.returns = torch.zeros(steps, n_envs)
        self.t = 0

    def add(self, obs, actions, log_probs, rewards, dones) -> None:
        """One step; the values come afterwards for the whole rollout (set_values)."""
        t = self.t
        self.obs[t], self.actions[t], self.log_probs[t] = obs, actions, log_probs
        self.rewards[t], self.dones[t] = rewards, dones
        self.t += 1

    @torch.no_grad()
    def set_values(self, value_fn, chunk: int = 8192) -> None:
        """The critic's values of every stored observation, in large batches: the rollout's
        per-step inference is the actor's alone (the critic there cost as much again)."""
        flat = self.obs.reshape(-1, self.obs.shape[-1])
        self.values.copy_(torch.cat([value_fn(flat[i:i + chunk]) for i in range(0, len(flat), chunk)]).reshape(self.values.shape))

    def compute_gae(self, last_values: torch.Tensor, gamma: float, lam: float) -> None:
        gae = torch.zeros(self.n)
        for t in reversed(range(self.steps)):
            next_v = last_values if t == self.steps - 1 else self.values[t + 1]
            not_done = 1.0 - self.dones[t]
            delta = self.rewards[t] + gamma * next_v * not_done - self.values[t]
            gae = delta + gamma * lam * not_done * gae
            self.advantages[t] = gae
        self.returns = self.advantages + self.values
        self.t = 0

    def minibatches(self, size: int, generator: torch.Generator):
        total = self.steps * self.n
        flat = lambda x: x.reshape(total, *x.shape[2:])  # noqa: E731
        obs, act, logp, adv, ret, val = map(flat, (self.obs, self.actions, self.log_probs, self.advantages,
                                                   self.returns, self.values))
        adv = (adv - adv.mean()) / (adv.std() + 1e-8)
        perm = torch.randperm(total, generator=generator)
        for start in range(0, total, size):
            i = perm[start:start + size]
            yield obs[i], act[i], logp[i], adv[i], ret[i], val[i]
