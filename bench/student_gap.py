"""How far a student's actions are from its teacher's on the student's own rollout: the Stage-1 clip
check's rollout (`mhc eval stage1 --only clips`: a fully specified clip from its first pose) under
the student, with the teacher's action means read on the same observations at every step. One JSON
line per clip. Not a test.

    python bench/student_gap.py checkpoints/mhc_policy.pt checkpoints/clip_teacher_fall_left.pt --clips Fall_Left

Per clip: the root mean square of (student - teacher) over actions and steps, its largest per step,
and the steps whose gap exceeds `--sigma` (the noise on the action means of bench/clip_noise.py:
where a student is further from its teacher than that noise, the noise results say what to
expect), and the clip check's failed frames. A teacher that maps actions to PD targets otherwise is
translated into the student's mapping as DAgger labels (training/distill.py, Teachers.label); both
run in fp32 (the executor's actor, a handful of rows), so that a policy's gap to itself is 0.
"""
from __future__ import annotations

import argparse
import json
import os
import sys

import numpy as np
import torch

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))

from mhc_core.directives.builders import clip  # noqa: E402
from mhc_core.evaluation.metrics import failed_frames  # noqa: E402
from mhc_core.evaluation.rollout import policy_actions  # noqa: E402
from mhc_core.evaluation.stage1 import tracked_positions  # noqa: E402
from mhc_core.executor import MHCExecutor  # noqa: E402
from mhc_core.training.distill import DistillConfig, Teachers  # noqa: E402


def teacher_of(ex: MHCExecutor, teacher: str) -> Teachers:
    """`teacher` as the one teacher of the executor's policy in DAgger (every row routed to it), in
    fp32; the executor's env config keeps the student's actions, observations and world."""
    teachers = Teachers(DistillConfig(walk_teacher=teacher), ex.env.cfg)
    teachers.walk.actor.bf16 = False
    return teachers


def rollout_gap(ex: MHCExecutor, teachers: Teachers, name: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Humanoid 0 follows clip `name` from its first pose under the executor's policy, a control step
    at a time: ((steps, actions) student - teacher action means, then tracked_positions)."""
    d = clip(name)
    ex.reset_batch(poses=[f"{name}@0"] * ex.n)
    route = np.zeros(ex.n, np.int64)  # all to the one teacher
    gaps = []
    for _ in range(max(1, int(round(d.duration / ex.control_dt)))):
        obs = ex.env.observe()
        taught = teachers.label(torch.from_numpy(obs), route, ex.env).numpy()
        gaps.append(policy_actions(ex.model, obs)[0] - taught[0])
        ex.execute_batch([d] * ex.n, ex.control_dt)  # the same object: it continues
    return (np.array(gaps), *tracked_positions(ex, 0))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("student")
    ap.add_argument("teacher")
    ap.add_argument("--clips", required=True, help="comma-separated clip names")
    ap.add_argument("--sigma", type=float, default=0.02, help="the gap per action a step is counted above")
    args = ap.parse_args()
    ex = MHCExecutor(args.student, n=1, seed=0)
    teachers = teacher_of(ex, args.teacher)
    for name in args.clips.split(","):
        gap, body, g = rollout_gap(ex, teachers, name)
        per_step = np.sqrt((gap ** 2).mean(axis=1))
        print(json.dumps({"student": args.student, "teacher": args.teacher, "clip": name,
                          "rms_gap": round(float(np.sqrt((gap ** 2).mean())), 4),
                          "max_step_gap": round(float(per_step.max()), 4),
                          f"steps_over_{args.sigma}": int((per_step > args.sigma).sum()), "steps": len(per_step),
                          "failed_frames": int(failed_frames(body, g).sum())}))
    ex.close()


if __name__ == "__main__":
    main()
