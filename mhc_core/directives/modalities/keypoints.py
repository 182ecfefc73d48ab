"""3D keypoints from a video pose estimator -> a directive of global body positions.

Joint orders: 'h36m17' (Human3.6M's 17 joints as VideoPose3D, MotionBERT and MeTRAbs' h36m_17
skeleton number them), 'coco17' (COCO's 17 keypoints lifted to 3D) and 'mhc17' (our own 17 bodies).
Each of our bodies is one source joint or the mean of a few (JointOrder.bodies); bodies with no
counterpart (the sword, the shield, COCO's torso) are masked. See docs/directives.md.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mhc_core.directives.directive import Directive, DirectiveError
from mhc_core.directives.modalities import _common as C
from mhc_core.skeleton import BODY_INDEX, BODY_NAMES, N_BODIES


@dataclass(frozen=True)
class JointOrder:
    name: str
    joints: tuple[str, ...]
    bodies: dict  # our body -> indices of the source joints whose mean it is
    # How the test-data generator makes each source joint from our bodies: (body, offset in that
    # body's frame). Mapped joints are the body origins themselves; the others (face, head top)
    # are rough stand-ins, never read back by the builder.
    synth: dict
    approximate: tuple[str, ...] = ()  # bodies whose source point is only near our body's origin

    def index(self, joint: str) -> int:
        return self.joints.index(joint)


H36M17 = JointOrder(
    "h36m17",
    ("pelvis", "right_hip", "right_knee", "right_ankle", "left_hip", "left_knee", "left_ankle", "spine", "thorax",
     "neck_nose", "head_top", "left_shoulder", "left_elbow", "left_wrist", "right_shoulder", "right_elbow",
     "right_wrist"),
    {"pelvis": (0,), "torso": (7,), "head": (8,),
     "right_upper_arm": (14,), "right_lower_arm": (15,), "right_hand": (16,),
     "left_upper_arm": (11,), "left_lower_arm": (12,), "left_hand": (13,),
     "right_thigh": (1,), "right_shin": (2,), "right_foot": (3,),
     "left_thigh": (4,), "left_shin": (5,), "left_foot": (6,)},
    {"neck_nose": ("head", (0.09, 0.0, 0.15)), "head_top": ("head", (0.0, 0.0, 0.27))},
    approximate=("torso",),
)

COCO17 = JointOrder(
    "coco17",
    ("nose", "left_eye", "right_eye", "left_ear", "right_ear", "left_shoulder", "right_shoulder", "left_elbow",
     "right_elbow", "left_wrist", "right_wrist", "left_hip", "right_hip", "left_knee", "right_knee", "left_ankle",
     "right_ankle"),
    {"pelvis": (11, 12), "head": (5, 6),
     "right_upper_arm": (6,), "right_lower_arm": (8,), "right_hand": (10,),
     "left_upper_arm": (5,), "left_lower_arm": (7,), "left_hand": (9,),
     "right_thigh": (12,), "right_shin": (14,), "right_foot": (16,),
     "left_thigh": (11,), "left_shin": (13,), "left_foot": (15,)},
    {"nose": ("head", (0.10, 0.0, 0.16)), "left_eye": ("head", (0.08, 0.035, 0.20)),
     "right_eye": ("head", (0.08, -0.035, 0.20)), "left_ear": ("head", (0.0, 0.08, 0.18)),
     "right_ear": ("head", (0.0, -0.08, 0.18))},
    approximate=("head",),
)

MHC17 = JointOrder("mhc17", BODY_NAMES, {b: (i,) for i, b in enumerate(BODY_NAMES)}, {})

JOINT_ORDERS = {o.name: o for o in (H36M17, COCO17, MHC17)}
for _o in JOINT_ORDERS.values():  # the synthesis table covers exactly the unmapped joints
    _used = {j for ids in _o.bodies.values() for j in ids}
    assert set(_o.synth) == {_o.joints[j] for j in range(len(_o.joints)) if j not in _used}, _o.name

MAX_OCCLUDED = 0.2  # a body hidden in more than this fraction of frames is masked
MAX_GAP = 1.0  # s: ... or hidden for longer than this at a stretch


def map_to_bodies(pos: np.ndarray, visible: np.ndarray, order: JointOrder) -> tuple[np.ndarray, np.ndarray]:
    """Source joints (T, J, 3) -> our bodies (T, 17, 3) and their visibility (T, 17); a body made
    of several joints is visible where all of them are. Unmapped bodies: zeros, never visible."""
    T = len(pos)
    out = np.zeros((T, N_BODIES, 3))
    vis = np.zeros((T, N_BODIES), bool)
    for body, ids in order.bodies.items():
        i = BODY_INDEX[body]
        out[:, i] = pos[:, list(ids)].mean(1)
        vis[:, i] = visible[:, list(ids)].all(1)
    return out, vis


def _visible(visible, T: int, J: int, order: str) -> np.ndarray:
    if visible is None:
        return np.ones((T, J), bool)
    v = np.asarray(visible)
    if v.shape != (T, J):
        raise DirectiveError(f"argument 'visible' must have shape (T, J) = ({T}, {J}) like 'positions' ({order}), "
                             f"got {v.shape}")
    if v.dtype != bool:
        if np.issubdtype(v.dtype, np.integer) and np.isin(v, (0, 1)).all():
            return v.astype(bool)
        raise DirectiveError(f"argument 'visible' must be boolean (T, J), got dtype {v.dtype}; for confidences "
                             f"pass e.g. visible=confidence > 0.5")
    return v


def _longest_gap(vis: np.ndarray) -> int:
    best = run = 0
    for v in vis:
        run = 0 if v else run + 1
        best = max(best, run)
    return best


def keypoints(positions, visible=None, joint_order: str = "h36m17", fps: float = 30.0, *, units: str = "m",
              up_axis: str = "z", max_occluded: float = MAX_OCCLUDED, max_gap: float = MAX_GAP,
              frame: str = "humanoid", scale=1.0, label: str | None = None) -> Directive:
    """3D joint positions (T, J, 3) with per-frame visibility (T, J) -> global positions of our bodies.

    A mapped body is masked when it is invisible in more than `max_occluded` of the frames or for
    more than `max_gap` seconds at a stretch; otherwise its invisible frames are filled by linear
    interpolation (held at the ends). The result is resampled to 30 Hz. frame='humanoid' (default)
    moves the start to the origin facing +x and puts the lowest foot on the ground, so the
    executor starts it at the humanoid; frame='world' keeps the coordinates as given (z up, metres).
    `scale` multiplies the body about the first pelvis ('auto': match our leg length)."""
    order = JOINT_ORDERS[C.check_choice("joint_order", joint_order, JOINT_ORDERS)]
    J = len(order.joints)
    pos = C.check_array("positions", positions, (J, 3), what=f" ({order.name}: {J} joints, xyz)")
    T = len(pos)
    vis = _visible(visible, T, J, order.name)
    fps = C.check_fps("fps", fps)
    C.check_choice("up_axis", up_axis, C.UP_AXES)
    C.check_choice("frame", frame, ("humanoid", "world"))
    max_occluded = _fraction("max_occluded", max_occluded)
    max_gap = _fraction("max_gap", max_gap, hi=1e9)
    C.check_finite("positions", pos, order.joints, allowed=~vis,
                   hint="; mark missing joints invisible (visible[t, j] = False)")
    pos = np.where(vis[..., None], pos, 0.0)
    used = np.zeros(J, bool)
    used[[j for ids in order.bodies.values() for j in ids]] = True
    pos = C.to_z_up(C.check_units("positions", pos, vis & used, units), up_axis)

    body_pos, body_vis = map_to_bodies(pos, vis, order)
    kept, dropped = [], []
    for b in BODY_NAMES:
        if b not in order.bodies:
            continue
        i = BODY_INDEX[b]
        hidden = 1.0 - body_vis[:, i].mean()
        if not body_vis[:, i].any() or hidden > max_occluded or _longest_gap(body_vis[:, i]) / fps > max_gap:
            dropped.append(b)
        else:
            kept.append(b)
            body_pos[:, i] = C.fill_gaps(body_pos[:, i], body_vis[:, i])
    if not kept:
        raise DirectiveError(f"argument 'visible': every {order.name} body is occluded in more than "
                             f"{max_occluded:.0%} of the frames or for over {max_gap:g} s; nothing to follow")
    s = C.leg_scale(body_pos, kept, scale)
    body_pos = C.place(C.resample(body_pos, fps), kept, frame, s, grounded=frame == "humanoid")
    if label is None:
        occluded = f"; occluded: {', '.join(dropped)}" if dropped else ""
        label = f"keypoints({order.name}, {len(kept)} bodies{occluded})"
    return C.positions_directive(body_pos, kept, label, frame)


def _fraction(name: str, value, hi: float = 1.0) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise DirectiveError(f"argument '{name}' must be a number, got {value!r}") from None
    if not 0.0 <= v <= hi:
        raise DirectiveError(f"argument '{name}' must be in [0, {hi:g}], got {value!r}")
    return v
