"""Configuration is data: nested frozen dataclasses, read from YAML with errors that name the
file, line and field.

A config file may start from another: a top-level `extends: other.yaml` (a path relative to the
file) takes that file's settings, and the file's own keys change them. Mappings merge key by key,
so an entry of a base's mapping (one of distill.clip_teachers) can be changed but not removed (null
replaces the whole field); anything else (a list, a number, a string) replaces the base's value.
"""
from __future__ import annotations

import dataclasses
import io
import types
import typing
from pathlib import Path

import yaml


class ConfigError(ValueError):
    pass


EXTENDS = "extends"


def _location(node: yaml.Node | None, key: str, where: str) -> str:
    """'file:line' of `key` in mapping `node` (the file it was read from: a base config's own), else `where`."""
    if isinstance(node, yaml.MappingNode):
        for k, _ in node.value:
            if k.value == key:
                return f"{k.start_mark.name}:{k.start_mark.line + 1}"
    return where


def _child(node, key):
    if isinstance(node, yaml.MappingNode):
        for k, v in node.value:
            if k.value == key:
                return v
    return None


def build(cls, data: dict, where: str = "<config>", node: yaml.Node | None = None, prefix: str = ""):
    """Instantiate dataclass `cls` from a dict, recursively; unknown or mistyped fields are errors."""
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise ConfigError(f"{where}: '{prefix or 'top level'}' must be a mapping, got {type(data).__name__}")
    hints = typing.get_type_hints(cls)
    names = {f.name for f in dataclasses.fields(cls)}
    kwargs = {}
    for key, value in data.items():
        field_path = f"{prefix}.{key}" if prefix else key
        loc = _location(node, key, where)
        if key not in names:
            raise ConfigError(f"{loc}: unknown field '{field_path}'; known fields: {sorted(names)}")
        typ = hints[key]
        if dataclasses.is_dataclass(typ):  # errors about the whole field name where it was given
            kwargs[key] = build(typ, value, loc, _child(node, key), field_path)
            continue
        try:
            kwargs[key] = _coerce(typ, value)
        except (TypeError, ValueError) as exc:
            raise ConfigError(f"{loc}: field '{field_path}': {exc}") from None
    try:
        return cls(**kwargs)
    except (TypeError, ValueError) as exc:
        raise ConfigError(f"{where}: '{prefix or cls.__name__}': {exc}") from None


def _coerce(typ, value):
    origin = typing.get_origin(typ)
    if origin is tuple:
        if value is None:
            return None
        if not isinstance(value, (list, tuple)):
            raise TypeError(f"expected a list, got {value!r}")
        args = typing.get_args(typ)
        inner = args[0] if args else object
        return tuple(_coerce(inner, v) for v in value)
    if origin is dict:
        if value is None:
            return None
        if not isinstance(value, dict):
            raise TypeError(f"expected a mapping, got {value!r}")
        key_t, val_t = typing.get_args(typ) or (object, object)
        return {_coerce(key_t, k): _coerce(val_t, v) for k, v in value.items()}
    if origin is typing.Union or origin is types.UnionType:
        args = [a for a in typing.get_args(typ) if a is not type(None)]
        return None if value is None else _coerce(args[0], value)
    if typ is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise TypeError(f"expected a number, got {value!r}")
        return float(value)
    if typ is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise TypeError(f"expected an integer, got {value!r}")
        return value
    if typ is bool:
        if not isinstance(value, bool):
            raise TypeError(f"expected true/false, got {value!r}")
        return value
    if typ is str:
        if not isinstance(value, str):
            raise TypeError(f"expected a string, got {value!r}")
        return value
    return value


def _read(path: Path) -> tuple[object, yaml.Node | None]:
    """(data, node) of one YAML file; the node's marks carry the file's name."""
    try:
        stream = io.StringIO(path.read_text())
        stream.name = str(path)
        loader = yaml.SafeLoader(stream)  # one parse for both: safe_load is get_single_node + construct_document
        try:
            node = loader.get_single_node()
            data = None if node is None else loader.construct_document(node)
        finally:
            loader.dispose()
    except FileNotFoundError:
        raise ConfigError(f"{path}: no such config file") from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        loc = f"{path}:{mark.line + 1}:{mark.column + 1}" if mark else str(path)
        raise ConfigError(f"{loc}: malformed YAML: {getattr(exc, 'problem', exc)}") from None
    return data, node


def _merge(base, base_node, data, node):
    """`data` over `base` (mappings key by key, anything else replaced), and their nodes alike."""
    if not (isinstance(base, dict) and isinstance(data, dict)):
        return data, node
    merged = dict(base)
    pairs = {k.value: (k, v) for k, v in base_node.value} if isinstance(base_node, yaml.MappingNode) else {}
    own = {k.value: (k, v) for k, v in node.value} if isinstance(node, yaml.MappingNode) else {}
    for key, value in data.items():
        k, v = own.get(key, (None, None))
        if key in merged:
            merged[key], v = _merge(merged[key], pairs.get(key, (None, None))[1], value, v)
        else:
            merged[key] = value
        if k is not None:
            pairs[key] = (k, v)
    return merged, yaml.MappingNode("tag:yaml.org,2002:map", list(pairs.values()))


def _resolve(path: Path, chain: tuple[Path, ...] = ()) -> tuple[object, yaml.Node | None]:
    """A config file's data and node with its `extends` chain merged in."""
    data, node = _read(path)
    if not (isinstance(data, dict) and EXTENDS in data):
        return data, node
    where = _location(node, EXTENDS, str(path))
    ref = data.pop(EXTENDS)
    if not isinstance(ref, str) or not ref:
        raise ConfigError(f"{where}: '{EXTENDS}' must name a config file, got {ref!r}")
    base_path = path.parent / ref
    here = chain + (path.resolve(),)
    if base_path.resolve() in here:
        cycle = " -> ".join(str(p) for p in here + (base_path.resolve(),))
        raise ConfigError(f"{where}: '{EXTENDS}' makes a cycle: {cycle}")
    if not base_path.is_file():
        raise ConfigError(f"{where}: '{EXTENDS}': no such config file {base_path}")
    base, base_node = _resolve(base_path, here)
    if not isinstance(base, dict | None):
        raise ConfigError(f"{base_path}: a config extended by {path} must be a mapping, got {type(base).__name__}")
    node.value = [(k, v) for k, v in node.value if k.value != EXTENDS]
    return _merge(base, base_node, data, node)


def load(cls, path: str | Path):
    path = Path(path)
    data, node = _resolve(path)
    return build(cls, data, str(path), node)


def to_dict(obj) -> dict:
    return dataclasses.asdict(obj)
