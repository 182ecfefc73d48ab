"""Numbers for one executed directive: how far and how fast the humanoid went, whether it stayed
up, and how closely it tracked what the directive gives (root velocity, heading, body positions)."""
from __future__ import annotations

import numpy as np

from mhc_core import rotations as R
from mhc_core.directives.layout import LAYOUT


def directive_metrics(executor, trajectory, i: int = 0) -> dict:
    env = executor.env
    qpos = np.array(trajectory.qpos)
    n = len(qpos) - 1
    dt = trajectory.dt
    root = qpos[:, :3]
    vel = np.diff(root[:, :2], axis=0) / dt
    yaw = R.heading(R.from_wxyz(qpos[:, 3:7]))
    ref = env.values[i, 1:n + 1]
    mask = env.mask[i]
    sl = LAYOUT.slices
    out = {"seconds": round(n * dt, 3), "distance_m": float(np.linalg.norm(root[-1, :2] - root[0, :2])),
           "mean_speed_m_s": float(np.linalg.norm(vel, axis=1).mean()) if n else 0.0,
           "fallen_fraction": float(np.mean([z < 0.35 for z in root[1:, 2]])) if n else 0.0,
           "final_position": [round(float(v), 3) for v in root[-1]], "final_heading": float(yaw[-1])}
    if mask[sl["root_linvel"]].any() and n:
        out["root_velocity_error_m_s"] = float(np.linalg.norm(vel - ref[:, sl["root_linvel"]][:, :2], axis=1).mean())
    if mask[sl["root_rot"]].any() and n:
        r6 = ref[:, sl["root_rot"]]
        target = np.arctan2(r6[:, 1], r6[:, 0])
        out["heading_error_rad"] = float(np.abs(R.wrap_angle(yaw[1:] - target)).mean())
    if mask[sl["root_z"]].any() and n:
        out["height_error_m"] = float(np.abs(root[1:, 2] - ref[:, sl["root_z"]][:, 0]).mean())
    return out
