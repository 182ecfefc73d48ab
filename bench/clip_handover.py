"""A clip followed by one controller up to a frame and another from there: the Stage-1 clip check's
rollout (full directive from the clip's first pose) with the policy swapped at frame `--at`. How a
teacher for a clip's later part does from the states an earlier controller leaves (a fall's rise
teacher after the shipped checkpoint's drop), rather than from the clip's own poses. One JSON line.
Not a test.

    python bench/clip_handover.py --first CK_OR_TRAJECTORY_NPZ --then CK [--clip Fall_Backward] [--at 70] [--n 8] [--noise 0.02] [--noise-seed 1000]

`--first` is a policy checkpoint, or a trajectory teacher file (bench/sampling_search.py --out:
its controller plus its offsets, for the frames it covers). Per noise level (0, then `--noise` on
every humanoid's action means, seeded): the failed frames of each of the `--n` rollouts (the rule
allows 10% of the clip's frames) and the failed runs of the first.
"""
from __future__ import annotations

import argparse
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))

from mhc_core.directives.builders import clip  # noqa: E402
from mhc_core.evaluation.metrics import failed_frames, runs_of  # noqa: E402
from mhc_core.evaluation.stage1 import tracked_positions  # noqa: E402
from mhc_core.executor import MHCExecutor  # noqa: E402
from mhc_core.training.checkpoint import load_policy, world_differences  # noqa: E402
from mhc_core.training.trajectory_teacher import TrajectoryTeacher  # noqa: E402


def handover(ex: MHCExecutor, then, name: str, at: int, offsets: np.ndarray | None = None) -> list[np.ndarray]:
    """ex's policy (plus `offsets` (frames, actions) where given) follows clip `name` from its first
    pose up to frame `at`, then policy `then` to the clip's end: each humanoid's failed frames."""
    d = clip(name)
    if not 1 <= at < d.length:
        raise ValueError(f"--at must be a frame in [1, {d.length - 1}] of {name}, got {at}")
    ex.reset_batch(poses=[f"{name}@0"] * ex.n)
    first = ex.model
    extra = None
    if offsets is not None:
        extra = np.zeros((at, ex.n, offsets.shape[1]), np.float32)
        covered = min(at, len(offsets))
        extra[:covered] = offsets[:covered, None]
    ex.execute_batch([d] * ex.n, at * ex.control_dt, action_offsets=extra)
    ex.model = then
    try:
        ex.execute_batch([d] * ex.n, (d.length - at) * ex.control_dt)
    finally:
        ex.model = first
    return [failed_frames(*tracked_positions(ex, i)) for i in range(ex.n)]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--first", required=True, help="a policy checkpoint or a trajectory teacher .npz")
    ap.add_argument("--then", required=True, help="the policy checkpoint from frame --at on")
    ap.add_argument("--clip", default="Fall_Backward")
    ap.add_argument("--at", type=int, default=70)
    ap.add_argument("--n", type=int, default=8)
    ap.add_argument("--noise", type=float, default=0.02)
    ap.add_argument("--noise-seed", type=int, default=1000)
    args = ap.parse_args()
    offsets = None
    first = args.first
    if first.endswith(".npz"):
        t = TrajectoryTeacher.load(first)
        t.check_controller(first)
        first, offsets = t.checkpoint, t.offsets
    ex = MHCExecutor(first, n=args.n, seed=0)
    then, then_env, _ = load_policy(args.then)
    differ = world_differences(then_env, ex.env.cfg)
    if differ:  # its actions would be read under the first policy's mapping
        raise SystemExit(f"{args.then}: env.{', env.'.join(differ)} differ from {first}'s: no handover between them")
    then.actor.bf16 = ex.model.actor.bf16  # the executor's inference settings for its batch size
    rows = {}
    for sigma in (0.0, args.noise):
        ex.perturb_actions(sigma, args.noise_seed)
        failed = handover(ex, then, args.clip, args.at, offsets)
        rows[str(sigma)] = {"failed_frames": sorted(int(f.sum()) for f in failed), "first_runs": runs_of(failed[0])}
    ex.perturb_actions(0.0)
    ex.close()
    print(json.dumps({"first": args.first, "then": args.then, "clip": args.clip, "at": args.at, "n": args.n,
                      "noise_seed": args.noise_seed, "by_sigma": rows}))


if __name__ == "__main__":
    main()
