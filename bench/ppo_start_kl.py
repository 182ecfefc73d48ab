"""How much of PPO's approx_kl is there before the first gradient step? Prints one JSON line per
iteration. Not a test.

    python bench/ppo_start_kl.py --config configs/stage1_a2.yaml --iterations 3

A training iteration collects with the policy's inference path (bf16 weight copies, no grad),
then updates the observation normaliser, then runs PPO on the autocast path. The KL between the
stored log-probabilities and the update path's, before any step, is what those two changes
alone contribute: `with_new_norm` is what the first minibatch sees, `with_rollout_norm` is the
two numeric paths' disagreement alone. Everything above it in progress.csv's approx_kl is the
updates' own.

    python bench/ppo_start_kl.py --config configs/stage1_back_swing.yaml --lrs 0,1e-5,2e-5 --minibatches 1024,4096

With --lrs, each iteration also runs one PPO update per (lr, minibatch) pair from the same weights
and optimiser state (a fixed lr, no KL target) and prints its approx_kl and clip fraction, then
advances with the config's own update, so later iterations start from a warmed-up Adam.
"""
from __future__ import annotations

import argparse
import copy
import dataclasses
import json
import os
import sys
import tempfile

import torch

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))

from mhc_core import config as config_io  # noqa: E402
from mhc_core.training.config import TrainConfig  # noqa: E402
from mhc_core.training.ppo import approx_kl, ppo_update  # noqa: E402
from mhc_core.training.runner import Trainer  # noqa: E402


def start_kl(model, storage) -> float:
    """approx_kl as ppo_update computes it, of the whole rollout, on the update's (grad) path."""
    obs = storage.obs.reshape(-1, storage.obs.shape[-1])
    act = storage.actions.reshape(-1, storage.actions.shape[-1])
    with torch.enable_grad():
        logp = model.distribution(obs).log_prob(act).sum(-1).detach()
    return approx_kl(logp, storage.log_probs.reshape(-1))


def update_kl(trainer, lr: float, minibatch: int) -> dict:
    """One update at a fixed lr from the trainer's current weights and optimiser, then undone."""
    model, opt = trainer.model, trainer.opt
    weights, opt_state = copy.deepcopy(model.state_dict()), copy.deepcopy(opt.state_dict())
    for group in opt.param_groups:
        group["lr"] = lr
    cfg = dataclasses.replace(trainer.cfg.ppo, lr=lr, minibatch=minibatch, desired_kl=None)
    stats = ppo_update(model, opt, trainer.storage, cfg, torch.Generator().manual_seed(0))
    model.load_state_dict(weights)
    opt.load_state_dict(opt_state)
    return {"lr": lr, "minibatch": minibatch, "approx_kl": stats["approx_kl"], "clip_frac": stats["clip_frac"]}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", default="configs/stage1_a2.yaml")
    ap.add_argument("--iterations", type=int, default=3)
    ap.add_argument("--lrs", default="", help="comma-separated fixed learning rates to try one update with")
    ap.add_argument("--minibatches", default="", help="comma-separated minibatch sizes (default: the config's)")
    args = ap.parse_args()
    cfg = config_io.load(TrainConfig, args.config)
    cfg = dataclasses.replace(cfg, run=dataclasses.replace(cfg.run, tensorboard=False))
    with tempfile.TemporaryDirectory() as run_dir:
        trainer = Trainer(cfg, run_dir)  # from run.init_from, if the config names one
        model = trainer.model
        for it in range(args.iterations):
            before = copy.deepcopy(model.norm.state_dict())
            trainer.collect()  # ends with the normaliser's update, as in training
            after = copy.deepcopy(model.norm.state_dict())
            with_new = start_kl(model, trainer.storage)
            model.norm.load_state_dict(before)
            with_rollout = start_kl(model, trainer.storage)
            model.norm.load_state_dict(after)
            print(json.dumps({"iteration": it, "with_new_norm": with_new, "with_rollout_norm": with_rollout,
                              "desired_kl": cfg.ppo.desired_kl}), flush=True)
            if args.lrs:
                minibatches = [int(m) for m in args.minibatches.split(",")] if args.minibatches else [cfg.ppo.minibatch]
                for lr in (float(v) for v in args.lrs.split(",")):
                    for mb in minibatches:
                        print(json.dumps({"iteration": it, **update_kl(trainer, lr, mb)}), flush=True)
                ppo_update(model, trainer.opt, trainer.storage, cfg.ppo, trainer.generator)


if __name__ == "__main__":
    main()
