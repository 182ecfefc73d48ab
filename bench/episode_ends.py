"""How a training configuration's episodes end under a checkpoint, per clip. One JSON line. Not a test.

    python bench/episode_ends.py --config configs/stage1_clip_teacher_kl.yaml --checkpoint CK [--steps 200]
        [--actions sampled|mean|zero] [--clips Fall_Right,...] [--n-envs 64]

The configuration's environment (auto-reset, early termination, its episode distribution) with the
checkpoint acting as in a training rollout (`sampled` actions at the configuration's std), or its
mean action, or a zero action (the evaluation's `pd` baseline: PD targets at the directive's own
angles under the residual mapping: what a policy adds to plain PD tracking), optionally on some clips alone. Per clip that an episode was on when
it ended (its segment's label): episodes, how many the drift rule and the fall rule ended (a
blow-up counts as a fall) and how many ran to their end, the median episode length and steps since
the segment began, and the terminations within `--jump-steps` of a jump between clips (the
directive's pose changes at once there, which no humanoid can follow).
"""
from __future__ import annotations

import argparse
import dataclasses
import json
from collections import defaultdict

import numpy as np

from mhc_core import config as config_io
from mhc_core.evaluation.baselines import baseline
from mhc_core.evaluation.rollout import policy_steps
from mhc_core.sim.env import MHCEnv
from mhc_core.training.checkpoint import load_policy
from mhc_core.training.config import TrainConfig


def collect_ends(env: MHCEnv, model, steps: int, seed: int = 0, sample: bool = True) -> list[dict]:
    """Every episode that ended in `steps` steps of `env` (policy_steps' arguments)."""
    ends = []
    for out in policy_steps(env, model, steps, seed, sample):
        info = out.info
        for k in range(len(info.get("episode_length", ()))):
            ends.append({"clip": info["episode_clip"][k], "length": int(info["episode_length"][k]),
                         "since_jump": int(info["episode_since_jump"][k]),
                         "terminated": bool(info["episode_terminated"][k]),
                         "drifted": bool(info["episode_drifted"][k])})
    return ends


def summarise(ends: list[dict], jump_steps: int = 5) -> dict:
    """Per clip (and 'all'): counts by cause and medians; a termination 'at a jump' ended within
    jump_steps of a segment's start that is not the episode's first step."""
    groups = defaultdict(list)
    for e in ends:
        groups[e["clip"]].append(e)
        groups["all"].append(e)
    out = {}
    for clip, es in sorted(groups.items(), key=lambda kv: -len(kv[1])):
        term = [e for e in es if e["terminated"]]
        out[clip] = {"episodes": len(es), "drift": sum(e["drifted"] for e in term),
                     "fall": sum(not e["drifted"] for e in term), "ran_to_end": len(es) - len(term),
                     "median_length": float(np.median([e["length"] for e in es])),
                     "median_since_jump": float(np.median([e["since_jump"] for e in es])),
                     "terminated_at_jump": sum(e["since_jump"] <= jump_steps and e["since_jump"] < e["length"]
                                               for e in term)}
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", required=True, help="a training configuration (YAML)")
    ap.add_argument("--checkpoint", required=True)
    ap.add_argument("--steps", type=int, default=200)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--jump-steps", type=int, default=5)
    ap.add_argument("--actions", choices=("sampled", "mean", "zero"), default="sampled")
    ap.add_argument("--clips", default=None, help="comma-separated clip names (default: the configuration's)")
    ap.add_argument("--n-envs", type=int, default=None)
    args = ap.parse_args()
    cfg = config_io.load(TrainConfig, args.config)
    env_cfg = dataclasses.replace(cfg.env, seed=args.seed)
    if args.clips:
        env_cfg = dataclasses.replace(env_cfg, clips=tuple(args.clips.split(",")))
    if args.n_envs:
        env_cfg = dataclasses.replace(env_cfg, n_envs=args.n_envs, bank_size=max(args.n_envs, 1))
    model, _, _ = load_policy(args.checkpoint)
    model.log_std.fill_(cfg.network.log_std)  # the configuration's exploration, as its training rolls out
    if args.actions == "zero":
        model, env_cfg = baseline("pd", env_cfg)
    env = MHCEnv(env_cfg)
    try:
        ends = collect_ends(env, model, args.steps, args.seed, sample=args.actions == "sampled")
    finally:
        env.close()
    print(json.dumps({"config": args.config, "checkpoint": args.checkpoint, "actions": args.actions, "steps": args.steps,
                      "n_envs": env.n, "clips": summarise(ends, args.jump_steps)}))


if __name__ == "__main__":
    main()
