"""Throughput of the simulation in control steps per second (benchmarks, never tests).

(a) physics alone for N humanoids at the configured substeps, (b) the full env step with random
actions (observations, rewards, resets), (c) the full step with the policy network's inference.
Besides the rates, each reports the main thread's CPU time per humanoid-step (`*_main_us`): the
numpy and Python work outside the rollout threads, which stays comparable on a shared machine.
"""
from __future__ import annotations

import dataclasses
import time

import numpy as np
import torch

from mhc_core.sim.env import EnvConfig, MHCEnv
from mhc_core.training.networks import ActorCritic, NetworkConfig


def _rate(fn, n_envs: int, steps: int) -> tuple[float, float]:
    """(control steps per second, main-thread CPU microseconds per humanoid-step)."""
    fn()  # warm-up
    t, cpu = time.perf_counter(), time.thread_time()
    for _ in range(steps):
        fn()
    return n_envs * steps / (time.perf_counter() - t), 1e6 * (time.thread_time() - cpu) / (n_envs * steps)


def bench_env(cfg: EnvConfig = EnvConfig(), steps: int = 200, seed: int = 0, net: NetworkConfig = NetworkConfig(),
              torch_threads: int = 1) -> dict:
    torch.set_num_threads(torch_threads)
    env = MHCEnv(dataclasses.replace(cfg, seed=seed))
    rng = np.random.default_rng(seed)
    env.reset()
    n, nu = env.n, env.model.nu
    hold = env.physics.qpos[:, 7:].copy()
    physics, physics_main = _rate(lambda: env.physics.step(hold), n, steps)
    env.reset()
    # Small random actions: a policy's, not a flailing humanoid's (which resets every step).
    full, full_main = _rate(lambda: env.step(rng.normal(0, 0.1, (n, nu)).astype(np.float32)), n, steps)
    model = ActorCritic(cfg.obs_size, nu, net)
    state = {"obs": env.reset()}

    def policy_step():  # what a training rollout does per step (its critic runs once per rollout, batched)
        action, _ = model.act(torch.from_numpy(state["obs"]))
        state["obs"] = env.step(action.numpy()).obs

    policy, policy_main = _rate(policy_step, n, steps)
    env.close()
    return {"n_envs": n, "substeps": cfg.physics.substeps, "physics_steps_per_s": round(physics),
            "env_steps_per_s": round(full), "policy_steps_per_s": round(policy),
            "env_over_physics": round(full / physics, 3), "policy_over_physics": round(policy / physics, 3),
            "physics_main_us": round(physics_main, 2), "env_main_us": round(full_main, 2),
            "policy_main_us": round(policy_main, 2)}
