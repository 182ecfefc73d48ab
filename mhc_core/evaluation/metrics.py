"""The paper's metrics (section 6): E_mpjpe and success, plus guards against standing still or shaking.

E_mpjpe: mean root-relative joint position error (mm) over the joints the directive selects.
A frame fails when its largest (global) joint error exceeds 1 m; an episode succeeds with fewer
than 10% failed frames (25% for catch-up).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

FAIL_DISTANCE = 1.0  # m


@dataclass(frozen=True)
class EpisodeMetrics:
    mpjpe_mm: float
    failed_fraction: float
    success: bool
    global_mm: float
    root_vel_error: float  # m/s
    jitter: float  # mean |jerk| of body positions, m/s^3


def mpjpe_per_frame(sim_pos: np.ndarray, ref_pos: np.ndarray, joints: np.ndarray | None = None) -> np.ndarray:
    """(T, J, 3) global positions -> (T,) mean root-relative error in metres over `joints`."""
    sim_rel = sim_pos - sim_pos[:, :1]
    ref_rel = ref_pos - ref_pos[:, :1]
    err = np.linalg.norm(sim_rel - ref_rel, axis=-1)
    if joints is not None:
        err = err[:, joints]
    return err.mean(axis=1)


def failed_frames(sim_pos: np.ndarray, ref_pos: np.ndarray, joints: np.ndarray | None = None) -> np.ndarray:
    err = np.linalg.norm(sim_pos - ref_pos, axis=-1)
    if joints is not None:
        err = err[:, joints]
    return err.max(axis=1) > FAIL_DISTANCE


def jitter(sim_pos: np.ndarray, dt: float) -> float:
    if len(sim_pos) < 4:
        return 0.0
    jerk = np.diff(sim_pos, n=3, axis=0) / dt ** 3
    return float(np.linalg.norm(jerk, axis=-1).mean())


def episode_metrics(sim_pos, ref_pos, dt: float, joints=None, fail_threshold: float = 0.10,
                    sim_root_vel=None, ref_root_vel=None) -> EpisodeMetrics:
    failed = failed_frames(sim_pos, ref_pos, joints)
    g = np.linalg.norm(sim_pos - ref_pos, axis=-1)
    g = g[:, joints] if joints is not None else g
    vel = 0.0
    if sim_root_vel is not None and ref_root_vel is not None:
        vel = float(np.linalg.norm(sim_root_vel - ref_root_vel, axis=-1).mean())
    return EpisodeMetrics(
        mpjpe_mm=float(mpjpe_per_frame(sim_pos, ref_pos, joints).mean() * 1000),
        failed_fraction=float(failed.mean()),
        success=bool(failed.mean() < fail_threshold),
        global_mm=float(g.mean() * 1000),
        root_vel_error=vel,
        jitter=jitter(sim_pos, dt),
    )
