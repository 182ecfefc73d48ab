"""The paper's four channels, per frame, computed from a root trajectory and local rotations.

q^r      root position, orientation, linear and angular velocity (world frame)
q^theta  6D local rotation of the 13 jointed bodies, plus hinge velocities
q^l      body positions relative to the root, in the root's heading frame
q^g      global body positions
and the MuJoCo qpos/qvel of every frame.
"""
from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from mhc_core import rotations as R
from mhc_core.motion.kinematics import dof_velocity, forward_kinematics, local_rot_to_dof
from mhc_core.skeleton import JOINT_BODY_IDS


@dataclass
class MotionFeatures:
    fps: float
    root_pos: np.ndarray  # (T, 3)
    root_rot: np.ndarray  # (T, 4) xyzw
    root_linvel: np.ndarray  # (T, 3) world
    root_angvel: np.ndarray  # (T, 3) world
    local_rot: np.ndarray  # (T, 17, 4)
    joint_rot6d: np.ndarray  # (T, 13, 6)
    dof: np.ndarray  # (T, 31) hinge angles
    dof_vel: np.ndarray  # (T, 31)
    body_pos: np.ndarray  # (T, 17, 3) q^g
    body_rot: np.ndarray  # (T, 17, 4)
    body_vel: np.ndarray  # (T, 17, 3)
    local_pos: np.ndarray  # (T, 17, 3) q^l

    @property
    def n_frames(self) -> int:
        return len(self.root_pos)

    @property
    def qpos(self) -> np.ndarray:
        return np.concatenate([self.root_pos, R.to_wxyz(self.root_rot), self.dof], axis=-1)

    @property
    def qvel(self) -> np.ndarray:
        # MuJoCo's free joint takes angular velocity in the body frame.
        ang_local = R.quat_rotate(R.quat_conj(self.root_rot), self.root_angvel)
        return np.concatenate([self.root_linvel, ang_local, self.dof_vel], axis=-1)

    def slice(self, sl) -> "MotionFeatures":
        return MotionFeatures(self.fps, **{f.name: getattr(self, f.name)[sl] for f in fields(self) if f.name != "fps"})


def heading_inverse(root_rot: np.ndarray) -> np.ndarray:
    """The yaw rotation taking the heading frame to the world frame, inverted."""
    return R.yaw_quat(-R.heading(root_rot))


def to_heading_frame(root_pos: np.ndarray, root_rot: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Points (..., n, 3) relative to the root, rotated by minus the root's yaw."""
    inv = heading_inverse(root_rot)[..., None, :]
    return R.quat_rotate(np.broadcast_to(inv, points.shape[:-1] + (4,)), points - root_pos[..., None, :])


def compute_features(root_pos, local_rot, offsets, parents, fps, limits, dof=None) -> MotionFeatures:
    """dof: the hinge angles of local_rot when already known (else computed, within `limits`)."""
    dt = 1.0 / fps
    body_pos, body_rot = forward_kinematics(root_pos, local_rot, offsets, parents)
    root_rot = local_rot[:, 0]
    dof = local_rot_to_dof(local_rot, limits) if dof is None else dof
    return MotionFeatures(
        fps=fps,
        root_pos=root_pos,
        root_rot=root_rot,
        root_linvel=np.gradient(root_pos, dt, axis=0),
        root_angvel=R.angular_velocity(root_rot, dt),
        local_rot=local_rot,
        joint_rot6d=R.quat_to_6d(local_rot[:, JOINT_BODY_IDS]),
        dof=dof,
        dof_vel=dof_velocity(dof, dt),
        body_pos=body_pos,
        body_rot=body_rot,
        body_vel=np.gradient(body_pos, dt, axis=0),
        local_pos=to_heading_frame(root_pos, root_rot, body_pos),
    )
