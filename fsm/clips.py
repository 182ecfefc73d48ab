"""Motion clip names: the dataset's file stems, and their short aliases; mask preset names.

`RL_Avatar_Atk_SlashRight_Motion` may be written `Atk_SlashRight` in a machine.
"""
from __future__ import annotations

from pathlib import Path

from mhc_core.paths import DATASET_NAME, data_dir  # one place decides where the data lives

_PREFIX, _SUFFIX = "RL_Avatar_", "_Motion"


def dataset_dir() -> Path:
    return data_dir() / DATASET_NAME


def clip_names(directory: Path | None = None) -> frozenset[str]:
    """Stems of the dataset's .npy clips; empty when the dataset is not there."""
    directory = dataset_dir() if directory is None else Path(directory)
    return frozenset(p.stem for p in directory.glob("*.npy"))


def mask_names() -> frozenset[str] | None:
    """The mask presets a clip's `mask` may name; None where mhc_core's directives are missing."""
    try:
        from mhc_core.directives.masks import PRESETS
    except ImportError:
        return None
    return frozenset(PRESETS)


def short_name(clip: str) -> str:
    if clip.startswith(_PREFIX) and clip.endswith(_SUFFIX):
        return clip[len(_PREFIX): -len(_SUFFIX)]
    return clip


def resolve_clip(name: str, clips: frozenset[str]) -> str | None:
    """The full clip name for `name` (full or short), or None when there is no such clip."""
    if name in clips:
        return name
    full = f"{_PREFIX}{name}{_SUFFIX}"
    return full if full in clips else None
