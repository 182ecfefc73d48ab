"""How well plain PD follows a clip with its root held on the clip: a floor under any controller's
tracking error for these gains and action mapping. One JSON line. Not a test.

    python bench/held_root.py [--velocity-target [--velocity-cap RAD_PER_S]] [Atk_SlashRight Atk_SlashLeft ...]

Each step the root's pose and velocity are set to the clip's frame, the action is zero (PD targets
at the clip's next angles under the residual mapping, `--velocity-target`: damping toward the
clip's joint velocities), and after the step every body is compared with the clip's: per clip, the
frames the clip check's failed-frame rule fails (a body more than 1 m off), the mean body error and
the sword tip's (mm).
"""
from __future__ import annotations

import argparse
import json

import numpy as np

from mhc_core.directives.builders import clip
from mhc_core.directives.layout import LAYOUT
from mhc_core.evaluation.metrics import failed_frames
from mhc_core.sim.actions import ActionConfig
from mhc_core.sim.env import EnvConfig, MHCEnv
from mhc_core.skeleton import BODY_INDEX

CLIPS = ("Atk_SlashRight", "Atk_SlashDown", "Atk_SlashLeft", "Taunt_Roar", "Taunt_PoundChest", "Fall_Backward",
         "Fall_Left")


def held_root_errors(name: str, velocity_target: bool = False, velocity_cap: float | None = None) -> dict:
    env = MHCEnv(EnvConfig(n_envs=1, bank_size=1, nthread=1, auto_reset=False, terminate_on_fall=False,
                           terminate_on_drift=False, fallen_init_prob=0.0,
                           actions=ActionConfig(velocity_target=velocity_target, velocity_cap=velocity_cap)))
    try:
        d = clip(name)
        env.set_directive(0, d)
        env.place(np.array([0]), d.qpos[:1], d.qvel[:1])
        body, ref = [], []
        for t in range(len(d.qpos) - 1):
            q, v = env.state.qpos.copy(), env.state.qvel.copy()
            q[0, :7], v[0, :6] = d.qpos[t, :7], d.qvel[t, :6]
            env.physics.set_state(np.array([0]), q, v)
            env.step(np.zeros((1, env.model.nu), np.float32))
            body.append(env.state.body_pos[0].copy())
            ref.append(env.reference(0)[0, LAYOUT.slices["global_pos"]].reshape(-1, 3))
    finally:
        env.close()
    body, ref = np.array(body), np.array(ref)
    err = np.linalg.norm(body - ref, axis=-1)
    return {"clip": name, "frames": len(err), "failed_frames": int(failed_frames(body, ref).sum()),
            "mean_body_mm": round(1000 * float(err.mean())),
            "sword_mm": round(1000 * float(err[:, BODY_INDEX["sword"]].mean()))}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("clips", nargs="*", default=list(CLIPS))
    ap.add_argument("--velocity-target", action="store_true")
    ap.add_argument("--velocity-cap", type=float, default=None, help="rad/s (actions.velocity_cap)")
    args = ap.parse_args()
    print(json.dumps({"velocity_target": args.velocity_target, "velocity_cap": args.velocity_cap,
                      "clips": [held_root_errors(c, args.velocity_target, args.velocity_cap) for c in args.clips]}))


if __name__ == "__main__":
    main()
