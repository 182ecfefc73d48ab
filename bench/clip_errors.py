"""Where a fully specified clip goes wrong under a checkpoint: per body, per time. One JSON line. Not a test.

    python bench/clip_errors.py --checkpoint CK Atk_SlashRight [Taunt_Roar ...]

The Stage-1 clip check's rollout (`mhc_core.evaluation.stage1.track_clip`, seed 0) and its
failed-frame rule (`metrics.failed_frames`: a body more than 1 m off): per clip, the failed frames
(and their runs, [first, last]) and the body furthest off in each, the frames whose pose is down (poses.fallen_poses; simulated
and clip), each body's mean error (mm), and every second the pelvis height
(simulated, clip) and the root's horizontal error.
"""
from __future__ import annotations

import argparse
import json
from collections import Counter

import numpy as np

from mhc_core.evaluation.metrics import failed_frames, runs_of
from mhc_core.evaluation.stage1 import track_clip
from mhc_core.executor import MHCExecutor
from mhc_core.sim.poses import fallen_poses
from mhc_core.skeleton import BODY_NAMES


def clip_errors(ex: MHCExecutor, name: str) -> dict:
    body, g = track_clip(ex, name)
    err = np.linalg.norm(body - g, axis=-1)  # (T, 17) m
    failed = failed_frames(body, g)
    every = max(1, round(1.0 / ex.control_dt))
    return {"clip": name, "frames": len(err), "failed_frames": int(failed.sum()), "failed_runs": runs_of(failed),
            "down_frames": np.flatnonzero(fallen_poses(body)).tolist(),
            "clip_down_frames": np.flatnonzero(fallen_poses(g)).tolist(),
            "worst_body_when_failed": dict(Counter(BODY_NAMES[i] for i in err[failed].argmax(axis=1))),
            "mean_error_mm": {b: round(1000 * float(err[:, i].mean())) for i, b in enumerate(BODY_NAMES)},
            "per_second": [{"t_s": round((k + 1) * ex.control_dt, 2), "pelvis_m": round(float(body[k, 0, 2]), 2),
                            "clip_pelvis_m": round(float(g[k, 0, 2]), 2),
                            "root_xy_error_m": round(float(np.linalg.norm(body[k, 0, :2] - g[k, 0, :2])), 2)}
                           for k in range(0, len(err), every)]}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("clips", nargs="+")
    ap.add_argument("--checkpoint", default=None, help="default: the shipped checkpoint")
    args = ap.parse_args()
    ex = MHCExecutor(args.checkpoint, n=1, seed=0)
    print(json.dumps({"checkpoint": args.checkpoint, "clips": [clip_errors(ex, c) for c in args.clips]}))


if __name__ == "__main__":
    main()
