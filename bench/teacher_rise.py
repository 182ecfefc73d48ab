"""What distill.down_view could teach: a training configuration's env, every episode a fallen start
under its own clip directive masked with one preset, driven by the get-up teacher's actions, the
teacher seeing the directive through `--view` (a preset, or `own`: as given), read in the student's
action mapping as DAgger labels them (entries beyond +-1 clipped). One JSON line per preset and view:
how many of the humanoids rose (env.got_up) and the share of label entries on given joints that
clipping changed. Not a test.

    python bench/teacher_rise.py configs/stage1_distill_down_view.yaml --presets full,proprio --views own,root
        [--clips Idle_Ready] [--absolute-when-down]
"""
from __future__ import annotations

import argparse
import dataclasses
import json
import os
import sys

import numpy as np
import torch
from tqdm import trange

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))

from mhc_core import config as config_io  # noqa: E402
from mhc_core.sim.actions import ActionMap  # noqa: E402
from mhc_core.sim.env import MHCEnv  # noqa: E402
from mhc_core.training.checkpoint import load_policy  # noqa: E402
from mhc_core.training.config import TrainConfig  # noqa: E402
from mhc_core.training.distill import teacher_view, translate  # noqa: E402


def fallen_env(cfg: TrainConfig, mask_preset: str, n: int, seed: int) -> MHCEnv:
    """cfg's env with every episode a fallen start under its clip directive masked with `mask_preset`
    (no joystick, no joints dropped, no standing replacement), never ended early."""
    e = cfg.env
    if not any(c.startswith("Fall_") for c in e.clips or ()):
        e = dataclasses.replace(e, rising_start_prob=0.0)  # rising starts come from the fall clips
    episode = dataclasses.replace(e.episode, mask_presets=(mask_preset,), joint_mask_prob=0.0,
                                  joystick=dataclasses.replace(e.episode.joystick, prob=0.0))
    return MHCEnv(dataclasses.replace(e, n_envs=n, seed=seed, fallen_init_prob=1.0, fallen_stand_prob=0.0,
                                      episode=episode, terminate_on_fall=False, terminate_on_drift=False))


def rise(cfg: TrainConfig, mask_preset: str, view: str, n: int, steps: int, seed: int) -> dict:
    env = fallen_env(cfg, mask_preset, n, seed)
    teacher, teacher_env, _ = load_policy(cfg.distill.getup_teacher)
    teacher_map = ActionMap(env.model, teacher_env.actions)
    obs, route = torch.from_numpy(env.reset()), np.ones(n, np.int64)
    clipped = entries = 0
    for _ in trange(steps, desc=f"{mask_preset} seen as {view}", leave=False):
        seen, _, masks = teacher_view(obs, route, env, None, None if view == "own" else view)
        masks = env.mask if masks is None else masks
        with torch.no_grad():
            a = teacher.act_mean(seen).clamp(-1, 1).numpy()
        ref, dof_vel = env.action_inputs(velocity=True)
        down = env.down_for_actions(ref)
        labels = translate(a, teacher_map, env.action_map, ref, dof_vel, masks, env.mask, down, clip=False)
        given = env.action_map.residual_dofs(ref, env.mask, down)  # rising rows' are read absolute
        clipped += int((np.abs(labels) > 1)[given].sum())
        entries += int(given.sum())
        obs = torch.from_numpy(env.step(np.clip(labels, -1, 1)).obs)
    out = {"preset": mask_preset, "view": view, "got_up": int(env.got_up.sum()), "of": n,
           "seconds": round(steps * cfg.env.physics.control_dt, 2), "clipped_share": round(clipped / max(entries, 1), 3)}
    env.close()
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("config")
    ap.add_argument("--presets", default="full,proprio")
    ap.add_argument("--views", default="own,root")
    ap.add_argument("--n", type=int, default=48)
    ap.add_argument("--steps", type=int, default=150)
    ap.add_argument("--seed", type=int, default=3)
    ap.add_argument("--clips", help="comma-separated: draw the directives from these clips alone")
    ap.add_argument("--absolute-when-down", action="store_true",
                    help="read the labels in the student's mapping with actions.absolute_when_down on")
    args = ap.parse_args()
    torch.set_num_threads(1)
    cfg = config_io.load(TrainConfig, args.config)
    env = cfg.env
    if args.clips:
        env = dataclasses.replace(env, clips=tuple(args.clips.split(",")), clip_weight_scale=None)
    if args.absolute_when_down:
        env = dataclasses.replace(env, actions=dataclasses.replace(env.actions, absolute_when_down=True))
    cfg = dataclasses.replace(cfg, env=env)
    if cfg.distill.getup_teacher is None:
        raise SystemExit(f"{args.config}: distill.getup_teacher is not set")
    for p in args.presets.split(","):
        for v in args.views.split(","):
            print(json.dumps({"config": args.config, **rise(cfg, p, v, args.n, args.steps, args.seed)}), flush=True)


if __name__ == "__main__":
    main()
