"""A gamepad as a joystick directive (optional: needs pygame, `pip install 'mhc[gamepad]'`).

Left stick: velocity direction and speed (up = world +x, left = world +y; full tilt = max_speed).
Right stick: heading, the same way; centred, the given heading is kept.
Triggers: crouch, the pelvis from standing (0.73 m) down to CROUCH_HEIGHT fully pressed.
Poll it once per control window and execute the returned (short) directive.
"""
from __future__ import annotations

import math

import numpy as np

from mhc_core import rotations as R
from mhc_core.directives.directive import Directive, DirectiveError
from mhc_core.directives.layout import LAYOUT

# SDL's game-controller axis order (pygame's joystick API on most pads; pass axis_map otherwise).
AXES = {"left_x": 0, "left_y": 1, "right_x": 2, "right_y": 3, "left_trigger": 4, "right_trigger": 5}
DEADZONE = 0.15
CROUCH_HEIGHT = 0.55  # m, pelvis height with a trigger fully pressed
TRIGGER_REST = -1.0  # SDL reports a released trigger as -1 (some drivers: 0)


def _stick(x: float, y: float, deadzone: float) -> tuple[float, float]:
    """(magnitude in [0, 1], world yaw) of a stick; y is down-positive as SDL reports it."""
    m = min(1.0, math.hypot(x, y))
    if m < deadzone:
        return 0.0, 0.0
    return (m - deadzone) / (1.0 - deadzone), math.atan2(-x, -y)


def gamepad_to_joystick(axes, heading: float = 0.0, max_speed: float = 2.0, seconds: float = 1.0,
                        axis_map: dict | None = None, deadzone: float = DEADZONE,
                        trigger_rest: float = TRIGGER_REST) -> Directive:
    """Axis values in [-1, 1] -> builders.joystick(velocity, heading, height, direction)."""
    from mhc_core.directives.builders import MAX_SPEED, STAND_HEIGHT, _finite, joystick  # lazy: builders may import us

    amap = {**AXES, **(axis_map or {})}
    try:
        values = [float(a) for a in axes]
    except (TypeError, ValueError):
        raise DirectiveError(f"argument 'axes' must be a sequence of numbers, got {axes!r}") from None
    need = max(amap.values()) + 1
    if len(values) < need or not all(math.isfinite(v) and -1.0001 <= v <= 1.0001 for v in values):
        raise DirectiveError(f"argument 'axes' must hold at least {need} values in [-1, 1] (axis_map {amap}), "
                             f"got {values}")
    max_speed = _finite("max_speed", max_speed, 0.01, MAX_SPEED)
    heading = _finite("heading", heading)
    deadzone = _finite("deadzone", deadzone, 0.0, 0.9)
    trigger_rest = _finite("trigger_rest", trigger_rest, -1.0, 0.5)
    speed, direction = _stick(values[amap["left_x"]], values[amap["left_y"]], deadzone)
    turn, yaw = _stick(values[amap["right_x"]], values[amap["right_y"]], deadzone)
    heading = yaw if turn > 0 else heading
    pressed = max((values[amap[k]] - trigger_rest) / (1.0 - trigger_rest) for k in ("left_trigger", "right_trigger"))
    height = STAND_HEIGHT - float(np.clip(pressed, 0.0, 1.0)) * (STAND_HEIGHT - CROUCH_HEIGHT)
    return joystick(speed * max_speed, heading, height, direction if speed > 0 else heading, seconds)


def directive_heading(d: Directive) -> float:
    """The heading a joystick directive asks for (pass it back as `heading` on the next poll)."""
    return float(R.yaw_of_6d(d.values[0, LAYOUT.slices["root_rot"]].astype(np.float64)))


def read_gamepad(index: int = 0) -> list[float]:
    """The current axis values of gamepad `index`."""
    try:
        import pygame
    except ImportError:
        raise ImportError("joystick_from_gamepad needs pygame, an optional dependency: "
                          "pip install 'mhc[gamepad]' (or pip install pygame)") from None
    pygame.joystick.init()
    pygame.event.pump()
    count = pygame.joystick.get_count()
    if not 0 <= index < count:
        raise DirectiveError(f"argument 'index': gamepad {index} not found ({count} connected)")
    pad = pygame.joystick.Joystick(index)
    pad.init()
    return [pad.get_axis(i) for i in range(pad.get_numaxes())]


def joystick_from_gamepad(index: int = 0, heading: float = 0.0, max_speed: float = 2.0, seconds: float = 1.0,
                          axis_map: dict | None = None) -> Directive:
    """Poll gamepad `index` once and return the joystick directive its sticks and triggers ask for."""
    return gamepad_to_joystick(read_gamepad(index), heading, max_speed, seconds, axis_map)
