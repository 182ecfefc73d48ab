"""The Stage-1 clip check (`mhc eval stage1 --only clips`: 7 fully specified clips from their first
pose, success by the paper's failed-frame rule) over a run's snapshots. One JSON line. Not a test.

    python bench/clip_check_snapshots.py runs/NAME/snapshots [--every 25] [--first 0] [--last N]

Per snapshot: the successes of 7, the mean MPJPE over the 7 (mm), and each clip's MPJPE and success;
in total how often each clip passed.
"""
from __future__ import annotations

import argparse
import json
import re
from pathlib import Path

import numpy as np
from tqdm import tqdm

from mhc_core.evaluation.stage1 import CLIPS, clip_check
from mhc_core.executor import MHCExecutor


def snapshot_iterations(folder: Path, every: int, first: int, last: int | None) -> list[tuple[int, Path]]:
    found = sorted((int(m.group(1)), p) for p in folder.glob("policy_*.pt") if (m := re.fullmatch(r"policy_(\d+)\.pt", p.name)))
    return [(k, p) for k, p in found if k >= first and (last is None or k <= last) and (k - first) % every == 0]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("snapshots", type=Path)
    ap.add_argument("--every", type=int, default=25, help="iterations between the snapshots checked")
    ap.add_argument("--first", type=int, default=0)
    ap.add_argument("--last", type=int, default=None)
    args = ap.parse_args()
    picked = snapshot_iterations(args.snapshots, args.every, args.first, args.last)
    if not picked:
        raise SystemExit(f"{args.snapshots}: no policy_NNNNNN.pt snapshots in that range")
    rows = []
    for k, path in tqdm(picked, desc="clip check", unit="snapshot"):
        cases = clip_check(MHCExecutor(str(path), n=1, seed=0))["cases"]
        rows.append({"iteration": k, "successes": int(sum(c["success"] for c in cases)),
                     "mean_mpjpe_mm": round(float(np.mean([c["mpjpe_mm"] for c in cases])), 1),
                     "clips": {c["clip"]: [round(c["mpjpe_mm"]), bool(c["success"])] for c in cases}})
    passed = {name: sum(r["clips"][name][1] for r in rows) for name in CLIPS}
    print(json.dumps({"snapshots": str(args.snapshots), "checked": len(rows), "passed_per_clip": passed, "rows": rows}))


if __name__ == "__main__":
    main()
