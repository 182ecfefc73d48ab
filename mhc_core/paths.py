"""Where the motion data lives. Nothing from the data set is ever stored in the repository."""
from __future__ import annotations

import os
from pathlib import Path

DATASET_NAME = "reallusion_sword_shield"
CHARACTER_FILE = "amp_humanoid_sword_shield.xml"
REPO_ROOT = Path(__file__).resolve().parents[1]

HOW_TO_GET = (
    "The Reallusion sword-and-shield clips (noncommercial licence) and the character MJCF are in "
    "the public ASE repository (https://github.com/nv-tlabs/ASE): copy "
    "ase/data/motions/reallusion_sword_shield/*.npy, its dataset_reallusion_sword_shield.yaml and "
    "ase/data/assets/mjcf/amp_humanoid_sword_shield.xml into "
    "<DATA_DIR>/reallusion_sword_shield/, then set MHC_DATA_DIR=<DATA_DIR> "
    "(default: ../shared/datasets next to the repository)."
)


def repo_relative(path: str | Path) -> str | None:
    """`path` relative to the repository root (as configs and reports name files), None outside it."""
    try:
        return str(Path(path).resolve().relative_to(REPO_ROOT))
    except ValueError:
        return None


class DataMissingError(FileNotFoundError):
    """The data directory or a file in it is missing; the message says how to get it."""


def data_dir() -> Path:
    env = os.environ.get("MHC_DATA_DIR")
    if env:
        return Path(env).expanduser().resolve()
    return (REPO_ROOT.parent / "shared" / "datasets").resolve()


def dataset_dir() -> Path:
    path = data_dir() / DATASET_NAME
    if not path.is_dir():
        raise DataMissingError(f"motion data directory not found: {path}\n{HOW_TO_GET}")
    return path


def character_file() -> Path:
    path = dataset_dir() / CHARACTER_FILE
    if not path.is_file():
        raise DataMissingError(f"character file not found: {path}\n{HOW_TO_GET}")
    return path


def clip_files() -> list[Path]:
    files = sorted(dataset_dir().glob("*.npy"))
    if not files:
        raise DataMissingError(f"no clips (*.npy) in {dataset_dir()}\n{HOW_TO_GET}")
    return files
