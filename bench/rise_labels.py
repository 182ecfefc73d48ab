"""How far students are from the raised labels (distill.rise_height) in the Stage-1 get-up check's
states off the ground. One JSON line per student. Not a test.

    python bench/rise_labels.py STUDENT... [--teacher checkpoints/mhc_policy.pt] [--rise-height 0.9] [--n 64]

Each student runs the check's trials (`n` fallen poses, seed 0, the standing joystick for 5 s). At
each step, over the humanoids off the ground that have not stood yet (env.rising's rule): the mean
squared distance (summed over actions) of the student's action mean from the teacher's label for
the directive as given (`to_plain`) and for it raised (`to_raised`), and between the two labels
(`plain_to_raised`); labels in the student's action mapping, as DAgger translates them.
`rising_share`: those humanoid-steps of all; `got_up`: the trials that stood.
"""
from __future__ import annotations

import argparse
import json
import os
import sys

import numpy as np
import torch

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))

from mhc_core.directives.builders import joystick  # noqa: E402
from mhc_core.evaluation.rollout import policy_actions  # noqa: E402
from mhc_core.executor import MHCExecutor  # noqa: E402
from mhc_core.sim.poses import up_again  # noqa: E402
from mhc_core.training.distill import DistillConfig, Teachers, raise_root_heights  # noqa: E402

STEPS = 150  # the check's 5 s


def distances(student: str, teacher: str, rise_height: float, n: int) -> dict:
    ex = MHCExecutor(student, n=n, seed=0)
    env = ex.env
    # the teacher's labels in the student's action mapping, as DAgger gives them
    teachers, route = Teachers(DistillConfig(walk_teacher=teacher), env.cfg), np.zeros(n, np.int64)
    ex.reset_batch(poses=["fallen"] * n, seed=0)
    ex.execute_batch([joystick(0.0, 0.0, seconds=6)] * n, ex.control_dt)  # the check's first step
    up, sums, count = np.zeros(n, bool), np.zeros(3), 0
    obs = env.observe()
    for _ in range(STEPS - 1):
        fallen = env.is_fallen(env.state)
        up |= up_again(env.state.body_pos, fallen)
        rising = torch.from_numpy(~fallen & ~up)
        if rising.any():
            o = torch.from_numpy(obs)
            raised, _ = raise_root_heights(o, np.ones(n, bool), rise_height)
            with torch.no_grad():
                a_s = ex.model.act_mean(o)[rising]
            a_p, a_r = teachers.label(o, route, env)[rising], teachers.label(raised, route, env)[rising]
            sums += [((a - b) ** 2).sum(-1).sum().item() for a, b in ((a_s, a_p), (a_s, a_r), (a_p, a_r))]
            count += int(rising.sum())
        obs = env.step(policy_actions(ex.model, obs)).obs
    up |= up_again(env.state.body_pos, env.is_fallen(env.state))  # the last state
    mean = sums / max(count, 1)
    return {"student": student, "rising_share": round(count / (n * STEPS), 3), "got_up": int(up.sum()), "trials": n,
            "to_plain": round(mean[0], 3), "to_raised": round(mean[1], 3), "plain_to_raised": round(mean[2], 3)}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("students", nargs="+")
    ap.add_argument("--teacher", default="checkpoints/mhc_policy.pt")
    ap.add_argument("--rise-height", type=float, default=0.9)
    ap.add_argument("--n", type=int, default=64)
    args = ap.parse_args()
    for s in args.students:
        print(json.dumps({"teacher": args.teacher, **distances(s, args.teacher, args.rise_height, args.n)}), flush=True)


if __name__ == "__main__":
    main()
