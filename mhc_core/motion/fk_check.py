"""The conversion check: MuJoCo forward kinematics of the converted qpos vs the clip's own FK."""
from __future__ import annotations

import mujoco
import numpy as np
from tqdm import tqdm

from mhc_core import paths
from mhc_core.motion.clip import load_clip
from mhc_core.motion.features import compute_features
from mhc_core.sim.character import PhysicsConfig, build_model, original_joint_limits


def fk_errors(model: mujoco.MjModel, qpos: np.ndarray, body_pos: np.ndarray) -> np.ndarray:
    """Per-frame largest body position error (m)."""
    data = mujoco.MjData(model)
    out = np.zeros(len(qpos))
    for i, q in enumerate(qpos):
        data.qpos[:] = q
        mujoco.mj_kinematics(model, data)
        out[i] = np.abs(data.xpos[1:] - body_pos[i]).max()
    return out


def fk_check_all(progress: bool = True) -> list[dict]:
    model = build_model(PhysicsConfig())
    limits = original_joint_limits()
    rows = []
    for f in tqdm(paths.clip_files(), desc="fk-check", disable=not progress, leave=False):
        c = load_clip(f)  # the raw frames, before the library's resampling
        feats = compute_features(c.root_pos, c.local_rot, c.offsets, c.parents, c.fps, limits)
        err = fk_errors(model, feats.qpos, feats.body_pos)
        rows.append({"clip": c.name, "frames": c.n_frames, "max_error_mm": float(err.max() * 1000)})
    return rows
