"""A commanded heading turned toward at a finite rate, as a game character's joystick turns it.

Why: a joystick directive (builders.joystick) holds one heading from its first step, so a new
command 2.5 rad away asks for the turn at once. 19 of the shipped controller's 20 falls in 180
stay-up episodes came right after such a jump (1.75-3.11 rad; model card, session 20). The data's
quarter turns peak at 3.3-3.6 rad/s (TurnLeft90, TurnRight90, over 9-frame means): a directive that
asks for no more is one the controller has seen the like of.
"""
from __future__ import annotations

import dataclasses

import numpy as np

from mhc_core import rotations as R
from mhc_core.directives.directive import Directive, DirectiveError
from mhc_core.directives.layout import LAYOUT

# rad/s: below the data's quarter-turn peaks; the stay-up check kept up 116, 117 and 113 of 120
# episodes at 1.5, 2 and 3 rad/s, 107 with the heading at once (model card, session 20)
DEFAULT_TURN_RATE = 2.0


def commanded_heading(d: Directive) -> float | None:
    """The heading a directive holds over all its steps (a joystick's; combine keeps its lower
    part's), or None where it gives no root orientation or the orientation moves (a clip's)."""
    sl = LAYOUT.slices["root_rot"]
    if not d.mask[sl].all():
        return None
    rot = d.values[:, sl]
    if np.ptp(rot, axis=0).max() > 1e-6 or abs(rot[0, 2]) > 1e-6 or abs(rot[0, 5]) > 1e-6:  # moving, or tilted
        return None
    return float(R.yaw_of_6d(rot[0]))


def limit_turn(d: Directive, heading_now: float, rate: float = DEFAULT_TURN_RATE, from_step: int = 0) -> Directive:
    """`d` with its commanded heading reached from `heading_now` at no more than `rate` rad/s from
    step `from_step` on (the step the humanoid tracks first). The planar velocity turns with the
    heading (a strafe stays a strafe), and the yaw rate is the ramp's where the directive gives
    it. A directive without a commanded heading comes back as it is."""
    if not (np.isfinite(rate) and rate > 0):
        raise DirectiveError(f"argument 'rate' must be a positive number of rad/s, got {rate!r}")
    target = commanded_heading(d)
    if target is None:
        return d
    delta = float(R.wrap_angle(target - heading_now))
    k = np.arange(d.length - from_step)
    turned = np.sign(delta) * np.minimum(abs(delta), rate * (k + 1) / d.fps)
    lag = turned - delta  # how far each step's heading is behind the command's: 0 once reached
    if not lag.any():
        return d
    values = d.values.copy()
    rows = values[from_step:]
    rows[:, LAYOUT.slices["root_rot"]] = R.quat_to_6d(R.yaw_quat(target + lag))
    if d.mask[LAYOUT.slices["root_linvel"]].all():
        v = rows[:, LAYOUT.slices["root_linvel"]].astype(np.float64)
        rows[:, LAYOUT.slices["root_linvel"]] = R.turn_xy(v, R.yaw_turn(lag))
    if d.mask[LAYOUT.slices["root_angvel"]].all():
        rows[:, LAYOUT.slices["root_angvel"].start + 2] = np.where(lag != 0, np.sign(delta) * rate, 0.0)
    return dataclasses.replace(d, values=values)
