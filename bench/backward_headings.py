"""`mhc eval stage1`'s backward_upper over four start headings, so one lucky or unlucky start
counts less. One JSON line per checkpoint. Not a test.

    python bench/backward_headings.py checkpoints/mhc_policy.pt runs/NAME/snapshots/policy_000200.pt

Each case faces away from its direction of travel and is told to back up at 0.6 m/s for 5 s
(the first second not counted), standing (0.73 m) and crouched (0.55 m), with the joystick alone
and under the upper body of Standoff_Swing, Atk_SlashRight and Atk_SlashDown (restarted when
they end, as FSM A2 does), from 4 start headings: 32 humanoids. `upper`: the mean ratio of the
distance covered along the command to the commanded, over the clip cases; `alone`: the same with
the joystick alone; `falls`: the share of cases that fell; then each clip and height's mean.
"""
from __future__ import annotations

import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))

from mhc_core.directives.builders import STAND_HEIGHT, clip, combine, joystick  # noqa: E402
from mhc_core.executor import MHCExecutor  # noqa: E402

CLIPS = (None, "Standoff_Swing", "Atk_SlashRight", "Atk_SlashDown")
HEADINGS = (0.0, 0.7, 1.9, -1.2)  # rad, the direction of travel; the humanoid faces the other way


def backing_up(checkpoint: str, speed: float = 0.6, seconds: float = 5.0, settle: float = 1.0, chunk: float = 0.5) -> dict:
    cases = [(c, h, r) for c in CLIPS for h in (STAND_HEIGHT, 0.55) for r in HEADINGS]
    ex = MHCExecutor(checkpoint, n=len(cases), seed=0)
    ex.reset_batch(poses=["Idle_Ready"] * ex.n, headings=[np.pi + r for _, _, r in cases])

    def directive(name, height, way):
        lower = joystick(speed, np.pi + way, direction=way, height=height, seconds=seconds + 1)
        return lower if name is None else combine(clip(name), lower)

    ds = [directive(*c) for c in cases]
    fell, start = np.zeros(ex.n, bool), None
    for k in range(int(round(seconds / chunk))):
        if k == int(round(settle / chunk)):
            start = ex.env.state.body_pos[:, 0, :2].copy()
        out = ex.execute_batch(ds, chunk)
        fell |= np.array([o.state.fallen for o in out])
        ds = [directive(*c) if "clip_finished" in o.events else d for c, d, o in zip(cases, ds, out)]
    moved = ex.env.state.body_pos[:, 0, :2] - start
    ways = np.array([[np.cos(r), np.sin(r)] for _, _, r in cases])
    ratio = (moved * ways).sum(1) / (speed * (seconds - settle))
    upper = [i for i, c in enumerate(cases) if c[0] is not None]
    alone = [i for i, c in enumerate(cases) if c[0] is None]
    out = {"checkpoint": checkpoint, "upper": round(float(ratio[upper].mean()), 3),
           "alone": round(float(ratio[alone].mean()), 3), "falls": round(float(fell.mean()), 2)}
    for name in CLIPS:
        for h in (STAND_HEIGHT, 0.55):
            picked = [i for i, c in enumerate(cases) if c[0] == name and c[1] == h]
            out[f"{name or 'joystick'}@{h}"] = round(float(ratio[picked].mean()), 2)
    return out


if __name__ == "__main__":
    for ck in sys.argv[1:]:
        print(json.dumps(backing_up(ck)), flush=True)
