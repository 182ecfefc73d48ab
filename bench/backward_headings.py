"""`mhc eval stage1`'s backward_upper over four directions of travel, so one lucky or unlucky start
counts less. One JSON line per checkpoint. Not a test.

    python bench/backward_headings.py checkpoints/mhc_policy.pt runs/NAME/snapshots/policy_000200.pt

Each case faces away from its direction of travel and is told to back up at 0.6 m/s for 5 s
(the first second not counted), standing (0.73 m) and crouched (0.55 m), with the joystick alone
and under the upper body of Standoff_Swing, Atk_SlashRight and Atk_SlashDown (restarted when
they end, as FSM A2 does): 32 humanoids. `upper`: the mean ratio of the distance covered along the
command to the commanded, over the clip cases; `alone`: the same with the joystick alone; `falls`:
the share of cases that fell; then each clip and height's mean.
"""
from __future__ import annotations

import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))

from mhc_core.evaluation.stage1 import _backward_upper  # noqa: E402

WAYS = (0.0, 0.7, 1.9, -1.2)  # rad: directions of travel; each humanoid faces the opposite way


def summary(checkpoint: str) -> dict:
    b = _backward_upper(checkpoint=checkpoint, ways=WAYS)
    out = {"checkpoint": checkpoint, "upper": round(b["mean_ratio"], 3), "alone": round(b["joystick_alone_ratio"], 3),
           "falls": round(b["fall_rate"], 2)}
    for name in dict.fromkeys(r["upper"] for r in b["cases"]):
        for h in dict.fromkeys(r["height_m"] for r in b["cases"]):
            picked = [r["ratio"] for r in b["cases"] if r["upper"] == name and r["height_m"] == h]
            out[f"{name}@{h}"] = round(float(np.mean(picked)), 2)
    return out


if __name__ == "__main__":
    for ck in sys.argv[1:]:
        print(json.dumps(summary(ck)), flush=True)
