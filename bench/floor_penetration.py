"""How far each clip's converted poses reach into the floor (mhc_core/sim/floor.py): per clip, the
deepest penetration (cm), its frame, and the frames deeper than a threshold. One JSON
line per clip, then a summary line. Not a test.

    python bench/floor_penetration.py [CLIP ...] [--threshold 0.02]

A start placed at such a frame is thrown up by the contact solver unless lifted (env.start_clearance;
the executor's clip-frame poses always are).
"""
from __future__ import annotations

import argparse
import json
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))

from mhc_core.motion.clip import short_name  # noqa: E402
from mhc_core.motion.library import load_library  # noqa: E402
from mhc_core.sim.character import PhysicsConfig, build_model  # noqa: E402
from mhc_core.sim.floor import FloorClearance  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("clips", nargs="*", help="default: all 87")
    ap.add_argument("--threshold", type=float, default=0.02, help="m: frames deeper than this are counted")
    args = ap.parse_args()
    lib = load_library()
    floor = FloorClearance(build_model(PhysicsConfig()))
    names = [lib.names[lib.index(c)] for c in args.clips] if args.clips else lib.names
    deep = []
    for name in names:
        depths = [floor.penetration(q) for q in lib.features[lib.index(name)].qpos]
        worst = max(range(len(depths)), key=depths.__getitem__)
        over = sum(d > args.threshold for d in depths)
        print(json.dumps({"clip": short_name(name), "frames": len(depths), "max_cm": round(100 * depths[worst], 1),
                          "at_frame": worst, "frames_over_threshold": over}))
        if over:
            deep.append(short_name(name))
    print(json.dumps({"summary": True, "clips": len(names), "threshold_m": args.threshold,
                      "clips_with_frames_over": len(deep), "which": deep}))


if __name__ == "__main__":
    main()
