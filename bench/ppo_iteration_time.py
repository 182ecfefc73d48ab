"""Where a PPO iteration's wall time goes: collecting (of it, the actor's inference and the env's
steps) and the update, as Trainer.train runs them. One JSON line per iteration. Not a test; run it
with nothing else on the machine (pause a training run with kill -STOP, resume with kill -CONT).

    python bench/ppo_iteration_time.py --config configs/stage2_tracker_long.yaml --iterations 4 \
        --init-from checkpoints/stage2_tracker.pt
"""
from __future__ import annotations

import argparse
import dataclasses
import json
import os
import sys
import tempfile
import time

import torch

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))

from mhc_core import config as config_io  # noqa: E402
from mhc_core.training.config import TrainConfig  # noqa: E402
from mhc_core.training.runner import Trainer  # noqa: E402


def timed(fn, totals: dict, key: str):
    """fn, adding each call's wall seconds to totals[key]."""
    def wrapper(*args, **kwargs):
        t = time.perf_counter()
        out = fn(*args, **kwargs)
        totals[key] += time.perf_counter() - t
        return out
    return wrapper


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", required=True)
    ap.add_argument("--iterations", type=int, default=4)
    ap.add_argument("--init-from", default=None, help="a policy checkpoint (default: the config's run.init_from)")
    args = ap.parse_args()
    cfg = config_io.load(TrainConfig, args.config)
    run = dataclasses.replace(cfg.run, tensorboard=False, init_from=args.init_from or cfg.run.init_from)
    cfg = dataclasses.replace(cfg, run=run)
    with tempfile.TemporaryDirectory() as run_dir:
        trainer = Trainer(cfg, run_dir)
        totals = {"actor_s": 0.0, "env_step_s": 0.0}
        trainer.model.act = timed(trainer.model.act, totals, "actor_s")
        trainer.env.step = timed(trainer.env.step, totals, "env_step_s")
        for it in range(args.iterations):
            totals.update(actor_s=0.0, env_step_s=0.0)
            torch.set_num_threads(cfg.run.rollout_torch_threads)
            t0 = time.perf_counter()
            trainer.collect()
            t1 = time.perf_counter()
            torch.set_num_threads(cfg.run.torch_threads)
            trainer.update()
            t2 = time.perf_counter()
            print(json.dumps({"iteration": it, "samples": cfg.ppo.steps_per_env * trainer.env.n,
                              "collect_s": round(t1 - t0, 3), **{k: round(v, 3) for k, v in totals.items()},
                              "update_s": round(t2 - t1, 3), "epochs": cfg.ppo.epochs,
                              "minibatch": cfg.ppo.minibatch}), flush=True)
        trainer.env.close()


if __name__ == "__main__":
    main()
