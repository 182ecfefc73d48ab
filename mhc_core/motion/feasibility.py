"""Whether a clip's motion is one a physical body can make, as far as gravity says: nothing pulls
a humanoid toward the ground, so its centre of mass (CoM) can fall no faster than free fall.

Mocap does not always keep to that. Where a clip's CoM drops faster, a simulated humanoid lags it,
by at least how far the clip's CoM drops below a body falling freely from the same height and
speed, unless it starts down earlier than the clip. The Stage-1 clip check fails a frame where a
body is 1 m off (evaluation/metrics.py): such a lag of the CoM, with the swing of the limbs and the
sword that comes with it, costs frames. Measured on the converted qpos with MuJoCo's own masses
(mj_comPos), not the bodies' origins.
"""
from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

G = 9.81  # m/s^2


def com_heights(model: mujoco.MjModel, qpos: np.ndarray) -> np.ndarray:
    """(T,) the height of the whole body's centre of mass in each frame of qpos (T, nq)."""
    data = mujoco.MjData(model)
    out = np.empty(len(qpos))
    for t, q in enumerate(qpos):
        data.qpos[:] = q
        mujoco.mj_kinematics(model, data)
        mujoco.mj_comPos(model, data)
        out[t] = data.subtree_com[0, 2]  # the world body's subtree: every body, the world massless
    return out


def vertical_acceleration(z: np.ndarray, fps: float, window: int = 3) -> np.ndarray:
    """(T,) the second difference of z (m/s^2), averaged over `window` frames (a double difference
    of 30 Hz mocap is noisy: one frame's marker jitter of a millimetre is 1.8 m/s^2); the first
    and last frames repeat their neighbours'."""
    if len(z) < 3:
        return np.zeros(len(z))
    acc = np.diff(z, 2) * fps ** 2
    if window > 1:
        acc = np.convolve(acc, np.ones(window) / window, mode="same")
    return np.concatenate([acc[:1], acc, acc[-1:]])


def free_fall_from(z: np.ndarray, fps: float, start: int, n: int) -> np.ndarray:
    """(n,) the heights of a body falling freely from z[start] at z's vertical speed there (a
    central difference, no smoothing), from frame `start` on."""
    v0 = (z[start + 1] - z[start - 1]) * fps / 2
    t = np.arange(n) / fps
    return z[start] + v0 * t - 0.5 * G * t ** 2


def free_fall_gap(z: np.ndarray, fps: float) -> tuple[float, int, int]:
    """The most (m) the CoM heights z (T,) drop below a free fall from some frame
    (free_fall_from), before they are back above its path: (gap, that frame, the frame of the gap)."""
    best = (0.0, 0, 0)
    for s in range(1, len(z) - 1):
        gap = free_fall_from(z, fps, s, len(z) - s) - z[s:]
        behind = np.flatnonzero(gap[1:] < 0)
        end = behind[0] + 1 if len(behind) else len(gap)
        k = int(gap[:end].argmax())
        if gap[k] > best[0]:
            best = (float(gap[k]), s, s + k)
    return best


@dataclass(frozen=True)
class Feasibility:
    clip: str
    frames: int
    max_down_acc_g: float  # the largest downward CoM acceleration, in g (1.0: free fall), smoothed
    free_fall_gap_m: float  # free_fall_gap: how far the clip's CoM outruns a free fall
    gap_frames: tuple[int, int]  # the free fall's start and the frame of the gap
    tolerance_m: float

    @property
    def feasible(self) -> bool:
        return self.free_fall_gap_m <= self.tolerance_m

    def row(self) -> dict:
        return {"clip": self.clip, "frames": self.frames, "feasible": self.feasible,
                "free_fall_gap_m": round(self.free_fall_gap_m, 3), "gap_frames": list(self.gap_frames),
                "max_down_acc_g": round(self.max_down_acc_g, 2)}


def clip_feasibility(name: str, z: np.ndarray, fps: float, tolerance_m: float = 0.05, window: int = 3) -> Feasibility:
    """Clip `name`'s CoM heights z (T,) against free fall: feasible where they never outrun it by
    more than tolerance_m (mocap jitter and the conversion's residue are a few millimetres)."""
    down = -vertical_acceleration(z, fps, window) / G
    gap, start, worst = free_fall_gap(z, fps)
    return Feasibility(name, len(z), float(down.max()) if len(z) else 0.0, gap, (start, worst), tolerance_m)


def library_feasibility(lib, model: mujoco.MjModel | None = None, tolerance_m: float = 0.05,
                        window: int = 3) -> dict[str, Feasibility]:
    """clip_feasibility of every clip of MotionLibrary `lib`, by clip name (model: the character's
    MuJoCo model, built when not given)."""
    if model is None:
        from mhc_core.sim.character import PhysicsConfig, build_model

        model = build_model(PhysicsConfig())
    return {name: clip_feasibility(name, com_heights(model, feats.qpos), lib.fps, tolerance_m, window)
            for name, feats in zip(lib.names, lib.features)}
