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

from mhc_core.machine import describe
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
              torch_threads: int = 2, repeats: int = 3) -> dict:
    """(a), (b), (c) measured `repeats` times in turn, each figure the median: on a machine whose
    physics rate alone moved 10.4k-15.5k steps/s within a day, interleaving keeps the ratios
    comparing like with like. Torch gets as many threads as a training rollout
    (run.rollout_torch_threads), its OpenMP workers sleeping between calls (mhc_core/__init__.py)."""
    torch.set_num_threads(torch_threads)
    env = MHCEnv(dataclasses.replace(cfg, seed=seed))
    rng = np.random.default_rng(seed)
    model = ActorCritic(cfg.obs_size, env.model.nu, net)
    n, nu = env.n, env.model.nu
    state = {}

    def physics_step():
        env.physics.step(state["hold"])

    def env_step():
        # Small random actions: a policy's, not a flailing humanoid's (which resets every step).
        env.step(rng.normal(0, 0.1, (n, nu)).astype(np.float32))

    def policy_step():  # what a training rollout does per step (its critic runs once per rollout, batched)
        action, _ = model.act(torch.from_numpy(state["obs"]))
        state["obs"] = env.step(action.numpy()).obs

    runs = []
    for _ in range(max(1, repeats)):
        env.reset()
        state["hold"] = env.physics.qpos[:, 7:].copy()
        row = {"physics": _rate(physics_step, n, steps)}
        env.reset()
        row["env"] = _rate(env_step, n, steps)
        state["obs"] = env.reset()
        row["policy"] = _rate(policy_step, n, steps)
        runs.append(row)
    env.close()
    def median(f) -> float:
        return float(np.median([f(r) for r in runs]))

    out = {"n_envs": n, "substeps": cfg.physics.substeps, "repeats": len(runs), "torch_threads": torch_threads,
           "actor_bf16": model.actor.bf16,  # bf16 only on a CPU with bf16 units (networks.native_bf16)
           "machine": describe()}
    out.update({f"{k}_steps_per_s": round(median(lambda r, k=k: r[k][0])) for k in ("physics", "env", "policy")})
    out.update({f"{k}_over_physics": round(median(lambda r, k=k: r[k][0] / r["physics"][0]), 3) for k in ("env", "policy")})
    out.update({f"{k}_main_us": round(median(lambda r, k=k: r[k][1]), 2) for k in ("physics", "env", "policy")})
    return out
