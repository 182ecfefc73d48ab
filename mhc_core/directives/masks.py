"""Channel-level mask presets (the paper's Figure 4 and the public code's list) and joint-level masking."""
from __future__ import annotations

import functools

import numpy as np

from mhc_core.directives.layout import LAYOUT
from mhc_core.skeleton import BODY_GROUPS, BODY_NAMES, KEY_BODIES, UPPER_BODY

_ROOT_NO_XY = ("root_z", "root_rot", "root_linvel", "root_angvel")


def _preset_masks() -> dict[str, np.ndarray]:
    L = LAYOUT
    # The sword arm's frame-free channels alone: combine(clip(mask=sword_arm), joystick) swings the
    # sword and leaves the torso, head and shield arm to the controller's balance (FSM A2).
    sword_arm = L.body_mask(BODY_GROUPS["upper_right"], ("local_pos", "joint_rot", "dof", "dof_vel"))
    return {
        "full": L.channel_mask("root", "theta", "local", "global"),
        "proprio": L.channel_mask("root", "theta"),
        "proprio_fk": L.channel_mask("root", "local"),
        "keypoints": L.channel_mask("global"),
        "sparse_keypoints": L.body_mask(("head", "right_hand", "left_hand", "right_foot", "left_foot"), ("global_pos",)),
        "vr": L.body_mask(BODY_GROUPS["head_hands"], ("global_pos",)),
        "root": L.field_mask(*_ROOT_NO_XY),  # the joystick case: no absolute position
        "root_local_key": L.channel_mask("root") | L.body_mask(KEY_BODIES, ("local_pos",)),
        "root_upper": L.channel_mask("root") | L.body_mask(UPPER_BODY),
        # What builders.combine(clip, joystick) gives: the joystick's root channels and the clip's
        # frame-free upper-body channels (an FSM's walk-while-slashing).
        "joystick_upper": L.field_mask(*_ROOT_NO_XY) | L.body_mask(
            tuple(b for b in UPPER_BODY if b != "pelvis"), ("local_pos", "joint_rot", "dof", "dof_vel")),
        "sword_arm": sword_arm,
        # What combine(clip(mask=sword_arm), joystick) gives.
        "joystick_sword_arm": L.field_mask(*_ROOT_NO_XY) | sword_arm,
    }


PRESETS = _preset_masks()
# What training samples from (the public implementation's list, section 4.1).
TRAINING_PRESETS = ("full", "root", "proprio", "keypoints", "sparse_keypoints", "proprio_fk", "root_local_key", "root_upper")


def preset(name: str) -> np.ndarray:
    if name not in PRESETS:
        raise KeyError(f"unknown mask preset '{name}'; presets: {sorted(PRESETS)}")
    return PRESETS[name].copy()


def bodies_mask(bodies, fields=("local_pos", "global_pos", "joint_rot", "dof", "dof_vel")) -> np.ndarray:
    return LAYOUT.body_mask(tuple(bodies), fields)


def drop_joints(mask: np.ndarray, fraction: float, rng: np.random.Generator,
                fields=("local_pos", "global_pos")) -> np.ndarray:
    """Joint-level masking: hide a random `fraction` of the bodies from the position channels."""
    if not 0.0 <= fraction <= 1.0:
        raise ValueError(f"joint drop fraction must be in [0, 1], got {fraction}")
    n = int(round(fraction * len(BODY_NAMES)))
    dropped = rng.choice(len(BODY_NAMES), size=n, replace=False)
    return mask & ~_per_body_masks(tuple(fields))[dropped].any(axis=0)


@functools.cache
def _per_body_masks(fields: tuple[str, ...]) -> np.ndarray:
    """(bodies, D): each body's dimensions in `fields` (a reset's joint masking looked them up anew)."""
    masks = np.stack([LAYOUT.body_mask((name,), fields) for name in BODY_NAMES])
    masks.flags.writeable = False
    return masks
