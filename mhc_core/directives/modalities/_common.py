"""Shared checks and geometry for the position-based modalities (VR, keypoints, text-to-motion).

Everything here works on body positions in our world frame (metres, z up) and ends in a
directive of global positions (q^g) for the bodies a source actually gives.
"""
from __future__ import annotations

import math

import numpy as np

from mhc_core.directives.directive import Directive, DirectiveError
from mhc_core.directives.layout import LAYOUT
from mhc_core.motion.library import LIBRARY_FPS
from mhc_core.skeleton import BODY_INDEX, BODY_NAMES, N_BODIES

TARGET_FPS = LIBRARY_FPS  # every builder returns 30 Hz directives
MAX_FPS = 1000.0
# The foot body's origin is the ankle; its box (MJCF: pos z -0.0225, half-height 0.0275) reaches
# 0.05 m below it, so a flat foot on the ground has its ankle at 0.05 m (the clips' median lowest
# ankle height is 0.050 m too).
ANKLE_HEIGHT = 0.05
# Thigh (hip to knee) 0.4215 m + shin (knee to ankle) 0.4099 m in the clips' skeleton.
LEG_LENGTH = 0.8314
# Rotations taking a source frame to ours (x forward, y left, z up): new = C @ old. All proper
# (det +1): "y" is y-up with z forward (HumanML3D, SMPL, Unity-like), "-y" a camera frame
# (x right, y down, z forward: OpenCV, MeTRAbs camera coordinates).
UP_AXES = {
    "z": np.eye(3),
    "y": np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]),
    "-y": np.array([[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]]),
}
UNITS = {"m": 1.0, "mm": 1e-3}


def where(file=None) -> str:
    return f"{file}: " if file is not None else ""


def check_choice(name: str, value, choices, file=None) -> str:
    if not isinstance(value, str) or value not in choices:
        raise DirectiveError(f"{where(file)}argument '{name}' must be one of {list(choices)}, got {value!r}")
    return value


def check_fps(name: str, fps, file=None) -> float:
    try:
        v = float(fps)
    except (TypeError, ValueError):
        raise DirectiveError(f"{where(file)}argument '{name}' must be a number of frames per second, "
                             f"got {fps!r}") from None
    if not math.isfinite(v) or not 0.0 < v <= MAX_FPS:
        raise DirectiveError(f"{where(file)}argument '{name}' (frame rate) must be in (0, {MAX_FPS:g}] Hz, got {fps!r}")
    return v


def check_array(name: str, x, tail: tuple, file=None, what: str = "") -> np.ndarray:
    """A float array of shape (T, *tail), T >= 1; `what` describes the layout for the message."""
    try:
        a = np.asarray(x, dtype=np.float64)
    except (TypeError, ValueError):
        raise DirectiveError(f"{where(file)}argument '{name}' must be a numeric array of shape (T, "
                             f"{', '.join(map(str, tail))}){what}, got {type(x).__name__}") from None
    if a.ndim != 1 + len(tail) or a.shape[1:] != tuple(tail) or a.shape[0] < 1:
        raise DirectiveError(f"{where(file)}argument '{name}' must have shape (T, {', '.join(map(str, tail))}){what}, "
                             f"got {a.shape}")
    return a


def check_finite(name: str, a: np.ndarray, labels=None, allowed=None, file=None, hint: str = "") -> None:
    """NaN/inf anywhere in a (T, J, ...) array except where `allowed` (T, J) is True."""
    bad = ~np.isfinite(a)
    if bad.ndim > 2:
        bad = bad.reshape(bad.shape[0], bad.shape[1], -1).any(-1)
    if allowed is not None:
        bad &= ~allowed
    if bad.any():
        first = np.argwhere(bad)[0]
        at = f"frame {first[0]}"
        if labels is not None and bad.ndim == 2:
            at += f", {labels[first[1]]}"
        raise DirectiveError(f"{where(file)}argument '{name}' has NaN or infinite values at {at} "
                             f"({int(bad.sum())} bad entries){hint}")


def to_z_up(pos: np.ndarray, up_axis: str) -> np.ndarray:
    return pos @ UP_AXES[up_axis].T


def body_span(pos: np.ndarray, valid: np.ndarray) -> float | None:
    """Median over frames of the largest per-axis extent of the valid points (T, J, 3)."""
    spans = []
    for p, v in zip(pos, valid):
        if v.sum() >= 2:
            q = p[v]
            spans.append(float((q.max(0) - q.min(0)).max()))
    return float(np.median(spans)) if spans else None


def check_units(name: str, pos: np.ndarray, valid: np.ndarray, units: str, file=None) -> np.ndarray:
    """Scale to metres, refusing data whose size says the units are wrong."""
    check_choice("units", units, UNITS, file)
    span = body_span(pos, valid)
    if span is None:
        return pos * UNITS[units]
    if units == "m" and span > 10.0:
        raise DirectiveError(f"{where(file)}argument '{name}' spans {span:.0f} units per frame: that looks like "
                             f"millimetres, not metres; pass units='mm'")
    if units == "mm" and span < 10.0:
        raise DirectiveError(f"{where(file)}argument '{name}' spans {span:.3g} units per frame: too small for "
                             f"millimetres; pass units='m'")
    metres = span * UNITS[units]
    if not 0.2 <= metres <= 3.0:
        raise DirectiveError(f"{where(file)}argument '{name}' spans {metres:.3g} m per frame; a person spans "
                             f"0.2-3 m: check the units and the joint order")
    return pos * UNITS[units]


def resample(x: np.ndarray, fps: float, fps_out: float = TARGET_FPS, cubic: bool = False) -> np.ndarray:
    """Resample along axis 0, from t = 0 to the last sample's time: linear, or Catmull-Rom
    (`cubic`, through the samples, ends extrapolated linearly) for clean, smooth sources."""
    T = len(x)
    if T == 1 or fps == fps_out:
        return x.copy()
    n = n_resampled(T, fps, fps_out)
    t = np.minimum(np.arange(n) * (fps / fps_out), T - 1)
    i0 = np.minimum(np.floor(t).astype(int), T - 2)
    w = (t - i0).reshape((n,) + (1,) * (x.ndim - 1))
    p1, p2 = x[i0], x[i0 + 1]
    if not cubic:
        return (1 - w) * p1 + w * p2
    ext = np.concatenate([2 * x[:1] - x[1:2], x, 2 * x[-1:] - x[-2:-1]])  # ext[i + 1] = x[i]
    p0, p3 = ext[i0], ext[i0 + 3]
    return 0.5 * (2 * p1 + (p2 - p0) * w + (2 * p0 - 5 * p1 + 4 * p2 - p3) * w ** 2
                  + (3 * p1 - p0 - 3 * p2 + p3) * w ** 3)


def n_resampled(T: int, fps: float, fps_out: float = TARGET_FPS) -> int:
    return 1 if T == 1 or fps == fps_out else int(math.floor((T - 1) / fps * fps_out + 1e-9)) + 1


def fill_gaps(x: np.ndarray, valid: np.ndarray) -> np.ndarray:
    """(T, 3) with invalid rows replaced by linear interpolation over time (ends held)."""
    if valid.all():
        return x.copy()
    t = np.arange(len(x))
    out = x.copy()
    for k in range(x.shape[1]):
        out[:, k] = np.interp(t, t[valid], x[valid, k])
    return out


# -- planar placement, scale and ground ------------------------------------------------------
_PAIRS = (("left_thigh", "right_thigh"), ("left_upper_arm", "right_upper_arm"))


def planar_frame(pos: np.ndarray, have) -> tuple[float, np.ndarray]:
    """(yaw, pivot) of a motion's start: yaw of the facing direction (the left-minus-right hip and
    shoulder vectors crossed with up, over the first 0.5 s), pivot the first pelvis position (the
    mean of the given bodies without a pelvis)."""
    have = set(have)
    across = np.zeros(3)
    n0 = min(len(pos), int(TARGET_FPS // 2))
    for left, right in _PAIRS:
        if left in have and right in have:
            across += (pos[:n0, BODY_INDEX[left]] - pos[:n0, BODY_INDEX[right]]).mean(0)
    fwd = np.array([across[1], -across[0]])
    yaw = float(np.arctan2(fwd[1], fwd[0])) if np.linalg.norm(fwd) > 1e-6 else 0.0
    if "pelvis" in have:
        pivot = pos[0, BODY_INDEX["pelvis"]].copy()
    else:
        pivot = pos[0, [BODY_INDEX[b] for b in have]].mean(0)
    return yaw, pivot


def apply_planar(points: np.ndarray, yaw: float, pivot: np.ndarray) -> np.ndarray:
    """Turn points (..., 3) by -yaw about the vertical through pivot and move pivot's xy to 0."""
    c, s = math.cos(-yaw), math.sin(-yaw)
    d = points - np.array([pivot[0], pivot[1], 0.0])
    return np.stack([c * d[..., 0] - s * d[..., 1], s * d[..., 0] + c * d[..., 1], d[..., 2]], -1)


def leg_scale(pos: np.ndarray, have, scale, file=None) -> float:
    """`scale` as a number, or for 'auto' our leg length over the source's median leg length."""
    if scale == "auto":
        lengths = []
        for side in ("left", "right"):
            chain = [f"{side}_thigh", f"{side}_shin", f"{side}_foot"]
            if all(b in have for b in chain):
                p = pos[:, [BODY_INDEX[b] for b in chain]]
                lengths.append(np.linalg.norm(p[:, 1] - p[:, 0], axis=-1) + np.linalg.norm(p[:, 2] - p[:, 1], axis=-1))
        if not lengths:
            raise DirectiveError(f"{where(file)}scale='auto' needs a whole leg (hip, knee, ankle); pass a number")
        source = float(np.median(np.concatenate(lengths)))
        value = LEG_LENGTH / max(source, 1e-9)
        if not 0.5 <= value <= 2.0:
            raise DirectiveError(f"{where(file)}the source's legs are {source:.3f} m long (ours: {LEG_LENGTH} m): "
                                 f"a scale of {value:.2f} is implausible; check the units or pass scale=")
        return value
    try:
        value = float(scale)
    except (TypeError, ValueError):
        raise DirectiveError(f"{where(file)}argument 'scale' must be a number or 'auto', got {scale!r}") from None
    if not (math.isfinite(value) and 0.2 <= value <= 5.0):
        raise DirectiveError(f"{where(file)}argument 'scale' must be in [0.2, 5], got {scale!r}")
    return value


def ground(pos: np.ndarray, have) -> np.ndarray:
    """Shift vertically so the lowest foot over the whole motion stands on the ground (its ankle
    at ANKLE_HEIGHT). Unchanged when no foot is given."""
    feet = [BODY_INDEX[b] for b in ("left_foot", "right_foot") if b in have]
    if not feet:
        return pos
    return pos + np.array([0.0, 0.0, ANKLE_HEIGHT - float(pos[:, feet, 2].min())])


def place(pos: np.ndarray, have, frame: str, scale: float, grounded: bool = True) -> np.ndarray:
    """Scale about the first pivot; for frame 'humanoid' move the start to the origin facing +x;
    then put the feet on the ground (when `grounded`)."""
    yaw, pivot = planar_frame(pos, have)
    if scale != 1.0:
        pos = pivot + scale * (pos - pivot)
    if frame == "humanoid":
        pos = apply_planar(pos, yaw, pivot)
    return ground(pos, have) if grounded else pos


def positions_directive(pos: np.ndarray, bodies, label: str, frame: str) -> Directive:
    """A 30 Hz directive of the global positions (T, 17, 3) of `bodies`, every other dimension masked.

    With frame 'humanoid' the executor anchors the directive's first root position and heading at
    the humanoid's: both are masked here, so they read as (0, 0) and yaw 0, which is exactly where
    `place` puts the start."""
    T = len(pos)
    values = np.zeros((T, LAYOUT.size), np.float32)
    full = np.zeros((T, N_BODIES, 3))
    ids = [BODY_INDEX[b] for b in bodies]
    full[:, ids] = pos[:, ids]
    values[:, LAYOUT.slices["global_pos"]] = full.reshape(T, -1)
    order = tuple(b for b in BODY_NAMES if b in set(bodies))
    return Directive(values, LAYOUT.body_mask(order, ("global_pos",)), TARGET_FPS, label, frame=frame)
