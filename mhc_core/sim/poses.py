"""Which poses count as down, and as up again after a fall: the rules the env's termination, its
get-up bookkeeping, the evaluation and the action mapping's rising rows share."""
from __future__ import annotations

import numpy as np

from mhc_core.directives.layout import LAYOUT
from mhc_core.skeleton import BODY_INDEX, BODY_NAMES, N_BODIES

# Bodies allowed on the ground: feet, and the props' frames (the sword's is at its tip).
GROUND_OK = ("right_foot", "left_foot", "sword", "shield")
PELVIS_FALLEN = 0.35  # m: lying or sitting; the data's deepest crouch keeps the pelvis near 0.5
FALL_HEIGHT = {name: (0.3 if name == "head" else 0.15) for name in BODY_NAMES if name not in GROUND_OK}
# m: the head at least this far above the pelvis, or the humanoid is down. Without it, a body
# folded over on all fours (pelvis at standing height, head 0.2 m below it, propped on the sword
# and shield, which may touch the ground) passed for standing: all 8 of the shipped checkpoint's
# get-up trials in `mhc eval stage1` end that way. Every frame of the 82 clips that do not fall
# keeps the head 0.22 m or more above the pelvis.
HEAD_OVER_PELVIS = 0.1
GOT_UP_PELVIS = 0.7  # m: up again after a fallen start, the pelvis above this in a pose not down
_FALL_IDS = np.array([BODY_INDEX[b] for b in FALL_HEIGHT])
_FALL_H = np.array(list(FALL_HEIGHT.values()))
_HEAD = BODY_INDEX["head"]
_GLOBAL_Z = LAYOUT.slices["global_pos"].start + 2 + 3 * np.arange(N_BODIES)  # each body's world z


def up_again(body_pos: np.ndarray, fallen: np.ndarray) -> np.ndarray:
    """Whether each pose (..., 17, 3), down or not by `fallen` (fallen_poses'), counts as up after
    a fall: not down, the pelvis above GOT_UP_PELVIS."""
    return ~fallen & (body_pos[..., 0, 2] > GOT_UP_PELVIS)


def fallen_poses(body_pos: np.ndarray) -> np.ndarray:
    """Whether each pose (..., 17, 3 world body positions) is down: a body other than the feet
    and props near the ground, the pelvis low, or the head not above the pelvis."""
    return _fallen_heights(body_pos[..., 2])


def directive_pose_down(ref: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """(N,) whether each directive row (N, D) is down by fallen_poses, read from the body heights
    of its global positions that its mask (N, D) gives. A clip's slash down puts a hand within
    0.15 m of the ground at a pelvis of 0.55 m: a pose down the humanoid should follow, not rise
    from."""
    return _fallen_heights(ref[:, _GLOBAL_Z], np.asarray(mask[:, _GLOBAL_Z], bool))


def _fallen_heights(z: np.ndarray, given: np.ndarray | None = None) -> np.ndarray:
    """fallen_poses' rules on body heights z (..., 17); with `given` (..., 17 bool) a rule needing a
    body not given does not fire. (None: every body given, without the masking: the env's hot path.)"""
    low_body = z[..., _FALL_IDS] < _FALL_H
    pelvis_low = z[..., 0] < PELVIS_FALLEN
    head_low = z[..., _HEAD] < z[..., 0] + HEAD_OVER_PELVIS
    if given is not None:
        low_body &= given[..., _FALL_IDS]
        pelvis_low &= given[..., 0]
        head_low &= given[..., 0] & given[..., _HEAD]
    return low_body.any(axis=-1) | pelvis_low | head_low
