"""Actions in [-1, 1] -> PD targets.

`absolute` is ASE's mapping (3-DoF: offset 0, scale min(1.2 max|limit|, pi); 1-DoF: offset the
range midpoint, scale 0.7 range). `residual` (default) adds `residual_scale * a` to the
directive's hinge angles for the DoFs the directive gives, and falls back to ASE's mapping for
the others: measured on a one-clip pilot, residual targets reached 66 mm vs 99 mm in equal time.
"""
from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from mhc_core.directives.layout import LAYOUT
from mhc_core.sim.character import original_joint_limits
from mhc_core.skeleton import JOINT_BODIES


@dataclass(frozen=True)
class ActionConfig:
    mode: str = "residual"  # or "absolute"
    residual_scale: float = 0.5  # radians per unit action

    def __post_init__(self):
        if self.mode not in ("residual", "absolute"):
            raise ValueError(f"actions.mode must be 'residual' or 'absolute', got '{self.mode}'")


class ActionMap:
    def __init__(self, model: mujoco.MjModel, cfg: ActionConfig):
        self.cfg = cfg
        lim = original_joint_limits()
        offset, scale = np.zeros(len(lim)), np.zeros(len(lim))
        k = 0
        for _, axes in JOINT_BODIES:
            for _ in axes:
                lo, hi = lim[k]
                if len(axes) == 3:
                    scale[k] = min(1.2 * max(abs(lo), abs(hi)), np.pi)
                else:
                    offset[k], scale[k] = 0.5 * (lo + hi), 0.7 * (hi - lo)
                k += 1
        self.offset, self.scale = offset.astype(np.float32), scale.astype(np.float32)
        self.dof = LAYOUT.slices["dof"]

    def targets(self, actions: np.ndarray, ref_next: np.ndarray, mask: np.ndarray) -> np.ndarray:
        if self.cfg.mode == "absolute":
            return self.offset + self.scale * actions
        given = mask[:, self.dof]
        base = np.where(given, ref_next[:, self.dof], self.offset)
        scale = np.where(given, self.cfg.residual_scale, self.scale)
        return base + scale * actions
