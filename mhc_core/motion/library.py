"""All clips, their channels precomputed, sampled at any time with interpolation."""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np
import yaml

from mhc_core import paths
from mhc_core import rotations as R
from mhc_core.motion.clip import Clip, load_clip, short_name
from mhc_core.motion.features import MotionFeatures, compute_features
from mhc_core.skeleton import BODY_INDEX, LOWER_BODY, dof_ids


class UnknownClipError(KeyError):
    def __str__(self) -> str:  # KeyError quotes its message; we want it readable
        return str(self.args[0])


@dataclass(frozen=True)
class Motion:
    """A kinematic motion in the canonical form: root trajectory + local rotations at `fps`."""

    fps: float
    root_pos: np.ndarray  # (T, 3)
    local_rot: np.ndarray  # (T, 17, 4), [:, 0] is the root's world rotation

    @property
    def n_frames(self) -> int:
        return len(self.root_pos)

    def transformed(self, yaw: float = 0.0, translation=(0.0, 0.0, 0.0), pivot=None) -> "Motion":
        """Rotate about the vertical axis through `pivot` (default: the first frame's root), then translate."""
        piv = np.array([*self.root_pos[0, :2], 0.0]) if pivot is None else np.asarray(pivot, float)
        q = R.yaw_quat(np.full(self.n_frames, yaw))
        root = R.quat_rotate(q, self.root_pos - piv) + piv + np.asarray(translation, float)
        local = self.local_rot.copy()
        local[:, 0] = R.quat_mul(q, local[:, 0])
        return Motion(self.fps, root, local)

    def slice(self, start: int, stop: int) -> "Motion":
        return Motion(self.fps, self.root_pos[start:stop], self.local_rot[start:stop])


# The clips say 29.94-30.0 fps; the library resamples each to exactly this rate so that frames
# map 1:1 to 30 Hz control steps.
LIBRARY_FPS = 30.0


class MotionLibrary:
    def __init__(self, clips: list[Clip], limits: np.ndarray, fps: float = LIBRARY_FPS):
        if not clips:
            raise ValueError("a motion library needs at least one clip")
        self.source_clips = clips
        self.clips = [_resampled_clip(c, fps) for c in clips]
        self.fps = fps
        self.limits = limits
        self.offsets = clips[0].offsets
        self.parents = clips[0].parents
        self.names = [c.name for c in self.clips]
        self._index = {c.name: i for i, c in enumerate(self.clips)}
        self._index.update({short_name(c.name): i for i, c in enumerate(self.clips)})
        self.features = [self._features(c.root_pos, c.local_rot, c.fps) for c in self.clips]
        self.weights = _dataset_weights(self.names)

    # -- lookup ----------------------------------------------------------------------------
    def index(self, name: str) -> int:
        if name not in self._index:
            close = [n for n in self.names if name.lower() in n.lower()][:5]
            hint = f"; did you mean {close}?" if close else ""
            raise UnknownClipError(f"unknown clip '{name}'{hint} (87 clips: `mhc data check` lists them)")
        return self._index[name]

    def clip(self, name: str) -> Clip:
        return self.clips[self.index(name)]

    def motion(self, name: str) -> Motion:
        c = self.clip(name)
        return Motion(c.fps, c.root_pos, c.local_rot)

    @property
    def n_frames(self) -> int:
        """Frames as stored in the data set (before resampling)."""
        return sum(c.n_frames for c in self.source_clips)

    # -- features --------------------------------------------------------------------------
    def _features(self, root_pos, local_rot, fps) -> MotionFeatures:
        return compute_features(root_pos, local_rot, self.offsets, self.parents, fps, self.limits)

    def features_of(self, motion: Motion) -> MotionFeatures:
        return self._features(motion.root_pos, motion.local_rot, motion.fps)

    # -- sampling --------------------------------------------------------------------------
    def sample(self, name: str, times: np.ndarray, fps: float = 30.0) -> Motion:
        """The clip at arbitrary times (s), clamped to its range: lerp positions, slerp rotations."""
        c = self.clip(name)
        return resample(Motion(c.fps, c.root_pos, c.local_rot), np.asarray(times, float), fps)

    def combine(self, upper: str | Motion, lower: str | Motion) -> Motion:
        """M+: the upper body of one motion on the lower body (and root) of another."""
        up = self.motion(upper) if isinstance(upper, str) else upper
        lo = self.motion(lower) if isinstance(lower, str) else lower
        n = combined_frames(up.n_frames, lo.n_frames)
        local = up.local_rot[:n].copy()
        lower_ids = [BODY_INDEX[b] for b in LOWER_BODY]
        local[:, lower_ids] = lo.local_rot[:n, lower_ids]
        return Motion(lo.fps, lo.root_pos[:n].copy(), local)

    def combine_features(self, upper: str, lower: str, start: int = 0, stop: int | None = None) -> MotionFeatures:
        """features_of(combine(upper, lower).slice(start, stop)) with the hinge angles taken from
        the two clips' own features: local_rot_to_dof works frame by frame and joint by joint, so
        these are its numbers, at a third less of an M+ segment's cost (a bank renewal's)."""
        motion = self.combine(upper, lower).slice(start, stop)
        n = motion.n_frames
        dof = self.features[self.index(upper)].dof[start:start + n].copy()
        lower_dof = dof_ids(LOWER_BODY)
        dof[:, lower_dof] = self.features[self.index(lower)].dof[start:start + n, lower_dof]
        return compute_features(motion.root_pos, motion.local_rot, self.offsets, self.parents, motion.fps, self.limits,
                                dof=dof)

    def required_joint_ranges_deg(self, margin_deg: float = 5.0) -> dict[str, list[float]]:
        """Hinge ranges covering every clip frame, widened by a margin, only where the MJCF's are exceeded."""
        from mhc_core.sim.character import hinge_names

        dof = np.concatenate([f.dof for f in self.features])
        lo, hi = np.rad2deg(dof.min(0)), np.rad2deg(dof.max(0))
        orig = np.rad2deg(self.limits)
        out = {}
        for k, name in enumerate(hinge_names()):
            a, b = min(orig[k, 0], lo[k] - margin_deg), max(orig[k, 1], hi[k] + margin_deg)
            if a < orig[k, 0] or b > orig[k, 1]:
                out[name] = [round(float(max(a, -180.0)), 1), round(float(min(b, 180.0)), 1)]
        return out


def combined_frames(upper_frames: int, lower_frames: int) -> int:
    """The length of an M+ motion (MotionLibrary.combine): as long as the shorter of its two."""
    return min(upper_frames, lower_frames)


def resample(motion: Motion, times: np.ndarray, fps: float) -> Motion:
    t = np.clip(times * motion.fps, 0, motion.n_frames - 1)
    i0 = np.floor(t).astype(int)
    i1 = np.minimum(i0 + 1, motion.n_frames - 1)
    w = t - i0
    root = (1 - w)[:, None] * motion.root_pos[i0] + w[:, None] * motion.root_pos[i1]
    rot = R.slerp(motion.local_rot[i0], motion.local_rot[i1], np.broadcast_to(w[:, None], i0.shape + (motion.local_rot.shape[1],)))
    return Motion(fps, root, rot)


def _resampled_clip(c: Clip, fps: float) -> Clip:
    if c.fps == fps:
        return c
    n = int(np.floor(c.duration * fps + 1e-9)) + 1
    m = resample(Motion(c.fps, c.root_pos, c.local_rot), np.arange(n) / fps, fps)
    return Clip(c.name, fps, m.root_pos, m.local_rot, c.offsets, c.parents)


def _dataset_weights(names: list[str]) -> np.ndarray:
    """ASE's per-clip sampling weights from dataset.yaml; uniform where it is absent."""
    path = paths.dataset_dir() / "dataset.yaml"
    w = np.ones(len(names))
    if path.is_file():
        with open(path) as f:
            table = {Path(m["file"]).stem: float(m["weight"]) for m in yaml.safe_load(f)["motions"]}
        w = np.array([table.get(n, np.mean(list(table.values()))) for n in names])
    return w / w.sum()


@lru_cache(maxsize=2)
def load_library(names: tuple[str, ...] | None = None) -> MotionLibrary:
    """The library of all clips in the data directory (or the named subset), cached per process."""
    from mhc_core.sim.character import original_joint_limits

    files = paths.clip_files()
    if names is not None:
        by_name = {f.stem: f for f in files}
        by_name.update({short_name(f.stem): f for f in files})
        missing = [n for n in names if n not in by_name]
        if missing:
            raise UnknownClipError(f"unknown clip(s) {missing} in {paths.dataset_dir()}")
        files = [by_name[n] for n in names]
    return MotionLibrary([load_clip(f) for f in files], original_joint_limits())
