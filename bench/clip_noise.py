"""How narrow a clip-tracking solution is: the Stage-1 clip check's rollout (`mhc eval stage1 --only
clips`: a fully specified clip from its first pose, success by the paper's failed-frame rule) with
Gaussian noise added to the policy's action means. One JSON line per checkpoint. Not a test.

    python bench/clip_noise.py checkpoints/clip_teacher_taunts.pt [--clips Taunt_Roar,Taunt_PoundChest] [--sigmas 0,0.02,0.05] [--reps 4]

Per clip and sigma: the rollouts (one at sigma 0, which is deterministic; `reps` seeded ones above)
that succeed. A student's actions differ from its teacher's labels by a few hundredths (session 24);
a clip the teacher passes only without noise is one a student is unlikely to pass.
"""
from __future__ import annotations

import argparse
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))

from mhc_core.directives.builders import clip  # noqa: E402
from mhc_core.evaluation.metrics import episode_metrics  # noqa: E402
from mhc_core.evaluation.rollout import policy_actions  # noqa: E402
from mhc_core.evaluation.stage1 import CLIPS, clip_reference  # noqa: E402
from mhc_core.executor import MHCExecutor  # noqa: E402


def noisy_track(ex: MHCExecutor, name: str, sigma: float, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """Humanoid 0 follows clip `name` from its first pose, its action means perturbed by N(0, sigma):
    (simulated, clip) global body positions, aligned as stage1.track_clip aligns them (the state
    after k steps against directive row k, row 0 left out)."""
    ex.reset_batch(poses=[f"{name}@0"] * ex.n)
    d = clip(name)
    ex.execute_batch([d] * ex.n, ex.control_dt)  # anchors the directive in the world; one step
    env = ex.env
    obs, body = env.observe(), [env.state.body_pos[0].copy()]
    for _ in range(int(env.length[0]) - 2):
        actions = policy_actions(ex.model, obs)
        actions = actions + sigma * rng.standard_normal(actions.shape).astype(np.float32)
        out = env.step(actions)
        obs = out.obs
        body.append(env.state.body_pos[0].copy())
        if out.terminated[0] or out.truncated[0]:
            break
    ref = clip_reference(ex)
    n = min(len(body), len(ref) - 1)
    return np.array(body[:n]), ref[1:n + 1]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("checkpoints", nargs="+")
    ap.add_argument("--clips", default=",".join(CLIPS[:5]), help="comma-separated clip names")
    ap.add_argument("--sigmas", default="0,0.02,0.05")
    ap.add_argument("--reps", type=int, default=4, help="seeded rollouts per clip at each sigma above 0")
    args = ap.parse_args()
    sigmas = [float(s) for s in args.sigmas.split(",")]
    for path in args.checkpoints:
        ex = MHCExecutor(path, n=1, seed=0)
        rows = {}
        for name in args.clips.split(","):
            rows[name] = {}
            for sigma in sigmas:
                reps = 1 if sigma == 0 else args.reps
                ok = sum(episode_metrics(*noisy_track(ex, name, sigma, np.random.default_rng(k)), ex.control_dt).success
                         for k in range(reps))
                rows[name][str(sigma)] = f"{ok}/{reps}"
        ex.close()
        print(json.dumps({"checkpoint": path, "passed": rows}), flush=True)


if __name__ == "__main__":
    main()
