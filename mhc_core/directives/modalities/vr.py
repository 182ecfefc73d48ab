"""VR tracking (headset + two hand controllers) -> a directive of head and hand global positions.

Each device is (T, 7): position (m, world, z up) and orientation quaternion xyzw. The directive
has no global-rotation channel yet, so orientations are only validated (unit norm), not used.
Recorded streams are JSON lines, one sample per line (docs/directives.md):
    {"t": 0.0139, "head": [x, y, z, qx, qy, qz, qw], "left_hand": [...], "right_hand": [...]}
"""
from __future__ import annotations

import json
import math
from pathlib import Path
from typing import NamedTuple

import numpy as np

from mhc_core import rotations as R
from mhc_core.directives.directive import Directive, DirectiveError
from mhc_core.directives.modalities import _common as C
from mhc_core.skeleton import BODY_INDEX, N_BODIES

DEVICES = ("head", "left_hand", "right_hand")
# A headset sits about this far above our head body's origin (the neck base): the head sphere's
# centre is 0.175 m up in the MJCF. vr() subtracts it vertically; head tilt is not compensated
# (an error of up to 0.17 m * sin(tilt)): that needs the orientation, which is not used yet.
HEADSET_ABOVE_NECK = 0.17
QUAT_TOLERANCE = 0.01  # |norm - 1|
MAX_HAND_REACH = 1.5  # m: median hand-to-head distance beyond this means mismatched streams
MAX_GAP = 0.5  # s between recorded samples


class VRStream(NamedTuple):
    """Three (T, 7) device tracks at `fps`; `vr(*stream)` builds the directive."""
    head: np.ndarray
    left_hand: np.ndarray
    right_hand: np.ndarray
    fps: float = C.TARGET_FPS


def _check_quat(name: str, q: np.ndarray, file=None, lines=None) -> None:
    norm = np.linalg.norm(q, axis=-1)
    bad = np.abs(norm - 1.0) > QUAT_TOLERANCE
    if bad.any():
        t = int(np.argmax(bad))
        at = f"line {lines[t]}" if lines is not None else f"frame {t}"
        raise DirectiveError(f"{C.where(file)}argument '{name}' at {at}: the orientation quaternion (entries 3-6, "
                             f"xyzw) has norm {norm[t]:.3g}; expected a unit quaternion")


def vr(head, left_hand, right_hand, fps: float = 30.0, *, up_axis: str = "z",
       head_offset: float = HEADSET_ABOVE_NECK, label: str = "vr") -> Directive:
    """Head and hand positions -> the 'vr' mask (global positions of head, right and left hand),
    world frame, 30 Hz. `head_offset` (m) is subtracted from the headset's height to reach our head
    body's origin; hands are taken as the wrists (a controller's grip is some 8 cm further out)."""
    tracks = {}
    for name, x in zip(DEVICES, (head, left_hand, right_hand)):
        tracks[name] = C.check_array(name, x, (7,), what=" (position xyz + quaternion xyzw)")
    lengths = {n: len(a) for n, a in tracks.items()}
    if len(set(lengths.values())) != 1:
        raise DirectiveError(f"arguments 'head', 'left_hand', 'right_hand' must have the same number of frames, "
                             f"got {lengths}")
    fps = C.check_fps("fps", fps)
    C.check_choice("up_axis", up_axis, C.UP_AXES)
    try:
        head_offset = float(head_offset)
    except (TypeError, ValueError):
        head_offset = math.nan
    if not (math.isfinite(head_offset) and 0.0 <= head_offset <= 0.5):
        raise DirectiveError(f"argument 'head_offset' must be in [0, 0.5] m, got {head_offset!r}")
    for name, a in tracks.items():
        C.check_finite(name, a)
        _check_quat(name, a[:, 3:])
    pos = np.stack([C.to_z_up(tracks[n][:, :3], up_axis) for n in DEVICES], 1)  # (T, 3, 3)
    _check_plausible(pos, up_axis)
    pos[:, 0, 2] -= head_offset
    pos = C.resample(pos, fps)
    body = np.zeros((len(pos), N_BODIES, 3))
    for k, n in enumerate(DEVICES):
        body[:, BODY_INDEX[n]] = pos[:, k]
    return C.positions_directive(body, DEVICES, label, "world")


def _up_like(pos: np.ndarray, axis: int) -> bool:
    """Both hands' median drop below the head along `axis` exceeds 0.25 m (an upright person)."""
    drop = np.median(pos[:, :1, axis] - pos[:, 1:, axis], axis=0)
    return bool((drop > 0.25).all())


def _check_plausible(pos: np.ndarray, up_axis: str) -> None:
    z = float(np.median(pos[:, 0, 2]))
    if z > 10.0:
        raise DirectiveError(f"argument 'head': median headset height {z:.0f}: that looks like millimetres or "
                             f"centimetres; positions must be metres")
    y_up = 0.8 <= float(np.median(pos[:, 0, 1])) <= 2.2 and _up_like(pos, 1) and not _up_like(pos, 2)
    if up_axis == "z" and y_up:
        raise DirectiveError(f"argument 'head': the stream looks y-up (OpenXR, Unity, WebXR: the hands are below "
                             f"the head along y, not z): pass up_axis='y'")
    if not 0.3 <= z <= 2.5:
        raise DirectiveError(f"argument 'head': median headset height {z:.2f} m is outside [0.3, 2.5] m")
    for k, n in ((1, "left_hand"), (2, "right_hand")):
        reach = float(np.median(np.linalg.norm(pos[:, k] - pos[:, 0], axis=-1)))
        if reach > MAX_HAND_REACH:
            raise DirectiveError(f"argument '{n}': median distance to the head is {reach:.2f} m (over "
                                 f"{MAX_HAND_REACH} m): are the devices in one frame and in metres?")


def load_vr_stream(path, max_gap: float = MAX_GAP) -> VRStream:
    """Read a JSON-lines recording, resampled to 30 Hz from its first timestamp (positions linear,
    orientations slerp). Blank lines are skipped; gaps over `max_gap` seconds are refused."""
    path = Path(path)
    if not path.is_file():
        raise DirectiveError(f"{path}: argument 'path': no such file")
    times, lines, rows = [], [], {n: [] for n in DEVICES}
    with open(path) as f:
        for lineno, line in enumerate(f, 1):
            if not line.strip():
                continue
            at = f"{path}:{lineno}"
            try:
                rec = json.loads(line)
            except json.JSONDecodeError as exc:
                raise DirectiveError(f"{at}: not JSON ({exc.msg})") from None
            if not isinstance(rec, dict):
                raise DirectiveError(f"{at}: each line must be a JSON object, got {type(rec).__name__}")
            missing = [k for k in ("t",) + DEVICES if k not in rec]
            if missing:
                raise DirectiveError(f"{at}: missing key(s) {missing}")
            t = rec["t"]
            if isinstance(t, bool) or not isinstance(t, (int, float)) or not math.isfinite(t):
                raise DirectiveError(f"{at}: 't' must be a finite number of seconds, got {t!r}")
            if times and t <= times[-1]:
                raise DirectiveError(f"{at}: timestamps must increase, got t={t} after t={times[-1]}")
            if times and t - times[-1] > max_gap:
                raise DirectiveError(f"{at}: a gap of {t - times[-1]:.3f} s since the previous sample (over "
                                     f"max_gap={max_gap:g} s)")
            for n in DEVICES:
                v = rec[n]
                numbers = isinstance(v, list) and all(
                    isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x) for x in v)
                if not numbers or len(v) != 7:
                    raise DirectiveError(f"{at}: '{n}' must be 7 finite numbers [x, y, z, qx, qy, qz, qw], got {v!r}")
                rows[n].append(v)
            times.append(float(t))
            lines.append(lineno)
    if not times:
        raise DirectiveError(f"{path}: no samples")
    t = np.asarray(times) - times[0]
    n_out = int(math.floor(t[-1] * C.TARGET_FPS + 1e-9)) + 1
    t_out = np.arange(n_out) / C.TARGET_FPS
    out = []
    for n in DEVICES:
        a = np.asarray(rows[n], np.float64)
        _check_quat(n, a[:, 3:], path, lines)
        out.append(_resample_track(t, a, t_out))
    return VRStream(*out, fps=C.TARGET_FPS)


def vr_stream(path, max_gap: float = MAX_GAP, **kwargs) -> Directive:
    """vr() of a recorded stream file, labelled with its name; kwargs go to vr()."""
    kwargs.setdefault("label", f"vr({Path(path).name})")
    return vr(*load_vr_stream(path, max_gap), **kwargs)


def _resample_track(t: np.ndarray, a: np.ndarray, t_out: np.ndarray) -> np.ndarray:
    pos = np.stack([np.interp(t_out, t, a[:, k]) for k in range(3)], -1)
    if len(t) == 1:
        return np.concatenate([pos, np.repeat(R.normalize(a[:1, 3:]), len(t_out), 0)], -1)
    i1 = np.clip(np.searchsorted(t, t_out, side="right"), 1, len(t) - 1)
    i0 = i1 - 1
    w = np.clip((t_out - t[i0]) / (t[i1] - t[i0]), 0.0, 1.0)
    q = R.normalize(a[:, 3:])
    return np.concatenate([pos, R.slerp(q[i0], q[i1], w)], -1)
