"""The directive type: a motion in the four channels plus a boolean mask over its dimensions."""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import numpy as np

from mhc_core import kernels
from mhc_core import rotations as R
from mhc_core.directives.layout import LAYOUT
from mhc_core.skeleton import N_BODIES
from mhc_core.motion.features import MotionFeatures


class DirectiveError(ValueError):
    """A directive of the wrong shape or with bad values; the message names the field."""


@dataclass(frozen=True)
class Directive:
    values: np.ndarray  # (L, D) float32, world frame; masked entries are zero
    mask: np.ndarray  # (D,) bool, constant over the directive
    fps: float = 30.0
    label: str = ""
    qpos: np.ndarray | None = field(default=None, repr=False)  # (L, 38) when made from a full motion
    qvel: np.ndarray | None = field(default=None, repr=False)  # (L, 37) likewise
    # "world": positions and headings are absolute. "humanoid": the executor anchors the
    # directive's first root position and heading at the humanoid's own when it starts.
    frame: str = "world"
    # The directives a combination was made of: the executor continues a combination whose
    # time-varying part is unchanged (a slash keeps playing while the joystick part is updated).
    parts: tuple = field(default=(), repr=False, compare=False)
    # The frame of the clip it was made from at its step 0 (a slice of a whole clip from frame k: k;
    # -1 where no clip frame is: a joystick, a resampled or recombined motion): what a time-indexed
    # teacher (distill.trajectory_teachers) reads the clip's time from.
    first_frame: int = -1

    def __post_init__(self):
        values = np.asarray(self.values)
        mask = np.asarray(self.mask)
        where = f"directive '{self.label}'" if self.label else "directive"
        if values.ndim != 2 or values.shape[1] != LAYOUT.size:
            raise DirectiveError(f"{where}: values must have shape (L, {LAYOUT.size}), got {values.shape}")
        if len(values) < 1:
            raise DirectiveError(f"{where}: values must have at least one step")
        if mask.shape != (LAYOUT.size,):
            raise DirectiveError(f"{where}: mask must have shape ({LAYOUT.size},), got {mask.shape}")
        if mask.dtype != bool:
            raise DirectiveError(f"{where}: mask must be boolean, got dtype {mask.dtype}")
        bad = ~np.isfinite(values) & mask[None, :]
        if bad.any():
            step, dim = np.argwhere(bad)[0]
            raise DirectiveError(f"{where}: NaN or infinite value at step {step}, field {LAYOUT.describe(int(dim))} "
                                 f"({int(bad.sum())} bad entries)")
        if self.frame not in ("world", "humanoid"):
            raise DirectiveError(f"{where}: frame must be 'world' or 'humanoid', got '{self.frame}'")
        if not (self.fps > 0):
            raise DirectiveError(f"{where}: fps must be positive, got {self.fps}")
        if self.qpos is not None and np.shape(self.qpos) != (len(values), 38):
            raise DirectiveError(f"{where}: qpos must have shape ({len(values)}, 38), got {np.shape(self.qpos)}")
        if (self.qvel is None) != (self.qpos is None) or (self.qvel is not None and np.shape(self.qvel) != (len(values), 37)):
            raise DirectiveError(f"{where}: qvel must accompany qpos with shape ({len(values)}, 37), got {np.shape(self.qvel)}")
        clean = np.where(mask[None, :], values, 0.0).astype(np.float32)
        object.__setattr__(self, "values", clean)
        object.__setattr__(self, "mask", mask.copy())

    @property
    def length(self) -> int:
        return len(self.values)

    @property
    def duration(self) -> float:
        return self.length / self.fps

    @property
    def playing_length(self) -> int:
        """Steps until the directive's time-varying content ends: a combination of a clip and a
        joystick (constant over time, its length arbitrary) has finished when the clip has."""
        varying = [p.length for p in self.parts if len(p.values) > 1 and np.ptp(p.values, axis=0).any()]
        return min(self.length, max(varying)) if varying else self.length

    def field(self, name: str) -> np.ndarray:
        return self.values[:, LAYOUT.slices[name]]

    def has(self, name: str) -> bool:
        return bool(self.mask[LAYOUT.slices[name]].all())

    def with_mask(self, mask: np.ndarray, label: str | None = None) -> "Directive":
        mask = np.asarray(mask)
        if mask.shape != self.mask.shape:
            raise DirectiveError(f"mask must have shape {self.mask.shape}, got {mask.shape}")
        return dataclasses.replace(self, mask=self.mask & mask, label=self.label if label is None else label)

    def slice(self, start: int, stop: int) -> "Directive":
        q = None if self.qpos is None else self.qpos[start:stop]
        v = None if self.qvel is None else self.qvel[start:stop]
        return dataclasses.replace(self, values=self.values[start:stop], qpos=q, qvel=v,
                                   first_frame=self.first_frame + start if self.first_frame >= 0 else -1)


def values_from_features(f: MotionFeatures) -> np.ndarray:
    T = f.n_frames
    parts = {
        "root_xy": f.root_pos[:, :2],
        "root_z": f.root_pos[:, 2:3],
        "root_rot": R.quat_to_6d(f.root_rot),
        "root_linvel": f.root_linvel,
        "root_angvel": f.root_angvel,
        "joint_rot": f.joint_rot6d.reshape(T, -1),
        "dof": f.dof,
        "dof_vel": f.dof_vel,
        "local_pos": f.local_pos.reshape(T, -1),
        "global_pos": f.body_pos.reshape(T, -1),
    }
    out = np.zeros((T, LAYOUT.size), dtype=np.float32)
    for name, sl in LAYOUT.slices.items():
        out[:, sl] = parts[name]
    return out


def _xy_columns() -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Column indices of the world-frame (x, y) pairs in a directive step: points (the root's and
    every body's position), which turn about a pivot and move, and vectors (root velocities, the
    two columns of the 6D orientation), which only turn."""
    sl = LAYOUT.slices
    points = [sl["root_xy"].start] + [sl["global_pos"].start + 3 * b for b in range(N_BODIES)]
    vectors = [sl["root_linvel"].start, sl["root_angvel"].start, sl["root_rot"].start, sl["root_rot"].start + 3]
    p, v = np.array(points), np.array(vectors)
    return p, p + 1, v, v + 1


_PX, _PY, _VX, _VY = _xy_columns()


def transform_values(values: np.ndarray, yaw: float, pivot_xy, translation_xy, out: np.ndarray | None = None
                     ) -> np.ndarray:
    """Rotate world-frame directive values about the vertical through pivot, then translate.
    Local channels (joint rotations, hinge angles, q^l) are invariant and left untouched.
    Written as column gathers: a reset transforms a whole 300-step episode (0.3 ms as matrix
    products over reshaped slices, a third of a reset's cost). `out` may be `values` itself."""
    c, s = np.float32(np.cos(yaw)), np.float32(np.sin(yaw))
    if out is None:
        out = values.copy()
    elif out is not values:
        np.copyto(out, values)
    px, py = np.float32(pivot_xy[0]), np.float32(pivot_xy[1])
    x, y = values[:, _PX] - px, values[:, _PY] - py
    out[:, _PX] = c * x - s * y + (px + np.float32(translation_xy[0]))
    out[:, _PY] = s * x + c * y + (py + np.float32(translation_xy[1]))
    x, y = values[:, _VX], values[:, _VY]
    out[:, _VX] = c * x - s * y
    out[:, _VY] = s * x + c * y
    return out


def placement(yaw: float, pivot_xy) -> np.ndarray:
    """(cos, sin, pivot x, pivot y) float32: a turn by yaw about the vertical through pivot, as
    place_values and place_rows take it."""
    return np.array([np.cos(yaw), np.sin(yaw), pivot_xy[0], pivot_xy[1]], np.float32)


def place_values(out: np.ndarray, values: np.ndarray, place: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """out = transform_values(values, yaw, pivot_xy, (0, 0)) zeroed where the mask is False, in one
    compiled pass (a reset places a whole 300-step episode this way); place = placement(yaw,
    pivot_xy). `out` may be `values`."""
    kernels.place_directive(out, values, place[0], place[1], place[2], place[3], _PX, _PY, _VX, _VY, mask)
    return out


def place_rows(values: np.ndarray, table: np.ndarray, slots: np.ndarray, places: np.ndarray, mask: np.ndarray,
               written: np.ndarray, upto: np.ndarray) -> None:
    """In place, for each humanoid i with slots[i] >= 0: rows written[i] .. upto[i] of values[i]
    (N, T, D) become place_values of entry table[slots[i]] by places[i] under mask[i], past the
    entry's end its last row held; written[i] moves up to upto[i]. The same numbers place_values
    writes, a few rows at a time: an episode's rows are placed as its window reaches them."""
    kernels.place_rows(values, table, slots, places, mask, written, upto, _PX, _PY, _VX, _VY)


def transform_qvel(qvel: np.ndarray, yaw: float) -> np.ndarray:
    """Only the world-frame root velocity turns; the free joint's angular velocity is body-frame."""
    qvel = np.asarray(qvel, np.float64)
    out = np.empty_like(qvel)
    kernels.turn_qvel_into(out, qvel, float(np.cos(yaw)), float(np.sin(yaw)))
    return out


def transform_qpos(qpos: np.ndarray, yaw: float, pivot_xy, translation_xy) -> np.ndarray:
    """The same in-plane transform for MuJoCo qpos rows (root position and wxyz orientation): the
    yaw quaternion (cos(yaw/2), 0, 0, sin(yaw/2)) times each orientation."""
    qpos = np.asarray(qpos, np.float64)
    out = np.empty_like(qpos)
    kernels.turn_qpos_into(out, qpos, float(np.cos(yaw)), float(np.sin(yaw)), float(np.cos(0.5 * yaw)),
                           float(np.sin(0.5 * yaw)), float(pivot_xy[0]), float(pivot_xy[1]), float(translation_xy[0]),
                           float(translation_xy[1]))
    return out


def from_features(f: MotionFeatures, mask: np.ndarray | None = None, label: str = "",
                  first_frame: int = -1) -> Directive:
    """`first_frame`: the clip frame `f` starts at, where `f` is a clip's own frames (Directive.first_frame)."""
    full = LAYOUT.channel_mask("root", "theta", "local", "global")
    return Directive(values_from_features(f), full if mask is None else np.asarray(mask), f.fps, label, f.qpos, f.qvel,
                     first_frame=first_frame)


def concatenate(parts: list[Directive], label: str = "") -> Directive:
    if not parts:
        raise DirectiveError("cannot concatenate an empty list of directives")
    masks = {p.mask.tobytes() for p in parts}
    if len(masks) != 1:
        raise DirectiveError("directives to concatenate must share one mask")
    fps = {p.fps for p in parts}
    if len(fps) != 1:
        raise DirectiveError(f"directives to concatenate must share one frame rate, got {sorted(fps)}")
    full = all(p.qpos is not None for p in parts)
    qpos = np.concatenate([p.qpos for p in parts]) if full else None
    qvel = np.concatenate([p.qvel for p in parts]) if full else None
    return Directive(np.concatenate([p.values for p in parts]), parts[0].mask, parts[0].fps, label, qpos, qvel)
