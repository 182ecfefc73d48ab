"""How often the tracking reward's cascade reaches each term under a checkpoint. One JSON line. Not a test.

    python bench/reward_gates.py --config configs/stage1_clip_teacher_loose.yaml --checkpoint CK
        [--groups "Atk_SlashRight,Atk_SlashLeft;Fall_Right"] [--steps 150] [--n-envs 64]

The configuration's environment rolled out with the checkpoint's sampled actions (at the
configuration's std), once per group of clips (default: the configuration's clips as one group).
Per group and CASCADE term: the share of humanoid-steps on which the term counts under the
paper's cascade (every earlier given term passes its threshold), and the term's mean value where
given. A term past the root terms that rarely counts pays the policy nothing for tracking it.
"""
from __future__ import annotations

import argparse
import dataclasses
import json

import numpy as np

from mhc_core import config as config_io
from mhc_core.evaluation.rollout import policy_steps
from mhc_core.sim.env import MHCEnv
from mhc_core.sim.rewards import CASCADE, cascade_passing
from mhc_core.training.checkpoint import load_policy
from mhc_core.training.config import TrainConfig

TERMS = tuple(term for term, *_ in CASCADE)


def gate_rates(env: MHCEnv, model, steps: int, seed: int = 0) -> dict:
    """Per CASCADE term: {"counts": share of humanoid-steps it counts on, "mean": its mean value
    where given} over `steps` steps of `env` under `model`."""
    values = []
    for out in policy_steps(env, model, steps, seed):
        values.append(np.stack([out.info["terms"][t] for t in TERMS], 1))  # NaN: not given
    r = np.concatenate(values)
    given = ~np.isnan(r)
    counts = given & cascade_passing(np.nan_to_num(r), given)
    return {t: {"counts": round(float(counts[:, j].mean()), 3),
                "mean": round(float(np.nanmean(r[:, j])), 3) if given[:, j].any() else None}
            for j, t in enumerate(TERMS)}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", required=True, help="a training configuration (YAML)")
    ap.add_argument("--checkpoint", required=True)
    ap.add_argument("--groups", default=None, help="';'-separated groups of comma-separated clip names")
    ap.add_argument("--steps", type=int, default=150)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--n-envs", type=int, default=64)
    args = ap.parse_args()
    cfg = config_io.load(TrainConfig, args.config)
    groups = [tuple(g.split(",")) for g in args.groups.split(";")] if args.groups else [cfg.env.clips]
    model, _, _ = load_policy(args.checkpoint)
    model.log_std.fill_(cfg.network.log_std)
    out = {}
    for clips in groups:
        env = MHCEnv(dataclasses.replace(cfg.env, seed=args.seed, clips=clips, n_envs=args.n_envs,
                                         bank_size=args.n_envs))
        try:
            out[",".join(clips)] = gate_rates(env, model, args.steps, args.seed)
        finally:
            env.close()
    print(json.dumps({"config": args.config, "checkpoint": args.checkpoint, "steps": args.steps,
                      "n_envs": args.n_envs, "groups": out}))


if __name__ == "__main__":
    main()
