"""The sword-and-shield character's skeleton: 17 bodies, 31 hinge DoFs, body-part groups.

Body order is the clips' node order and the MJCF body order (checked in tests).
"""
from __future__ import annotations

import numpy as np

BODY_NAMES = (
    "pelvis", "torso", "head",
    "right_upper_arm", "right_lower_arm", "right_hand", "sword",
    "left_upper_arm", "left_lower_arm", "shield", "left_hand",
    "right_thigh", "right_shin", "right_foot",
    "left_thigh", "left_shin", "left_foot",
)
N_BODIES = len(BODY_NAMES)
BODY_INDEX = {n: i for i, n in enumerate(BODY_NAMES)}

# Bodies with hinges, in DoF order, and their hinge axes (3-DoF bodies rotate x, y, z in turn).
JOINT_BODIES = (
    ("torso", "xyz"), ("head", "xyz"),
    ("right_upper_arm", "xyz"), ("right_lower_arm", "y"), ("right_hand", "xyz"),
    ("left_upper_arm", "xyz"), ("left_lower_arm", "y"),
    ("right_thigh", "xyz"), ("right_shin", "y"), ("right_foot", "xyz"),
    ("left_thigh", "xyz"), ("left_shin", "y"), ("left_foot", "xyz"),
)
N_JOINT_BODIES = len(JOINT_BODIES)  # 13
N_DOF = sum(len(axes) for _, axes in JOINT_BODIES)  # 31
JOINT_BODY_IDS = np.array([BODY_INDEX[b] for b, _ in JOINT_BODIES])

# DoF slice of each joint body, in qpos[7:] order.
DOF_SLICES: dict[str, slice] = {}
_start = 0
for _body, _axes in JOINT_BODIES:
    DOF_SLICES[_body] = slice(_start, _start + len(_axes))
    _start += len(_axes)

FOOT_BODIES = ("right_foot", "left_foot")
KEY_BODIES = ("head", "right_hand", "left_hand", "right_foot", "left_foot", "sword", "shield")

# Body-part sets (the paper's part-wise discriminators and M+ upper/lower recombination).
LOWER_BODY = ("pelvis", "right_thigh", "right_shin", "right_foot", "left_thigh", "left_shin", "left_foot")
UPPER_BODY = tuple(b for b in BODY_NAMES if b not in LOWER_BODY)
UPPER_RIGHT = ("right_upper_arm", "right_lower_arm", "right_hand", "sword")
UPPER_LEFT = ("left_upper_arm", "left_lower_arm", "shield", "left_hand")
BODY_GROUPS = {
    "all": BODY_NAMES,
    "upper": UPPER_BODY,
    "lower": LOWER_BODY,
    "upper_right": UPPER_RIGHT,
    "upper_left": UPPER_LEFT,
    "head_hands": ("head", "right_hand", "left_hand"),
    "key": KEY_BODIES,
}


def body_ids(names) -> np.ndarray:
    unknown = [n for n in names if n not in BODY_INDEX]
    if unknown:
        raise KeyError(f"unknown body name(s) {unknown}; known: {list(BODY_NAMES)}")
    return np.array([BODY_INDEX[n] for n in names], dtype=np.int64)


def dof_ids(bodies) -> np.ndarray:
    """qpos[7:] indices of the hinges of the given bodies (bodies without hinges contribute none)."""
    ids = [np.arange(DOF_SLICES[b].start, DOF_SLICES[b].stop) for b in bodies if b in DOF_SLICES]
    return np.concatenate(ids) if ids else np.zeros(0, dtype=np.int64)
