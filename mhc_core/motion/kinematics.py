"""Forward kinematics and the exact clip <-> MuJoCo qpos conversion (intrinsic XYZ Euler)."""
from __future__ import annotations

import numpy as np

from mhc_core import kernels
from mhc_core import rotations as R
from mhc_core.skeleton import JOINT_BODIES, BODY_INDEX, N_DOF

_AXIS = {"x": 0, "y": 1, "z": 2}


def forward_kinematics(root_pos, local_rot, offsets, parents):
    """Global body positions (..., 17, 3) and rotations (..., 17, 4) from local rotations."""
    lead = local_rot.shape[:-2]
    rot = np.ascontiguousarray(local_rot, np.float64).reshape(-1, *local_rot.shape[-2:])
    root = np.ascontiguousarray(np.broadcast_to(root_pos, lead + (3,)), np.float64).reshape(-1, 3)
    pos, out = np.empty(rot.shape[:-1] + (3,)), np.empty_like(rot)
    kernels.forward_kinematics_into(root, rot, np.ascontiguousarray(offsets, np.float64),
                                    np.ascontiguousarray(parents, np.int64), pos, out)
    return pos.reshape(lead + pos.shape[-2:]), out.reshape(lead + out.shape[-2:])


def _violation(angles: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    return np.sum(np.maximum(0.0, lo - angles) + np.maximum(0.0, angles - hi), axis=-1)


def local_rot_to_dof(local_rot: np.ndarray, limits: np.ndarray) -> np.ndarray:
    """(T, 17, 4) local rotations -> (T, 31) hinge angles; `limits` (31, 2) radians picks the Euler branch."""
    out = np.zeros(local_rot.shape[:-2] + (N_DOF,))
    start = 0
    for body, axes in JOINT_BODIES:
        q = local_rot[..., BODY_INDEX[body], :]
        sl = slice(start, start + len(axes))
        if len(axes) == 3:
            a, b = R.euler_xyz_from_matrix(R.quat_to_matrix(q))
            lo, hi = limits[sl, 0], limits[sl, 1]
            pick_b = _violation(b, lo, hi) < _violation(a, lo, hi)
            out[..., sl] = np.where(pick_b[..., None], b, a)
        else:
            k = _AXIS[axes]
            out[..., start] = R.wrap_angle(2.0 * np.arctan2(q[..., k], q[..., 3]))
        start += len(axes)
    return out


def dof_to_local_rot(dof: np.ndarray, root_rot: np.ndarray) -> np.ndarray:
    """(T, 31) hinge angles + (T, 4) root rotation -> (T, 17, 4) local rotations."""
    shape = dof.shape[:-1]
    out = np.zeros(shape + (len(BODY_INDEX), 4))
    out[..., 3] = 1.0
    out[..., 0, :] = root_rot
    start = 0
    for body, axes in JOINT_BODIES:
        q = np.zeros(shape + (4,))
        q[..., 3] = 1.0
        for j, ax in enumerate(axes):
            axis = np.zeros(3)
            axis[_AXIS[ax]] = 1.0
            q = R.quat_mul(q, R.axis_angle_to_quat(axis, dof[..., start + j]))
        out[..., BODY_INDEX[body], :] = q
        start += len(axes)
    return out


def dof_velocity(dof: np.ndarray, dt: float) -> np.ndarray:
    """Central differences over time (axis 0) of wrapped angles, immune to +-pi jumps."""
    d = R.wrap_angle(np.diff(dof, axis=0)) / dt
    return np.concatenate([d[:1], 0.5 * (d[1:] + d[:-1]), d[-1:]], axis=0)
