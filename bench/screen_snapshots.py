"""Screen a run's snapshots as shipping candidates: the Stage-1 checks that have moved between
curriculum steps (`mhc eval stage1 --only walk_run --only stay_up_20s --only clips --only getup`)
and FSM A1 (the slash-walk, fall and get-up that distillation steps have lost before). One JSON
line per snapshot. Not a test.

    python bench/screen_snapshots.py runs/NAME/snapshots [--every 25] [--first 0] [--last N] [--a1-episodes 20]

Per snapshot: velocity error (m/s), stay-up of 20, clips passed of 7 (which), get-up of 64 (5 s
under the standing joystick), issue 4's walking test (`walk_5s_m`: the root's advance in 5 s at
0.6 m/s from Idle_Ready; the shipped checkpoint's test needs > 2.5 m), and A1's successes of
`--a1-episodes` (seeds 0...; goals 5-10 m).
A candidate worth the full re-runs a shipped checkpoint needs (README: FSM, planning) holds all.
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))

from bench.clip_check_snapshots import snapshot_iterations  # noqa: E402
from mhc_core.evaluation.stage1 import stage1_checks, walk_forward  # noqa: E402
from mhc_core.paths import REPO_ROOT  # noqa: E402

A1 = REPO_ROOT / "tasks" / "a1_slash_walk_fall.fsm.yaml"


def a1_successes(checkpoint: Path, episodes: int) -> int:
    """`mhc fsm run` of A1 on seeds 0... with random goals 5-10 m, as the README's row."""
    with tempfile.TemporaryDirectory() as out:
        subprocess.run([sys.executable, "-m", "mhc_core.cli", "fsm", "run", str(A1), "--random-goal", "5,10",
                        "--episodes", str(episodes), "--seed", "0", "--no-video", "--checkpoint", str(checkpoint),
                        "--out", out], check=True, stdout=subprocess.DEVNULL)
        return json.loads((Path(out) / "summary.json").read_text())["n_success"]


def screen(checkpoint: Path, a1_episodes: int) -> dict:
    r = stage1_checks(str(checkpoint), only=("walk_run", "stay_up_20s", "clips", "getup"))
    clips = r["clips"]["cases"]
    return {"velocity_error_m_s": round(r["walk_run"]["mean_velocity_error_m_s"], 3),
            "stay_up_of_20": round(r["stay_up_20s"]["stay_up_rate"] * 20),
            "clips_of_7": sum(c["success"] for c in clips), "clips_passed": [c["clip"] for c in clips if c["success"]],
            "getup_of_64": round(r["getup"]["got_up_rate"] * r["getup"]["episodes"]),
            "walk_5s_m": round(walk_forward(str(checkpoint))["advance_m"], 2),
            f"a1_of_{a1_episodes}": a1_successes(checkpoint, a1_episodes) if a1_episodes else None}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("snapshots", type=Path, help="a run's snapshots folder, or one checkpoint file")
    ap.add_argument("--every", type=int, default=25, help="iterations between the snapshots screened")
    ap.add_argument("--first", type=int, default=0)
    ap.add_argument("--last", type=int, default=None)
    ap.add_argument("--a1-episodes", type=int, default=20, help="A1 episodes per snapshot (0: skip A1)")
    args = ap.parse_args()
    picked = ([(None, args.snapshots)] if args.snapshots.is_file()
              else snapshot_iterations(args.snapshots, args.every, args.first, args.last))
    if not picked:
        raise SystemExit(f"{args.snapshots}: no policy_NNNNNN.pt snapshots in that range")
    for k, path in picked:
        print(json.dumps({"checkpoint": str(path), "iteration": k, **screen(path, args.a1_episodes)}), flush=True)


if __name__ == "__main__":
    main()
