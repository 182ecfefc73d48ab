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


def runs_of(flags: np.ndarray) -> list[list[int]]:
    """[first, last] index of each run of True in `flags` (which frames failed, say)."""
    edges = np.diff(np.concatenate([[0], np.asarray(flags).astype(np.int8), [0]]))
    return [[a, b - 1] for a, b in zip(np.flatnonzero(edges == 1).tolist(), np.flatnonzero(edges == -1).tolist())]


def failing(err: np.ndarray) -> np.ndarray:
    """(..., J) body distances (m) -> (...,) whether each frame fails (its worst body beyond 1 m)."""
    return err.max(axis=-1) > FAIL_DISTANCE


def failed_frames(sim_pos: np.ndarray, ref_pos: np.ndarray, joints: np.ndarray | None = None) -> np.ndarray:
    err = np.linalg.norm(sim_pos - ref_pos, axis=-1)
    if joints is not None:
        err = err[:, joints]
    return failing(err)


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


# -- which joints a directive selects ---------------------------------------------------------
def selected_bodies(mask: np.ndarray, parents) -> np.ndarray:
    """Indices of the bodies whose position the directive determines, i.e. "the joints the
    directive selects" of E_mpjpe: a body counts when its position is given (local or global
    channel), or when the root orientation and the rotations of all its ancestors are given (its
    root-relative position then follows by forward kinematics: the proprioception mask)."""
    from mhc_core.directives.layout import LAYOUT
    from mhc_core.skeleton import BODY_NAMES, DOF_SLICES, JOINT_BODIES

    mask = np.asarray(mask, bool)
    sl = LAYOUT.slices
    n = len(BODY_NAMES)
    pos = np.zeros(n, bool)
    for f in ("local_pos", "global_pos"):
        pos |= mask[sl[f]].reshape(n, 3).all(axis=1)
    # rotation of each body known? (the pelvis: root orientation; hinge-free bodies: fixed to parent)
    rot_given = np.ones(n, bool)
    rot_given[0] = mask[sl["root_rot"]].all()
    jr = mask[sl["joint_rot"]].reshape(len(JOINT_BODIES), 6).all(axis=1)
    dof = mask[sl["dof"]]
    for k, (body, _) in enumerate(JOINT_BODIES):
        i = BODY_NAMES.index(body)
        rot_given[i] = jr[k] or bool(dof[DOF_SLICES[body]].all())
    chain = np.zeros(n, bool)  # every ancestor's rotation known
    for i in range(n):  # parents come before children
        p = parents[i]
        chain[i] = True if p < 0 else (chain[p] and rot_given[p])
    # the root itself: its root-relative error is zero by definition; count it when anything is known
    chain[0] = chain[0] and rot_given[0]
    return np.flatnonzero(pos | chain)


def summarize(rows: list[EpisodeMetrics]) -> dict:
    """Suite-level numbers: means over episodes (MPJPE also over successful episodes only)."""
    if not rows:
        return {"episodes": 0}
    ok = [r for r in rows if r.success]
    return {
        "episodes": len(rows),
        "mpjpe_mm": float(np.mean([r.mpjpe_mm for r in rows])),
        "success": float(np.mean([r.success for r in rows])),
        "mpjpe_mm_successful": float(np.mean([r.mpjpe_mm for r in ok])) if ok else None,
        "global_mm": float(np.mean([r.global_mm for r in rows])),
        "root_vel_error": float(np.mean([r.root_vel_error for r in rows])),
        "jitter": float(np.mean([r.jitter for r in rows])),
        "failed_fraction": float(np.mean([r.failed_fraction for r in rows])),
    }
