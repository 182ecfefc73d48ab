"""A time-indexed teacher for one clip: a controller plus an action offset per clip frame.

The offsets come from the sampling search (training/sampling_search.py), which found them around
the controller from the clip's first pose; a DAgger run (distill.trajectory_teachers) labels a
student's states on that clip, under its full directive, with the controller's action mean plus
the offset of the clip frame the directive is at. The controller's feedback acts beneath the
offsets, so a state near the found trajectory is labelled with what brought the search along it.
Stored as one .npz (a few tens of kB): the clip, the controller's checkpoint path, the offsets, and
what the search measured.
"""
from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from mhc_core.training.checkpoint import CheckpointError

FORMAT = "mhc-trajectory-teacher-1"


@dataclass(frozen=True)
class TrajectoryTeacher:
    clip: str
    checkpoint: str  # the controller the offsets are added to (a path, relative to the working directory)
    offsets: np.ndarray  # (frames, actions) float32: row k added at the step the directive is at frame k
    meta: dict = field(default_factory=dict)  # the search's settings and measurements
    # the controller file's digest when the offsets were found: offsets around another controller
    # (a checkpoint replaced at the same path) mean nothing
    checkpoint_sha256: str = ""

    def __post_init__(self):
        offsets = np.asarray(self.offsets)
        if offsets.ndim != 2 or len(offsets) == 0:
            raise ValueError(f"trajectory teacher for '{self.clip}': offsets must be (frames, actions), got {offsets.shape}")
        if not np.isfinite(offsets).all():
            raise ValueError(f"trajectory teacher for '{self.clip}': offsets hold NaN or infinity")

    def check_controller(self, source: str | Path = "") -> None:
        """Raise CheckpointError unless the controller file is the one the offsets were found around."""
        path = Path(self.checkpoint)
        if not path.is_file():
            raise CheckpointError(f"{source}: its controller {path} is missing")
        if self.checkpoint_sha256 and file_sha256(path) != self.checkpoint_sha256:
            raise CheckpointError(f"{source}: its controller {path} changed since the search (sha256 differs): "
                                  "search again around the new one (bench/sampling_search.py)")

    def offsets_at(self, frames: np.ndarray) -> np.ndarray:
        """(N, actions) the offsets of clip frames `frames` (zero outside the found sequence)."""
        frames = np.asarray(frames)
        inside = (frames >= 0) & (frames < len(self.offsets))
        out = np.zeros((len(frames), self.offsets.shape[1]), np.float32)
        out[inside] = self.offsets[frames[inside]]
        return out

    def save(self, path: str | Path) -> Path:
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        with path.open("wb") as fh:  # np.savez would append .npz to a name without it
            np.savez(fh, format=FORMAT, clip=self.clip, checkpoint=self.checkpoint,
                     offsets=np.asarray(self.offsets, np.float32), meta=json.dumps(self.meta),
                     checkpoint_sha256=self.checkpoint_sha256)
        return path

    @classmethod
    def load(cls, path: str | Path) -> "TrajectoryTeacher":
        path = Path(path)
        if not path.is_file():
            raise CheckpointError(f"{path}: no trajectory teacher there (made by bench/sampling_search.py)")
        try:
            with np.load(path, allow_pickle=False) as z:
                if str(z["format"]) != FORMAT:
                    raise CheckpointError(f"{path}: format '{z['format']}', expected '{FORMAT}'")
                return cls(str(z["clip"]), str(z["checkpoint"]), z["offsets"].astype(np.float32),
                           json.loads(str(z["meta"])), str(z["checkpoint_sha256"]))
        except CheckpointError:
            raise
        except (KeyError, ValueError, OSError, json.JSONDecodeError) as exc:
            raise CheckpointError(f"{path}: not a readable trajectory teacher ({type(exc).__name__}: {exc})") from None


def file_sha256(path: str | Path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()
