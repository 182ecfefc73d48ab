"""Directives written as data: {builder: {argument: value}}, nested for `combine`.

    joystick: {velocity: 1.0, heading: 0.5}
    combine: {upper: {clip: {name: Atk_SlashRight}}, lower: {joystick: {velocity: 0.5}}}
"""
from __future__ import annotations

import inspect
from typing import Any, Mapping

import yaml

from mhc_core.directives.directive import Directive, DirectiveError


def parse_spec(text: str) -> Any:
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        raise DirectiveError(f"directive spec is not valid YAML{where}: {getattr(exc, 'problem', exc)}") from None


def build_directive(spec: Any, registry: Mapping[str, Any], path: str = "directive") -> Directive:
    if isinstance(spec, str):
        spec = {spec: {}}
    if not isinstance(spec, Mapping) or len(spec) != 1:
        raise DirectiveError(f"{path}: expected one builder name mapped to its arguments, got {spec!r}")
    (name, args), = spec.items()
    if name not in registry:
        raise DirectiveError(f"{path}: unknown directive '{name}'; known: {sorted(registry)}")
    args = args or {}
    if not isinstance(args, Mapping):
        raise DirectiveError(f"{path}.{name}: arguments must be a mapping, got {args!r}")
    builder = registry[name]
    params = inspect.signature(builder).parameters
    unknown = [k for k in args if k not in params]
    if unknown:
        raise DirectiveError(f"{path}.{name}: unknown argument(s) {unknown}; accepted: {list(params)}")
    kwargs = {k: build_directive(v, registry, f"{path}.{name}.{k}") if k in ("upper", "lower") else v
              for k, v in args.items()}
    try:
        return builder(**kwargs)
    except DirectiveError as exc:
        raise DirectiveError(f"{path}.{name}: {exc}") from None
