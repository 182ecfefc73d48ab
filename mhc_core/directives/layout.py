"""Where each channel lives in one directive step (a flat vector of D numbers).

root   q^r: xy (2), height (1), 6D orientation (6), linear velocity (3), angular velocity (3)
theta  q^theta: 6D local rotations of the 13 jointed bodies (78), hinge angles (31), hinge velocities (31)
local  q^l: 17 body positions relative to the root in its heading frame (51)
global q^g: 17 global body positions (51)
Values are stored in the world frame; the environment expresses them relative to the simulated
character (heading frame) when it builds observations.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mhc_core.skeleton import BODY_NAMES, DOF_SLICES, JOINT_BODIES, N_BODIES, N_DOF, N_JOINT_BODIES, body_ids

FIELDS = (
    ("root_xy", 2), ("root_z", 1), ("root_rot", 6), ("root_linvel", 3), ("root_angvel", 3),
    ("joint_rot", 6 * N_JOINT_BODIES), ("dof", N_DOF), ("dof_vel", N_DOF),
    ("local_pos", 3 * N_BODIES), ("global_pos", 3 * N_BODIES),
)
CHANNELS = {
    "root": ("root_xy", "root_z", "root_rot", "root_linvel", "root_angvel"),
    "theta": ("joint_rot", "dof", "dof_vel"),
    "local": ("local_pos",),
    "global": ("global_pos",),
}


@dataclass(frozen=True)
class DirectiveLayout:
    slices: dict[str, slice]
    size: int

    def field_mask(self, *names: str) -> np.ndarray:
        m = np.zeros(self.size, dtype=bool)
        for n in names:
            if n not in self.slices:
                raise KeyError(f"unknown directive field '{n}'; fields: {list(self.slices)}")
            m[self.slices[n]] = True
        return m

    def channel_mask(self, *channels: str) -> np.ndarray:
        unknown = [c for c in channels if c not in CHANNELS]
        if unknown:
            raise KeyError(f"unknown channel(s) {unknown}; channels: {list(CHANNELS)}")
        return self.field_mask(*[f for c in channels for f in CHANNELS[c]])

    def body_mask(self, bodies, fields=("local_pos", "global_pos", "joint_rot", "dof", "dof_vel")) -> np.ndarray:
        """Dimensions that belong to the given bodies in the given per-body fields."""
        ids = body_ids(bodies)
        m = np.zeros(self.size, dtype=bool)
        for f in fields:
            start = self.slices[f].start
            if f in ("local_pos", "global_pos"):
                for i in ids:
                    m[start + 3 * i: start + 3 * i + 3] = True
            elif f == "joint_rot":
                for k, (b, _) in enumerate(JOINT_BODIES):
                    if b in bodies:
                        m[start + 6 * k: start + 6 * k + 6] = True
            elif f in ("dof", "dof_vel"):
                for b in bodies:
                    if b in DOF_SLICES:
                        sl = DOF_SLICES[b]
                        m[start + sl.start: start + sl.stop] = True
        return m

    def describe(self, index: int) -> str:
        """Human-readable name of one dimension, for error messages."""
        for name, sl in self.slices.items():
            if sl.start <= index < sl.stop:
                off = index - sl.start
                if name in ("local_pos", "global_pos"):
                    return f"{name}[{BODY_NAMES[off // 3]}].{'xyz'[off % 3]}"
                return f"{name}[{off}]"
        raise IndexError(index)


def _layout() -> DirectiveLayout:
    slices, start = {}, 0
    for name, width in FIELDS:
        slices[name] = slice(start, start + width)
        start += width
    return DirectiveLayout(slices, start)


LAYOUT = _layout()
# What the policy sees of each directive step: everything but the 6D joint rotations, which the
# hinge angles already give exactly (78 fewer inputs per step, a quarter of the encoder's cost).
OBS_INDEX = np.flatnonzero(~LAYOUT.field_mask("joint_rot"))
