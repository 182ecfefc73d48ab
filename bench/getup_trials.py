"""Get-up trials from fallen poses, more of them than `mhc eval stage1` runs. One JSON line per
checkpoint. Not a test.

    python bench/getup_trials.py checkpoints/mhc_policy.pt runs/stage1_getup/policy.pt --seeds 0,1,2,3 --n 16 [--seconds 10]
    python bench/getup_trials.py checkpoints/mhc_policy.pt --clip Idle_Ready --masks full,proprio,root

Each seed draws `n` fallen poses and runs `mhc eval stage1`'s get-up check on them (a standing
joystick directive for 5 s, or `seconds`; up: the pelvis above 0.7 m in a pose that is not down, at
some step). `got_up` counts those, `up_by_s` those up by each whole second (a slow get-up and one
stuck in a crouch differ there); `ended_up` counts the trials whose last pose is not down (poses.fallen_poses;
until session 10 it asked only for the head env.HEAD_OVER_PELVIS above the pelvis, which a humanoid
folded over on feet, sword and shield does not have).

With `--clip NAME`, the directive is that clip under each of `--masks` (one line per mask), anchored at
the humanoid as the executor anchors a clip: whether it rises to a pose-bearing directive (a full
clip's), which a catch-up from the ground and a fall clip's way back up need, and not only to a joystick.
"""
from __future__ import annotations

import argparse
import json
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))

from mhc_core.directives.builders import clip  # noqa: E402
from mhc_core.evaluation.stage1 import _getup  # noqa: E402
from mhc_core.executor import MHCExecutor  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("checkpoints", nargs="+")
    ap.add_argument("--seeds", default="0,1,2,3")
    ap.add_argument("--n", type=int, default=16, help="trials per seed")
    ap.add_argument("--seconds", type=float, default=5.0, help="the trial's length (the check's: 5 s)")
    ap.add_argument("--clip", help="rise to this clip's directive instead of the standing joystick")
    ap.add_argument("--masks", default="full", help="with --clip: comma-separated mask presets, one line each")
    args = ap.parse_args()
    seeds = [int(s) for s in args.seeds.split(",")]
    unders = [(None, None)] if args.clip is None else [(m, clip(args.clip, mask=m)) for m in args.masks.split(",")]
    for ck in args.checkpoints:
        for mask, directive in unders:
            cases = [c for s in seeds for c in _getup(MHCExecutor(ck, n=args.n, seed=s), s, args.seconds, directive)["cases"]]
            first = [c["first_up_s"] for c in cases if c["got_up"]]
            up_by = {k: sum(t <= k for t in first) for k in range(1, int(args.seconds) + 1)}
            under = {} if directive is None else {"clip": args.clip, "mask": mask}
            print(json.dumps({"checkpoint": ck, **under, "trials": len(cases), "seconds": args.seconds, "got_up": len(first),
                              "up_by_s": up_by, "ended_up": sum(c["ended_up"] for c in cases)}), flush=True)


if __name__ == "__main__":
    main()
