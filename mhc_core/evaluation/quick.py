"""A quick imitation check used during training: clips from their first frame, full directive, each
scored over its own length up to `steps` (a short clip no longer cuts the long ones to its length)."""
from __future__ import annotations

import dataclasses

import numpy as np

from mhc_core.directives.directive import from_features
from mhc_core.directives.layout import LAYOUT
from mhc_core.evaluation.metrics import episode_metrics
from mhc_core.evaluation.rollout import run_directives
from mhc_core.sim.env import EnvConfig, MHCEnv


class QuickEval:
    def __init__(self, env_cfg: EnvConfig, n_clips: int = 16, steps: int = 150):
        cfg = env_cfg.driven(n_envs=1, seed=0)
        probe = MHCEnv(cfg)
        lib = probe.lib
        probe.close()
        pick = np.linspace(0, len(lib.names) - 1, min(n_clips, len(lib.names))).round().astype(int)
        self.directives = [from_features(lib.features[i], label=lib.names[i], first_frame=0) for i in pick]
        self.steps = min(steps, max(d.length for d in self.directives) - 1)
        # past its last row a directive holds that row; a clip is scored only over its own rows
        self.clip_steps = [min(self.steps, d.length - 1) for d in self.directives]
        self.env = MHCEnv(dataclasses.replace(cfg, n_envs=len(self.directives)), library=lib)

    def __call__(self, model) -> dict:
        rec = run_directives(self.env, model, self.directives, self.steps)
        rows = []
        for i, (d, n) in enumerate(zip(self.directives, self.clip_steps)):
            ref = d.values[: n + 1, LAYOUT.slices["global_pos"]].reshape(-1, 17, 3)
            rows.append(episode_metrics(rec.body_pos[: n + 1, i], ref, 1 / 30))
        return {"success": float(np.mean([r.success for r in rows])), "mpjpe_mm": float(np.mean([r.mpjpe_mm for r in rows]))}
