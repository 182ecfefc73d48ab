"""Observations: proprioception in the heading frame, and the directive window expressed
relative to the simulated character (so the input is translation- and yaw-invariant).

Both are written straight into one float32 observation row per humanoid by compiled kernels
(mhc_core.kernels): one pass per humanoid instead of ~60 numpy calls a step.
"""
from __future__ import annotations

import numpy as np

from mhc_core import kernels
from mhc_core.directives.layout import LAYOUT, OBS_INDEX
from mhc_core.sim.physics import BodyState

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
# The kernel's layout of a step: the 15 root numbers, the frame-free block, the global positions.
assert _SL["root_xy"].start == 0 and _SL["root_z"].start == 2 and _ROOT_VECS.stop == 15
assert _OBS_ROOT_VECS == slice(0, 15) and _OBS_FRAME_FREE.start == 15 and _OBS_GLOBAL.start == _OBS_FRAME_FREE.stop
assert _OBS_GLOBAL.stop == OBS_STEP and _GLOBAL.stop == LAYOUT.size  # the three blocks are the whole view


def directive_root_heights(obs: np.ndarray) -> np.ndarray:
    """(N, W) view into observation rows (N, obs_size): the root height of each directive window
    step (absolute, unlike the other positions; 0 where masked). Writing to it edits `obs`."""
    steps = (obs.shape[1] - PROPRIO_SIZE - OBS_STEP) // OBS_STEP  # the last OBS_STEP numbers are the mask's view
    start = PROPRIO_SIZE + _OBS_ROOT_VECS.start + 2
    return obs[:, start:PROPRIO_SIZE + steps * OBS_STEP:OBS_STEP]


def proprioception(s: BodyState, out: np.ndarray | None = None) -> np.ndarray:
    """(N, 259) float32: root height, then root 6D orientation, root-relative body positions, body
    6D orientations, body linear and angular velocities, all in the heading frame."""
    n = len(s.qpos)
    out = np.empty((n, PROPRIO_SIZE), np.float32) if out is None else out
    kernels.proprioception_into(out, s.body_pos, s.body_mat, s.body_linvel, s.body_angvel, *s.heading_cos_sin)
    return out


def directive_window(values: np.ndarray, ids: np.ndarray, t: np.ndarray, window: np.ndarray, mask: np.ndarray,
                     s: BodyState, obs: np.ndarray, col: int) -> np.ndarray:
    """Humanoid ids[r]'s directive rows values[ids[r], t[ids[r]] + window] in the character's
    frame (s's row r), restricted to OBS_INDEX, written into observation rows obs (n, W) float32
    from column col, OBS_STEP numbers per step: positions relative to its root, world vectors
    turned by minus its heading; masked dimensions are zero. The rows hold zeros where masked (a
    Directive's values do), so only the root-relative positions need the mask. values (N, T, D),
    t (N,), mask (N, D): all humanoids'."""
    assert obs.flags.c_contiguous and obs.dtype == np.float32 and obs.shape[1] >= col + len(window) * OBS_STEP
    kernels.directive_window_into(obs, col, OBS_STEP, values, ids, t, window, mask,
                                  np.ascontiguousarray(s.body_pos[:, 0]), *s.heading_cos_sin, _FRAME_FREE.start,
                                  _FRAME_FREE.stop, _GLOBAL.start)
    return obs


def narrowed(obs: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """Observation rows (N, obs_size) as directives masked down to `mask` (N, D; each row's within
    the mask its directive has) would give them: a copy with the window's numbers of the dropped
    dimensions zero and the mask view `mask`'s. A window number depends only on its own dimension
    and the simulated state (positions are relative to the simulated root), so nothing else changes.
    How a teacher sees the student's directive through another mask (distill.down_view)."""
    steps = (obs.shape[1] - PROPRIO_SIZE - OBS_STEP) // OBS_STEP
    keep = np.asarray(mask, bool)[:, OBS_INDEX]
    out = obs.copy()
    out[:, PROPRIO_SIZE:PROPRIO_SIZE + steps * OBS_STEP] *= np.tile(keep, steps)
    out[:, PROPRIO_SIZE + steps * OBS_STEP:] = keep
    return out
