"""Observations: proprioception in the heading frame, and the directive window expressed
relative to the simulated character (so the input is translation- and yaw-invariant)."""
from __future__ import annotations

import numpy as np

from mhc_core import rotations as R
from mhc_core.directives.layout import LAYOUT
from mhc_core.sim.physics import BodyState

PROPRIO_SIZE = 1 + 6 + 16 * 3 + 17 * 6 + 17 * 3 + 17 * 3  # 259


def heading_inv(root_rot: np.ndarray) -> np.ndarray:
    return R.yaw_quat(-R.heading(root_rot))


def _rotate(q: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Rotate v (N, ..., 3) by per-humanoid q (N, 4)."""
    qq = np.broadcast_to(q.reshape(q.shape[:1] + (1,) * (v.ndim - 2) + (4,)), v.shape[:-1] + (4,))
    return R.quat_rotate(qq, v)


def proprioception(s: BodyState) -> np.ndarray:
    n = len(s.qpos)
    root_pos, root_rot = s.body_pos[:, 0], s.body_rot[:, 0]
    inv = heading_inv(root_rot)
    local_pos = _rotate(inv, s.body_pos[:, 1:] - root_pos[:, None])
    rot = R.quat_mul(np.broadcast_to(inv[:, None], s.body_rot.shape), s.body_rot)
    parts = [
        root_pos[:, 2:3],
        R.quat_to_6d(rot[:, 0]),
        local_pos.reshape(n, -1),
        R.quat_to_6d(rot).reshape(n, -1),
        _rotate(inv, s.body_linvel).reshape(n, -1),
        _rotate(inv, s.body_angvel).reshape(n, -1),
    ]
    return np.concatenate(parts, axis=1).astype(np.float32)


def directive_relative(values: np.ndarray, mask: np.ndarray, root_pos: np.ndarray, root_rot: np.ndarray) -> np.ndarray:
    """Directive rows (N, K, D) in the character's frame: positions relative to its root, world
    vectors rotated by minus its heading; masked dimensions stay zero."""
    sl = LAYOUT.slices
    n, k, _ = values.shape
    yaw = -R.heading(root_rot)
    c, s = np.cos(yaw), np.sin(yaw)

    def rot_xy(v):  # (N, ..., 2) rotated by each humanoid's own yaw
        x, y = v[..., 0], v[..., 1]
        shape = (n,) + (1,) * (x.ndim - 1)
        cc, ss = c.reshape(shape), s.reshape(shape)
        return np.stack([cc * x - ss * y, ss * x + cc * y], axis=-1)

    out = values.copy()
    out[..., sl["root_xy"]] = rot_xy(values[..., sl["root_xy"]] - root_pos[:, None, :2])
    for name in ("root_linvel", "root_angvel"):
        v = values[..., sl[name]]
        out[..., sl[name]] = np.concatenate([rot_xy(v[..., :2]), v[..., 2:]], -1)
    r6 = values[..., sl["root_rot"]].reshape(n, k, 2, 3)
    out[..., sl["root_rot"]] = np.concatenate([rot_xy(r6[..., :2]), r6[..., 2:]], -1).reshape(n, k, 6)
    g = values[..., sl["global_pos"]].reshape(n, k, 17, 3) - root_pos[:, None, None, :]
    out[..., sl["global_pos"]] = np.concatenate([rot_xy(g[..., :2]), g[..., 2:]], -1).reshape(n, k, -1)
    return (out * mask[:, None, :]).astype(np.float32)
