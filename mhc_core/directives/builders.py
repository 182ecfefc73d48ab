"""Directive builders: each modality of the paper's Figure 4 turned into a masked directive.

All return `Directive`s at 30 Hz. Joystick directives are absolute (world headings); clip
directives are anchored by the executor at the humanoid's position and heading when they start.
Every builder validates its input and names the argument at fault.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from mhc_core.directives.directive import Directive, DirectiveError, from_features
from mhc_core.directives.joystick_episodes import STAND_HEIGHT, write_commands
from mhc_core.directives.layout import LAYOUT
from mhc_core.directives.masks import preset
from mhc_core.motion.library import LIBRARY_FPS, MotionLibrary, load_library
from mhc_core.skeleton import LOWER_BODY, UPPER_BODY

MAX_SPEED = 4.0  # m/s: beyond anything in the data
DEFAULT_SECONDS = 10.0


def _finite(name: str, value, lo: float | None = None, hi: float | None = None) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise DirectiveError(f"argument '{name}' must be a number, got {value!r}") from None
    if not math.isfinite(v):
        raise DirectiveError(f"argument '{name}' must be finite, got {value!r}")
    if (lo is not None and v < lo) or (hi is not None and v > hi):
        raise DirectiveError(f"argument '{name}' = {v} is outside [{lo}, {hi}]")
    return v


def clip(name: str, start: float = 0.0, speed: float = 1.0, rotation: float = 0.0, mask: str = "full",
         library: MotionLibrary | None = None) -> Directive:
    """A mocap clip from `start` seconds, played at `speed`, turned by `rotation` radians."""
    lib = library or load_library()
    try:
        c = lib.clip(name)
    except KeyError as exc:
        raise DirectiveError(str(exc)) from None
    start = _finite("start", start, 0.0, c.duration)
    speed = _finite("speed", speed, 0.05, 5.0)
    rotation = _finite("rotation", rotation)
    times = np.arange(start, c.duration + 1e-9, speed / LIBRARY_FPS)
    motion = lib.sample(c.name, times)
    if rotation:
        motion = motion.transformed(yaw=rotation)
    frame = start * LIBRARY_FPS  # the clip's own frames only at speed 1 from a frame's time
    first = int(round(frame)) if speed == 1.0 and abs(frame - round(frame)) < 1e-6 else -1
    d = from_features(lib.features_of(motion), preset(mask), label=f"clip({c.name})", first_frame=first)
    return dataclasses.replace(d, frame="humanoid")


def joystick(velocity: float = 0.0, heading: float = 0.0, height: float | None = None,
             direction: float | None = None, seconds: float = DEFAULT_SECONDS) -> Directive:
    """Root channels only: planar `velocity` (m/s) along `direction` (world yaw, default: heading),
    facing `heading` (world yaw), pelvis at `height` (m)."""
    velocity = _finite("velocity", velocity, -MAX_SPEED, MAX_SPEED)
    heading = _finite("heading", heading)
    direction = heading if direction is None else _finite("direction", direction)
    height = STAND_HEIGHT if height is None else _finite("height", height, 0.3, 1.2)
    n = int(round(_finite("seconds", seconds, 0.1, 600.0) * LIBRARY_FPS))
    v = write_commands(np.zeros((n, LAYOUT.size), np.float32), np.tile([velocity, direction, heading, height], (n, 1)))
    label = f"joystick(v={velocity:.2f}, heading={heading:.2f}, height={height:.2f})"
    return Directive(v, preset("root"), LIBRARY_FPS, label)


def idle(seconds: float = DEFAULT_SECONDS) -> Directive:
    return dataclasses.replace(joystick(0.0, 0.0, seconds=seconds), label="idle", mask=preset("root") & ~LAYOUT.field_mask("root_rot"))


def combine(upper: Directive, lower: Directive) -> Directive:
    """The upper body from one directive, the root and lower body from another (paper's 'combine')."""
    for arg, d in (("upper", upper), ("lower", lower)):
        if not isinstance(d, Directive):
            raise DirectiveError(f"argument '{arg}' must be a directive, got {type(d).__name__}")
    n = max(upper.length, lower.length)
    up, lo = _hold(upper, n), _hold(lower, n)
    upper_dims = LAYOUT.body_mask(tuple(b for b in UPPER_BODY if b != "pelvis"))
    root_dims = LAYOUT.channel_mask("root")
    lower_dims = LAYOUT.body_mask(LOWER_BODY) | root_dims
    # The upper part contributes only frame-free channels (joint angles, q^l): its root and global
    # positions belong to another trajectory.
    take_up = upper_dims & ~LAYOUT.field_mask("global_pos")
    values = np.where(take_up, up.values, lo.values)
    mask = (take_up & up.mask) | (lower_dims & lo.mask)
    frame = lower.frame
    return Directive(values, mask, LIBRARY_FPS, f"combine({upper.label} | {lower.label})", frame=frame,
                     parts=(upper, lower))


def _hold(d: Directive, n: int) -> Directive:
    """Extend a directive to n steps by holding its last step."""
    if d.length >= n:
        return d.slice(0, n)
    pad = np.repeat(d.values[-1:], n - d.length, 0)
    return dataclasses.replace(d, values=np.concatenate([d.values, pad]), qpos=None, qvel=None)


REGISTRY = {"clip": clip, "joystick": joystick, "idle": idle, "combine": combine}

# The other modalities (VR, video keypoints, text-to-motion) live in their own package.
from mhc_core.directives.modalities import keypoints, kinematic_motion, vr, vr_stream  # noqa: E402

REGISTRY.update({"vr": vr, "vr_stream": vr_stream, "keypoints": keypoints, "kinematic_motion": kinematic_motion})
