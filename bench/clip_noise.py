"""How narrow a clip-tracking solution is: the Stage-1 clip check's rollout (`mhc eval stage1 --only
clips`: a fully specified clip from its first pose, success by the paper's failed-frame rule) with
Gaussian noise added to the policy's action means. One JSON line per checkpoint. Not a test.

    python bench/clip_noise.py checkpoints/clip_teacher_taunts.pt [--clips Taunt_Roar,Taunt_PoundChest] [--sigmas 0,0.02,0.05] [--reps 4] [--start F]

Per clip and sigma: the rollouts (one at sigma 0, which is deterministic; `reps` seeded ones above)
that succeed, and each one's failed frames. `--start F` begins each clip at its frame F instead of
its first (a fall's way back up: `--clips Fall_Backward --start 80`; lifted onto the floor). A
student's actions differ from its teacher's labels by a few hundredths (session 24); a clip the
teacher passes only without noise is one a student is unlikely to pass. Since session 26 the noise
(MHCExecutor.perturb_actions) starts at the first step; the `*_noise.jsonl` files of sessions 24-25
left the first step noise-free.
"""
from __future__ import annotations

import argparse
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))

from mhc_core.evaluation.metrics import episode_metrics, failed_frames  # noqa: E402
from mhc_core.evaluation.stage1 import CLIPS, track_clip  # noqa: E402
from mhc_core.executor import MHCExecutor  # noqa: E402


def noisy_track(ex: MHCExecutor, name: str, sigma: float, seed: int, start: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """stage1.track_clip's rollout of clip `name` from frame `start` with the action means perturbed
    by N(0, sigma) from the first step (MHCExecutor.perturb_actions, seeded with `seed`):
    (simulated, clip) global body positions."""
    ex.perturb_actions(sigma, seed)
    try:
        return track_clip(ex, name, start)
    finally:
        ex.perturb_actions(0.0)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("checkpoints", nargs="+")
    ap.add_argument("--clips", default=",".join(CLIPS[:5]), help="comma-separated clip names")
    ap.add_argument("--sigmas", default="0,0.02,0.05")
    ap.add_argument("--reps", type=int, default=4, help="seeded rollouts per clip at each sigma above 0")
    ap.add_argument("--start", type=int, default=0, help="the clip frame each rollout starts at")
    args = ap.parse_args()
    sigmas = [float(s) for s in args.sigmas.split(",")]
    for path in args.checkpoints:
        ex = MHCExecutor(path, n=1, seed=0)
        rows, failed = {}, {}
        for name in args.clips.split(","):
            rows[name], failed[name] = {}, {}
            for sigma in sigmas:
                runs = [noisy_track(ex, name, sigma, k, args.start) for k in range(1 if sigma == 0 else args.reps)]
                ok = sum(episode_metrics(*run, ex.control_dt).success for run in runs)
                rows[name][str(sigma)] = f"{ok}/{len(runs)}"
                failed[name][str(sigma)] = [int(failed_frames(*run).sum()) for run in runs]
        ex.close()
        print(json.dumps({"checkpoint": path, "start": args.start, "passed": rows, "failed_frames": failed}), flush=True)


if __name__ == "__main__":
    main()
