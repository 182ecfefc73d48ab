"""Observations: proprioception in the heading frame, and the directive window expressed
relative to the simulated character (so the input is translation- and yaw-invariant).

Both are written straight into one float32 observation row per humanoid: gathering the
world-frame vectors into one array and turning them about the vertical in one call (R.turn_xy)
replaces ~60 small numpy calls per step (quaternion products, per-field rotations, concatenations).
"""
from __future__ import annotations

import numpy as np

from mhc_core import rotations as R
from mhc_core.directives.layout import LAYOUT, OBS_INDEX
from mhc_core.sim.physics import BodyState
from mhc_core.skeleton import N_BODIES

N_VECTORS = 2 + 16 + 17 * 2 + 17 + 17  # root 6D, local positions, body 6D, linear and angular velocities
PROPRIO_SIZE = 1 + 3 * N_VECTORS  # 259
OBS_STEP = len(OBS_INDEX)  # numbers per directive step the policy sees

_SL = LAYOUT.slices
# A directive row's world-frame 3-vectors: root position, 6D orientation (2), linear and angular
# velocity; then the 17 global body positions. Between them the frame-free fields (joint angles,
# hinge velocities, q^l); of those the policy sees all but the 6D joint rotations.
_ROOT_VECS = slice(_SL["root_xy"].start, _SL["root_angvel"].stop)
_FRAME_FREE = slice(_SL["dof"].start, _SL["local_pos"].stop)
_GLOBAL = _SL["global_pos"]
_OBS_POS = np.full(LAYOUT.size, -1)
_OBS_POS[OBS_INDEX] = np.arange(len(OBS_INDEX))


def _obs_slice(sl: slice) -> slice:
    """Where a contiguous block of a directive row lands in the policy's OBS_INDEX view of it."""
    pos = _OBS_POS[sl]
    assert (pos >= 0).all() and (np.diff(pos) == 1).all(), sl
    return slice(int(pos[0]), int(pos[-1]) + 1)


_OBS_ROOT_VECS, _OBS_FRAME_FREE, _OBS_GLOBAL = (_obs_slice(x) for x in (_ROOT_VECS, _FRAME_FREE, _GLOBAL))
assert _SL["root_z"].start == 2 and _ROOT_VECS.stop - _ROOT_VECS.start == 15
assert _OBS_ROOT_VECS.stop - _OBS_ROOT_VECS.start + _OBS_FRAME_FREE.stop - _OBS_FRAME_FREE.start \
    + _OBS_GLOBAL.stop - _OBS_GLOBAL.start == OBS_STEP  # the three blocks are the whole view


def proprioception(s: BodyState, out: np.ndarray | None = None) -> np.ndarray:
    """(N, 259) float32: root height, then root 6D orientation, root-relative body positions, body
    6D orientations, body linear and angular velocities, all in the heading frame."""
    n = len(s.qpos)
    out = np.empty((n, PROPRIO_SIZE), np.float32) if out is None else out
    cols = s.body_mat.transpose(0, 1, 3, 2)[:, :, :2]  # (N, 17, 2, 3): each body's first two columns
    v = np.empty((n, N_VECTORS, 3))
    v[:, :2] = cols[:, 0]
    v[:, 2:18] = s.body_pos[:, 1:] - s.body_pos[:, :1]
    v[:, 18:52] = cols.reshape(n, 34, 3)
    v[:, 52:69] = s.body_linvel
    v[:, 69:] = s.body_angvel
    out[:, 0] = s.body_pos[:, 0, 2]
    out[:, 1:] = R.turn_xy(v, s.heading_turn[:, None]).reshape(n, -1)
    return out


def directive_window(rows: np.ndarray, mask: np.ndarray, s: BodyState, out: np.ndarray | None = None) -> np.ndarray:
    """Directive rows (N, K, D) in the character's frame, restricted to OBS_INDEX -> (N, K, OBS_STEP)
    float32: positions relative to its root, world vectors turned by minus its heading; masked
    dimensions are zero. The rows hold zeros where masked (a Directive's values do), so only the
    root-relative positions need the mask."""
    n, k, _ = rows.shape
    out = np.empty((n, k, OBS_STEP), np.float32) if out is None else out
    turn = s.heading_turn[:, None, None]
    root = s.body_pos[:, 0]
    vec = rows[..., _ROOT_VECS].reshape(n, k, 5, 3).astype(np.float64)
    vec[:, :, 0, :2] -= root[:, None, :2]  # the root position's height stays absolute
    vec[:, :, 0, :2] *= mask[:, None, _SL["root_xy"]]
    out[..., _OBS_ROOT_VECS] = R.turn_xy(vec, turn).reshape(n, k, -1)
    out[..., _OBS_FRAME_FREE] = rows[..., _FRAME_FREE]
    g = rows[..., _GLOBAL].astype(np.float64)
    g -= np.tile(root, N_BODIES)[:, None]  # tiled: a broadcast over an axis of 3 is 4x slower
    g *= mask[:, None, _GLOBAL]
    out[..., _OBS_GLOBAL] = R.turn_xy(g.reshape(n, k, N_BODIES, 3), turn).reshape(n, k, -1)
    return out
