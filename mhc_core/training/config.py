"""Everything a training run is, as data (YAML in configs/)."""
from __future__ import annotations

from dataclasses import dataclass

from mhc_core.sim.env import EnvConfig
from mhc_core.training.distill import DistillConfig
from mhc_core.training.networks import NetworkConfig
from mhc_core.training.ppo import PPOConfig
from mhc_core.training.style import StyleConfig


@dataclass(frozen=True)
class RunConfig:
    name: str = "mhc"
    seed: int = 0
    max_samples: int = 100_000_000
    max_wall_s: float = 36_000.0
    save_every: int = 10  # iterations
    eval_every: int = 10
    # Keep the policy every this many iterations as snapshots/policy_<iteration>.pt (0: off): the
    # quick evaluation is noisy and a run's last policy is not always its best under `mhc eval`.
    snapshot_every: int = 0
    eval_clips: int = 16
    eval_steps: int = 150
    torch_threads: int = 2  # the PPO update's
    # The rollout's. With torch's OpenMP workers sleeping between calls (mhc_core/__init__.py) a
    # second one helps: step 11's config ran at 1,724 samples/s with 1 and 1,804 with 2 (median of
    # 20 iterations on a 2-core AVX2 EPYC; 1,639 with 1 worker spinning, OMP_WAIT_POLICY=ACTIVE).
    rollout_torch_threads: int = 2
    tensorboard: bool = True
    init_from: str | None = None  # a policy checkpoint to start from (a curriculum step); ignored on --resume


@dataclass(frozen=True)
class TrainConfig:
    env: EnvConfig = EnvConfig()
    network: NetworkConfig = NetworkConfig()
    ppo: PPOConfig = PPOConfig()
    run: RunConfig = RunConfig()
    style: StyleConfig = StyleConfig()  # off by default: r = w_track r_track - energy
    distill: DistillConfig = DistillConfig()  # off by default; with a teacher, DAgger replaces PPO

    def __post_init__(self):
        if self.distill.enabled and self.style.enabled:
            # DAgger regresses on the teachers' actions: no reward is optimised, so a style
            # discriminator would train for nothing
            raise ValueError("style.enabled and distill.walk_teacher exclude each other: a distilling run "
                             "optimises no reward (give the teachers the style instead)")
