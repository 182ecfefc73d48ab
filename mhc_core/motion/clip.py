"""Reading one clip file (ASE/poselib `SkeletonMotion` saved with np.save) with numpy alone."""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from mhc_core.skeleton import BODY_NAMES, N_BODIES


class ClipFormatError(ValueError):
    """A clip file is not the expected SkeletonMotion dict; the message names file and field."""


@dataclass(frozen=True)
class Clip:
    name: str  # file stem, e.g. RL_Avatar_WalkForward01_Motion
    fps: float
    root_pos: np.ndarray  # (T, 3)
    local_rot: np.ndarray  # (T, 17, 4) xyzw, body relative to parent (root: world)
    offsets: np.ndarray  # (17, 3) body position in the parent frame
    parents: np.ndarray  # (17,) parent index, -1 for the root

    @property
    def n_frames(self) -> int:
        return len(self.root_pos)

    @property
    def duration(self) -> float:
        return (self.n_frames - 1) / self.fps


def short_name(name: str) -> str:
    """RL_Avatar_Atk_SlashRight_Motion -> Atk_SlashRight."""
    if name.startswith("RL_Avatar_"):
        name = name[len("RL_Avatar_"):]
    if name.endswith("_Motion"):
        name = name[: -len("_Motion")]
    return name


def _field(d: dict, path: Path, *keys: str):
    node = d
    for i, k in enumerate(keys):
        if not isinstance(node, dict) or k not in node:
            raise ClipFormatError(f"{path}: missing field '{'.'.join(keys[: i + 1])}'")
        node = node[k]
    return node


def _array(d: dict, path: Path, shape_tail: tuple, *keys: str) -> np.ndarray:
    arr = np.asarray(_field(d, path, *keys), dtype=np.float64)
    field = ".".join(keys)
    if arr.shape[1:] != shape_tail or arr.ndim != len(shape_tail) + 1:
        raise ClipFormatError(f"{path}: field '{field}' has shape {arr.shape}, expected (T, {', '.join(map(str, shape_tail))})")
    if not np.all(np.isfinite(arr)):
        raise ClipFormatError(f"{path}: field '{field}' contains NaN or infinite values")
    return arr


def load_clip(path: str | Path) -> Clip:
    path = Path(path)
    try:
        raw = np.load(path, allow_pickle=True)
        d = raw.item() if raw.dtype == object else None
    except Exception as exc:  # corrupt or not a numpy file
        raise ClipFormatError(f"{path}: cannot be read as a numpy clip file ({exc})") from exc
    if not isinstance(d, dict):
        raise ClipFormatError(f"{path}: expected a pickled dict (SkeletonMotion), got {type(d).__name__}")
    names = list(_field(d, path, "skeleton_tree", "node_names"))
    if tuple(names) != BODY_NAMES:
        raise ClipFormatError(f"{path}: field 'skeleton_tree.node_names' is {names}, expected the 17 sword-and-shield bodies {list(BODY_NAMES)}")
    if not _field(d, path, "is_local"):
        raise ClipFormatError(f"{path}: field 'is_local' is False; only local rotations are supported")
    rot = _array(d, path, (N_BODIES, 4), "rotation", "arr")
    root = _array(d, path, (3,), "root_translation", "arr")
    if len(rot) != len(root) or len(rot) < 2:
        raise ClipFormatError(f"{path}: 'rotation.arr' has {len(rot)} frames and 'root_translation.arr' {len(root)}")
    offsets = np.asarray(_field(d, path, "skeleton_tree", "local_translation", "arr"), dtype=np.float64)
    parents = np.asarray(_field(d, path, "skeleton_tree", "parent_indices", "arr"), dtype=np.int64)
    fps = float(_field(d, path, "fps"))
    if not (fps > 0 and np.isfinite(fps)):
        raise ClipFormatError(f"{path}: field 'fps' is {fps}")
    rot = rot / np.linalg.norm(rot, axis=-1, keepdims=True)
    return Clip(path.stem, fps, root, rot, offsets, parents)
