"""Test inputs made from our own clips, in each modality's input format, so demos and tests need
no external recording, pose estimator or text-to-motion model. All are labelled stand-ins: the
mapped points are our bodies' exact positions; the rest (faces, toes, collars) are rough offsets.
"""
from __future__ import annotations

import json
from pathlib import Path
from typing import NamedTuple

import numpy as np

from mhc_core import rotations as R
from mhc_core.directives.directive import DirectiveError
from mhc_core.directives.modalities import _common as C
from mhc_core.directives.modalities.keypoints import JOINT_ORDERS, JointOrder
from mhc_core.directives.modalities.kinematic import HUMANML3D_FPS, SMPL22
from mhc_core.directives.modalities.vr import DEVICES, HEADSET_ABOVE_NECK
from mhc_core.motion.library import MotionLibrary, load_library
from mhc_core.skeleton import BODY_INDEX, BODY_NAMES


class Keypoints(NamedTuple):
    """What `keypoints(*k)` takes: positions (T, J, 3), visible (T, J), joint order, fps."""
    positions: np.ndarray
    visible: np.ndarray
    joint_order: str
    fps: float


def clip_bodies(clip_name: str, fps: float, library: MotionLibrary | None = None,
                jitter: float = 0.0, seed: int = 0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Times (T,), body positions (T, 17, 3) and rotations (T, 17, 4) of a clip sampled at `fps`,
    each time after the first shifted by up to +-jitter/2 sample periods."""
    lib = library or load_library()
    try:
        c = lib.clip(clip_name)
    except KeyError as exc:
        raise DirectiveError(str(exc)) from None
    fps = C.check_fps("fps", fps)
    times = np.arange(int(np.floor(c.duration * fps + 1e-9)) + 1) / fps
    if jitter:
        times[1:-1] += np.random.default_rng(seed).uniform(-jitter / 2, jitter / 2, len(times) - 2) / fps
    f = lib.features_of(lib.sample(c.name, times))
    return times, f.body_pos, f.body_rot


def joints_from_bodies(order: JointOrder, body_pos: np.ndarray, body_rot: np.ndarray) -> np.ndarray:
    """Source joints (T, J, 3) made from our bodies: mapped ones at the body origins (a joint shared
    by a mean, like COCO's hips, at its own body), the others by their offsets."""
    T = len(body_pos)
    out = np.full((T, len(order.joints), 3), np.nan)
    for body, ids in order.bodies.items():
        if len(ids) == 1:
            out[:, ids[0]] = body_pos[:, BODY_INDEX[body]]
    for joint, (body, offset) in order.synth.items():
        i = BODY_INDEX[body]
        off = np.broadcast_to(np.asarray(offset, float), (T, 3))
        out[:, order.index(joint)] = body_pos[:, i] + R.quat_rotate(body_rot[:, i], off)
    missing = np.isnan(out[0, :, 0])
    if missing.any():  # a joint only ever used inside a mean with no body of its own
        raise AssertionError(f"{order.name}: no synthesis for {[order.joints[j] for j in np.flatnonzero(missing)]}")
    return out


def _from_z_up(pos: np.ndarray, up_axis: str) -> np.ndarray:
    return pos @ C.UP_AXES[up_axis]  # the inverse of to_z_up: the matrices are rotations


def synthesize_vr_stream(clip_name: str, path, rate: float = 72.0, jitter: float = 0.0, seed: int = 0,
                         head_offset: float = HEADSET_ABOVE_NECK, library: MotionLibrary | None = None) -> Path:
    """A JSON-lines VR recording of a clip's head (raised by `head_offset`, as a headset) and hands
    at `rate` Hz, timestamps shifted by up to +-jitter/2 sample periods; orientations are the bodies'."""
    rate = C.check_fps("rate", rate)
    if not 0.0 <= jitter < 1.0:
        raise DirectiveError(f"argument 'jitter' must be in [0, 1) sample periods, got {jitter!r}")
    t, pos, rot = clip_bodies(clip_name, rate, library, jitter, seed)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w") as f:
        for k in range(len(t)):
            rec = {"t": round(float(t[k]), 6)}
            for n in DEVICES:
                p = pos[k, BODY_INDEX[n]] + (np.array([0.0, 0.0, head_offset]) if n == "head" else 0.0)
                rec[n] = [round(float(x), 6) for x in (*p, *rot[k, BODY_INDEX[n]])]
            f.write(json.dumps(rec) + "\n")
    return path


def synthesize_keypoints(clip_name: str, order: str = "h36m17", occlude=("left_hand",), occluded_fraction: float = 0.5,
                         dropout: float = 0.0, fps: float = 30.0, units: str = "m", up_axis: str = "z",
                         seed: int = 0, library: MotionLibrary | None = None) -> Keypoints:
    """A pose estimator's output for a clip: the joints of `order`, the joints of the `occlude`d
    bodies invisible (NaN) over the middle `occluded_fraction` of the frames, every other joint
    invisible in a random `dropout` fraction of frames."""
    spec = JOINT_ORDERS[C.check_choice("order", order, JOINT_ORDERS)]
    C.check_choice("units", units, C.UNITS)
    C.check_choice("up_axis", up_axis, C.UP_AXES)
    _, body_pos, body_rot = clip_bodies(clip_name, fps, library)
    pos = joints_from_bodies(spec, body_pos, body_rot)
    T, J = pos.shape[:2]
    visible = np.ones((T, J), bool)
    hidden = set()
    for b in occlude:
        if b not in BODY_INDEX:
            raise DirectiveError(f"argument 'occlude': unknown body '{b}'; bodies: {list(BODY_NAMES)}")
        if b not in spec.bodies:
            raise DirectiveError(f"argument 'occlude': body '{b}' has no {spec.name} joint")
        hidden.update(spec.bodies[b])
    n = int(round(occluded_fraction * T))
    start = (T - n) // 2
    for j in hidden:
        visible[start:start + n, j] = False
    if dropout:
        rng = np.random.default_rng(seed)
        others = [j for j in range(J) if j not in hidden]
        visible[:, others] &= rng.random((T, len(others))) >= dropout
    pos[~visible] = np.nan
    pos = _from_z_up(pos, up_axis) / C.UNITS[units]
    return Keypoints(pos, visible, spec.name, float(fps))


def humanml3d_joints(clip_name: str, fps: float = HUMANML3D_FPS, library: MotionLibrary | None = None) -> np.ndarray:
    """A clip as HumanML3D stores motions: 22 SMPL joints (T, 22, 3), y up, starting at the origin
    facing +z, the lowest joint of the whole motion at height 0."""
    _, body_pos, body_rot = clip_bodies(clip_name, fps, library)
    joints = joints_from_bodies(SMPL22, body_pos, body_rot)
    yaw, pivot = C.planar_frame(body_pos, BODY_NAMES)
    joints = C.apply_planar(joints, yaw, pivot)
    joints[..., 2] -= joints[..., 2].min()
    return _from_z_up(joints, "y")


def synthesize_humanml3d(clip_name: str, path, fps: float = HUMANML3D_FPS,
                         library: MotionLibrary | None = None) -> Path:
    """Write a clip as a T2M-GPT-style (T, 22, 3) .npy, with a `<stem>.txt` that labels it a stand-in."""
    path = Path(path)
    if path.suffix != ".npy":
        path = path.with_name(path.name + ".npy")  # where np.save would put it
    path.parent.mkdir(parents=True, exist_ok=True)
    np.save(path, humanml3d_joints(clip_name, fps, library).astype(np.float32))
    path.with_suffix(".txt").write_text(f"synthetic stand-in from clip {clip_name} (not a text-to-motion output)\n")
    return path
