"""Versioned .npz files with clear errors: the one place that reads and writes planner files.

Every file carries `kind` (what it holds) and `format_version`; a reader names the file and the
offending field when the kind, the version or a field is wrong, or when the file is unreadable.
"""
from __future__ import annotations

import json
import os
import tempfile
import zipfile
import zlib
from pathlib import Path
from typing import Any, Collection, Mapping

import numpy as np


class PlannerFileError(ValueError):
    """A planner .npz file is missing, corrupt, of another kind or version, or lacks a field."""


def save_npz(path: str | os.PathLike, kind: str, version: int,
             arrays: Mapping[str, Any]) -> Path:
    """Write `arrays` plus kind/version atomically (a crash never leaves a half-written file)."""
    path = Path(path)
    reserved = {"kind", "format_version"} & set(arrays)
    if reserved:
        raise ValueError(f"field names {sorted(reserved)} are reserved")
    payload = {name: np.asarray(value) for name, value in arrays.items()}
    payload["kind"] = np.array(kind)
    payload["format_version"] = np.array(version, dtype=np.int64)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.name, suffix=".tmp")
    try:
        # Writing through a file object stops numpy from appending '.npz' to the name.
        with os.fdopen(fd, "wb") as f:
            np.savez(f, **payload)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def load_npz(path: str | os.PathLike, kind: str, versions: Collection[int],
             required: Collection[str]) -> dict[str, np.ndarray]:
    """Read every array of a `kind` file, checking its version and that `required` are present."""
    path = Path(path)
    if not path.is_file():
        raise PlannerFileError(f"{path}: no such file")
    try:
        # Our own file handle: np.load leaks its handle when the zip directory is unreadable.
        with open(path, "rb") as f, np.load(f, allow_pickle=False) as npz:
            data = {name: npz[name] for name in npz.files}
    except (zipfile.BadZipFile, zlib.error, EOFError, OSError, ValueError, KeyError,
            TypeError, AttributeError) as exc:  # the last two: a plain .npy, not an archive
        raise PlannerFileError(f"{path}: not a readable .npz file (truncated or corrupt?): "
                               f"{type(exc).__name__}: {exc}") from exc
    for field in ("kind", "format_version"):
        if field not in data:
            raise PlannerFileError(f"{path}: missing field '{field}' (not a planner {kind} file)")
    if str(data["kind"]) != kind:
        raise PlannerFileError(f"{path}: field 'kind' is '{data['kind']}', expected '{kind}'")
    version = int(data["format_version"])
    if version not in versions:
        raise PlannerFileError(f"{path}: field 'format_version' is {version}; this code reads "
                               f"{kind} files of version {sorted(versions)}")
    missing = [name for name in required if name not in data]
    if missing:
        raise PlannerFileError(f"{path}: missing field '{missing[0]}'"
                               + (f" (and {missing[1:]})" if len(missing) > 1 else ""))
    return data


def json_field(value: Any) -> np.ndarray:
    """A JSON document as a 0-d string array: config dicts and name lists without pickle."""
    return np.array(json.dumps(value))


def read_json_field(data: Mapping[str, np.ndarray], name: str, path: str | os.PathLike) -> Any:
    try:
        return json.loads(str(data[name]))
    except json.JSONDecodeError as exc:
        raise PlannerFileError(f"{path}: field '{name}' is not valid JSON: {exc}") from exc
