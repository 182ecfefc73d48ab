"""Throughput of the simulation in control steps per second (benchmarks, never tests).

(a) physics alone for N humanoids at the configured substeps, (b) the full env step with random
actions (observations, rewards, resets), (c) the full step with the policy network's inference.
"""
from __future__ import annotations

import dataclasses
import time

import numpy as np
import torch

from mhc_core.sim.env import EnvConfig, MHCEnv
from mhc_core.training.networks import ActorCritic, NetworkConfig


def _rate(fn, n_envs: int, steps: int) -> float:
    fn()  # warm-up
    t = time.perf_counter()
    for _ in range(steps):
        fn()
    return n_envs * steps / (time.perf_counter() - t)


def bench_env(cfg: EnvConfig = EnvConfig(), steps: int = 200, seed: int = 0, net: NetworkConfig = NetworkConfig(),
              torch_threads: int = 1) -> dict:
    torch.set_num_threads(torch_threads)
    env = MHCEnv(dataclasses.replace(cfg, seed=seed))
    rng = np.random.default_rng(seed)
    env.reset()
    n, nu = env.n, env.model.nu
    hold = env.physics.qpos[:, 7:].copy()
    physics = _rate(lambda: env.physics.step(hold), n, steps)
    env.reset()
    # Small random actions: a policy's, not a flailing humanoid's (which resets every step).
    full = _rate(lambda: env.step(rng.normal(0, 0.1, (n, nu)).astype(np.float32)), n, steps)
    model = ActorCritic(cfg.obs_size, nu, net)
    state = {"obs": env.reset()}

    def policy_step():
        with torch.no_grad():
            obs = torch.from_numpy(state["obs"])
            dist = model.distribution(obs)
            model.value(obs)
            state["obs"] = env.step(dist.sample().numpy()).obs

    policy = _rate(policy_step, n, steps)
    env.close()
    return {"n_envs": n, "substeps": cfg.physics.substeps, "physics_steps_per_s": round(physics),
            "env_steps_per_s": round(full), "policy_steps_per_s": round(policy),
            "env_over_physics": round(full / physics, 3), "policy_over_physics": round(policy / physics, 3)}
