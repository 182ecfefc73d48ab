"""The Stage-1 stay-up check (`mhc eval stage1 --only stay_up_20s`: 20-s episodes from Idle_Ready, a
new random joystick command every 2 s) over several seeds, with each fall's commands. One JSON line.
Not a test.

    python bench/stay_up.py [--checkpoint CK] [--seeds 0,1,2] [--episodes 20] [--turn-rate R|off]

Per seed the rate and the falls (episode, command number, the command before and the one it fell
under: speed m/s, heading rad); in total the episodes, the falls and how far the heading had turned
at each fall after the first command.
"""
from __future__ import annotations

import argparse
import json

import numpy as np

from mhc_core.directives.turning import DEFAULT_TURN_RATE
from mhc_core.evaluation.stage1 import stay_up_check
from mhc_core.executor import MHCExecutor
from mhc_core.rotations import wrap_angle


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--checkpoint", default=None, help="default: the shipped checkpoint")
    ap.add_argument("--seeds", default="0,1,2")
    ap.add_argument("--episodes", type=int, default=20)
    ap.add_argument("--turn-rate", default=str(DEFAULT_TURN_RATE),
                    help="rad/s the executor turns a joystick's heading at (directives/turning.py); off: at once")
    args = ap.parse_args()
    rate = None if args.turn_rate == "off" else float(args.turn_rate)
    runs = {}
    for seed in (int(s) for s in args.seeds.split(",")):
        runs[seed] = stay_up_check(MHCExecutor(args.checkpoint, n=args.episodes, seed=seed, turn_rate=rate), seed)
    falls = [f for r in runs.values() for f in r["falls"]]
    # the heading change a fall came under (none for a fall under the first command, from standing)
    turns = sorted(round(abs(float(wrap_angle(f["at"][1] - f["before"][1]))), 2) for f in falls if f["before"])
    total = args.episodes * len(runs)
    print(json.dumps({"checkpoint": args.checkpoint, "turn_rate": rate, "episodes": total, "stayed_up": total - len(falls),
                      "stay_up_rate": round(1 - len(falls) / total, 3), "fall_turns_rad": turns,
                      "seeds": {s: {"stay_up_rate": r["stay_up_rate"], "falls": r["falls"]} for s, r in runs.items()}}))


if __name__ == "__main__":
    main()
