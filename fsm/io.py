"""Loading (with full validation) and saving machines.

`load(dump(m)) == m` for every valid machine: dump writes every field the model has, in
the YAML form the loader reads. The planner writes its machines with `dump`.
"""
from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from .compiler import Catalog
from .diagnostics import FSMValidationError
from .loader import read_machine, read_machine_file
from .model import Directive, Log, Machine, Start, State
from .validate import validate


def load(text: str, file: str = "<string>", base_dir: Path | None = None,
         catalog: Catalog = Catalog()) -> Machine:
    """A machine from YAML text; raises FSMValidationError listing every problem."""
    machine, diagnostics = read_machine(text, file, Path(base_dir) if base_dir else None)
    return _checked(machine, diagnostics, catalog)


def load_file(path: str | Path, catalog: Catalog = Catalog()) -> Machine:
    machine, diagnostics = read_machine_file(Path(path))
    return _checked(machine, diagnostics, catalog)


def _checked(machine: Machine | None, diagnostics: list, catalog: Catalog) -> Machine:
    if machine is not None:
        diagnostics = diagnostics + validate(machine, catalog)
    if diagnostics or machine is None:
        raise FSMValidationError(diagnostics)
    return machine


class _Dumper(yaml.SafeDumper):
    """Quotes strings that are not plain names, so expressions read as such and never wrap."""


def _represent_str(dumper: yaml.SafeDumper, text: str) -> yaml.ScalarNode:
    if _PLAIN_NAME.fullmatch(text):  # PyYAML still quotes names like True, yes or null
        return yaml.SafeDumper.represent_str(dumper, text)
    return dumper.represent_scalar("tag:yaml.org,2002:str", text, style='"')


_PLAIN_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_.]*")
_Dumper.add_representer(str, _represent_str)


def dump(machine: Machine) -> str:
    return yaml.dump(to_data(machine), Dumper=_Dumper, sort_keys=False,
                     default_flow_style=None, width=float("inf"), allow_unicode=True)


def save(machine: Machine, path: str | Path) -> None:
    Path(path).write_text(dump(machine))


def to_data(machine: Machine) -> dict[str, Any]:
    """The machine as plain YAML data (the inverse of the loader's builder)."""
    data: dict[str, Any] = {"name": machine.name}
    if machine.description:
        data["description"] = machine.description
    data["tick"] = machine.tick
    data["timeout"] = machine.timeout
    for kind in ("parameters", "variables"):
        values = getattr(machine, kind)
        if values:
            data[kind] = {k: _value(v) for k, v in values.items()}
    if machine.start != Start():
        data["start"] = {"position": _value(machine.start.position),
                         "heading": _value(machine.start.heading)}
        if machine.start.pose is not None:
            data["start"]["pose"] = machine.start.pose
    data["initial"] = machine.initial
    data["states"] = {name: _state(state) for name, state in machine.states.items()}
    return data


def _state(state: State) -> dict[str, Any]:
    out: dict[str, Any] = {}
    if state.description:
        out["description"] = state.description
    if state.directive is not None:
        out["directive"] = _directive(state.directive)
    if state.machine_file is not None:
        out["machine"] = state.machine_file
    elif state.machine is not None:
        out["machine"] = to_data(state.machine)
    if state.arguments:
        out["with"] = {k: _value(v) for k, v in state.arguments.items()}
    for kind in ("on_entry", "on_exit"):
        actions = getattr(state, kind)
        if actions:
            out[kind] = [_action(a) for a in actions]
    if state.transitions:
        out["transitions"] = [{"to": t.to, "guard": t.guard} for t in state.transitions]
    if state.timeout is not None:
        out["timeout"] = state.timeout
    if state.on_timeout is not None:
        out["on_timeout"] = state.on_timeout
    if state.final:
        out["final"] = True
    if state.success:
        out["success"] = True
    return out


def _directive(directive: Directive) -> dict[str, Any] | str:
    if not directive.args:
        return directive.builder  # the short form: `directive: idle`
    return {directive.builder: {k: _directive(v) if isinstance(v, Directive) else _value(v)
                                for k, v in directive.args.items()}}


def _action(action: Any) -> dict[str, Any]:
    if isinstance(action, Log):
        return {"log": action.message}
    return {"set": {k: _value(v) for k, v in action.values.items()}}


def _value(value: Any) -> Any:
    """Plain YAML scalars and lists (numpy values, e.g. from the planner, included)."""
    if isinstance(value, (np.ndarray, list, tuple)):
        return [_value(v) for v in value]
    if isinstance(value, np.generic):
        return value.item()
    return value
