"""How much of a teacher's labels a student's action mapping cannot express: the share of label
entries beyond +-1 once the teacher's PD targets are read in the student's mapping, by episode kind,
on the student's own rollouts in a training configuration's env. One JSON line. Not a test.

    python bench/label_clipping.py configs/stage1_distill_clips_joy.yaml STUDENT.pt
        [--teacher checkpoints/mhc_policy.pt] [--residual-scales 0.5,0.75,1.0] [--n 64] [--steps 150]

Distillation across mappings (mhc_core/training/distill.py) clips those entries, so the student is
taught PD targets other than the teacher's there. Each --residual-scales entry reads the targets in
the configuration's mapping with that `actions.residual_scale`. Rows on the ground (env.down) are
left out; `sword_shoulder` is the share on right_shoulder_x/y/z alone.
"""
from __future__ import annotations

import argparse
import dataclasses
import json
from collections import defaultdict

import numpy as np
import torch
from tqdm import trange

from mhc_core import config as config_io
from mhc_core.sim.actions import ActionMap
from mhc_core.sim.env import MHCEnv
from mhc_core.training.checkpoint import load_policy
from mhc_core.training.config import TrainConfig


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("config")
    ap.add_argument("student")
    ap.add_argument("--teacher", default="checkpoints/mhc_policy.pt")
    ap.add_argument("--residual-scales", default="0.5,0.75,1.0")
    ap.add_argument("--n", type=int, default=64, help="humanoids")
    ap.add_argument("--steps", type=int, default=150)
    ap.add_argument("--seed", type=int, default=7)
    args = ap.parse_args()
    torch.set_num_threads(1)
    cfg = config_io.load(TrainConfig, args.config)
    env = MHCEnv(dataclasses.replace(cfg.env, n_envs=args.n, seed=args.seed))
    student, _, _ = load_policy(args.student)
    teacher, teacher_env, _ = load_policy(args.teacher)
    teacher_map = ActionMap(env.model, teacher_env.actions)
    scales = [float(s) for s in args.residual_scales.split(",")]
    student_maps = {s: ActionMap(env.model, dataclasses.replace(cfg.env.actions, residual_scale=s)) for s in scales}
    names = [env.model.actuator(i).name for i in range(env.model.nu)]
    shoulder = np.array([n.startswith("right_shoulder") for n in names])
    beyond = defaultdict(lambda: np.zeros(len(scales)))
    beyond_shoulder = defaultdict(lambda: np.zeros(len(scales)))
    rows = defaultdict(int)
    obs = env.reset()
    for _ in trange(args.steps, desc="rollout", unit="step"):
        o = torch.from_numpy(obs)
        with torch.inference_mode():
            taught, acted = teacher.act_mean(o).numpy(), student.act_mean(o).numpy()
        ref_next, dof_vel = env.action_inputs(velocity=True)
        down = env.down_for_actions(ref_next)
        targets = teacher_map.targets(np.clip(taught, -1.0, 1.0), ref_next, env.mask, dof_vel, down)
        outside = np.stack([np.abs(m.actions_for(targets, ref_next, env.mask, dof_vel, clip=False, down=down)) > 1.0
                            for m in student_maps.values()])  # (scales, N, nu)
        for i in np.flatnonzero(~env.down):
            kind = env.labels[i].split("+")[0]
            rows[kind] += 1
            beyond[kind] += outside[:, i].sum(-1)
            beyond_shoulder[kind] += outside[:, i, shoulder].sum(-1)
        obs = env.step(acted).obs
    nu, ns = len(names), int(shoulder.sum())
    print(json.dumps({"config": args.config, "student": args.student, "teacher": args.teacher, "residual_scales": scales,
                      "kinds": {k: {"rows": rows[k], "beyond": [round(float(x) / (rows[k] * nu), 4) for x in beyond[k]],
                                    "sword_shoulder": [round(float(x) / (rows[k] * ns), 4) for x in beyond_shoulder[k]]}
                                for k in sorted(rows, key=rows.get, reverse=True)}}))


if __name__ == "__main__":
    main()
