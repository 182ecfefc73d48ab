"""Configuration is data: nested frozen dataclasses, read from YAML with errors that name the
file, line and field."""
from __future__ import annotations

import dataclasses
import types
import typing
from pathlib import Path

import yaml


class ConfigError(ValueError):
    pass


def _line_of(node: yaml.Node | None, key: str) -> int | None:
    if isinstance(node, yaml.MappingNode):
        for k, _ in node.value:
            if k.value == key:
                return k.start_mark.line + 1
    return None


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
        line = _line_of(node, key)
        loc = f"{where}:{line}" if line else where
        if key not in names:
            raise ConfigError(f"{loc}: unknown field '{field_path}'; known fields: {sorted(names)}")
        typ = hints[key]
        if dataclasses.is_dataclass(typ):
            kwargs[key] = build(typ, value, where, _child(node, key), field_path)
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


def load(cls, path: str | Path):
    path = Path(path)
    try:
        text = path.read_text()
        node = yaml.compose(text)
        data = yaml.safe_load(text)
    except FileNotFoundError:
        raise ConfigError(f"{path}: no such config file") from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        loc = f"{path}:{mark.line + 1}:{mark.column + 1}" if mark else str(path)
        raise ConfigError(f"{loc}: malformed YAML: {getattr(exc, 'problem', exc)}") from None
    return build(cls, data, str(path), node)


def to_dict(obj) -> dict:
    return dataclasses.asdict(obj)
