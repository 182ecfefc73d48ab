"""Backing up under each clip's upper body, as training builds such episodes. Prints one JSON line
per clip, then a summary line. Not a test.

    python bench/backward_per_clip.py --checkpoint checkpoints/mhc_policy.pt [--height 0.55] [--mask joystick_sword_arm]

Each humanoid starts in one clip's first pose; its directive is that clip with the root channels
replaced by a constant joystick command (0.6 m/s backward, facing the clip's start heading, the
pelvis at --height) and masked to --mask (`joystick_upper`; `joystick_sword_arm`: the sword arm
alone, as FSM A2 gives it), which is how a joystick episode with an upper body is made in training
(mhc_core/directives/joystick_episodes.py). `ratio`: mean velocity along
the command over steps 30-120, over the commanded speed. `mhc eval stage1`'s backward_upper asks
the same through the executor for three sword clips.
"""
from __future__ import annotations

import argparse
import dataclasses
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))

from mhc_core import rotations as R  # noqa: E402
from mhc_core.directives.joystick_episodes import write_commands  # noqa: E402
from mhc_core.directives.layout import LAYOUT  # noqa: E402
from mhc_core.directives.masks import preset  # noqa: E402
from mhc_core.evaluation.rollout import policy_actions  # noqa: E402
from mhc_core.sim.env import MHCEnv  # noqa: E402
from mhc_core.training.checkpoint import load_policy  # noqa: E402

SPEED, STEPS, SETTLE = 0.6, 120, 30


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--checkpoint", default="checkpoints/mhc_policy.pt")
    ap.add_argument("--height", type=float, default=0.73)
    ap.add_argument("--mask", default="joystick_upper", help="the mask preset (a joystick_* one)")
    args = ap.parse_args()
    model, cfg, _ = load_policy(args.checkpoint)
    env = MHCEnv(dataclasses.replace(cfg, n_envs=len(cfg.clips), seed=0, auto_reset=False, fallen_init_prob=0.0))
    upper = preset(args.mask)
    for i, d in enumerate(env.clip_directives.full):
        values = d.values.copy()  # the env holds its last step past the end, as for any directive
        heading = float(R.heading(R.from_wxyz(d.qpos[0, 3:7])))
        write_commands(values, np.tile([SPEED, heading + np.pi, heading, args.height], (len(values), 1)))
        mask = upper & d.mask
        env.set_directive(i, dataclasses.replace(d, values=values * mask, mask=mask, qpos=None, qvel=None))
    env.place(np.arange(env.n), np.stack([d.qpos[0] for d in env.clip_directives.full]),
              np.stack([d.qvel[0] for d in env.clip_directives.full]))
    obs, along, fell = env.observe(), [], np.zeros(env.n, bool)
    for t in range(STEPS):
        command = env.reference(1)[:, LAYOUT.slices["root_linvel"]][:, :2]
        out = env.step(policy_actions(model, obs))
        obs = out.obs
        if t >= SETTLE:
            along.append((env.state.qvel[:, :2] * command).sum(1) / SPEED ** 2)
        fell |= out.info["fallen"]
    ratio = np.mean(along, 0)
    for i in np.argsort(ratio):
        print(json.dumps({"clip": cfg.clips[i], "ratio": round(float(ratio[i]), 3), "fell": bool(fell[i])}))
    print(json.dumps({"checkpoint": args.checkpoint, "height_m": args.height, "mask": args.mask,
                      "mean_ratio": round(float(ratio.mean()), 3), "fall_rate": round(float(fell.mean()), 3)}))


if __name__ == "__main__":
    main()
