"""YAML text -> Machine, collecting structural problems instead of stopping at the first.

The text is composed (not loaded) so every node keeps its position; duplicate keys, which
PyYAML would silently overwrite, are reported. The JSON Schema (schema.json) checks shapes
and types; the builder then turns whatever is usable into model objects, so the semantic
checks in validate.py can still report their problems in the same run.
"""
from __future__ import annotations

import json
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Any, Iterator

import jsonschema
import yaml

from .diagnostics import Diagnostic, SourceMap, diagnose, field_name, suggestion
from .model import (DEFAULT_TICK, DEFAULT_TIMEOUT, Action, Directive, Log, Machine,
                    SetVariables, Start, State, Transition)
from .expr import type_of_value

SCHEMA_PATH = Path(__file__).with_name("schema.json")
FILE_SUFFIX = ".fsm.yaml"


@lru_cache(maxsize=1)
def schema_validator() -> jsonschema.Draft202012Validator:
    return jsonschema.Draft202012Validator(json.loads(SCHEMA_PATH.read_text()))


@dataclass
class _Reading:
    """State shared while reading one file and the machine files it references."""

    stack: tuple[Path, ...] = ()  # files being read, to catch reference cycles
    cache: dict[Path, tuple[Machine, list[Diagnostic]]] = field(default_factory=dict)


def read_machine(text: str, file: str = "<string>", base_dir: Path | None = None,
                 reading: _Reading | None = None) -> tuple[Machine | None, list[Diagnostic]]:
    """Build a machine from YAML text; never raises on bad content.

    The machine is None when the text is not a YAML mapping at all: there is nothing for
    the semantic checks to look at.
    """
    reading = reading or _Reading()
    data, source, diagnostics = compose(text, file)
    if not isinstance(data, dict):
        if data is not None:
            diagnostics.append(diagnose(source, (), "the file must be a mapping of fields"))
        return None, diagnostics
    diagnostics += schema_diagnostics(data, source)
    builder = _Builder(base_dir or Path.cwd(), reading, diagnostics)
    return builder.machine(data, source, _default_name(file)), diagnostics


def read_machine_file(path: Path, reading: _Reading | None = None
                      ) -> tuple[Machine | None, list[Diagnostic]]:
    reading = reading or _Reading()
    path = Path(path).resolve()
    if path not in reading.cache:
        inner = _Reading(reading.stack + (path,), reading.cache)
        reading.cache[path] = read_machine(path.read_text(), str(path), path.parent, inner)
    return reading.cache[path]


def _default_name(file: str) -> str:
    name = Path(file).name
    return name[: -len(FILE_SUFFIX)] if name.endswith(FILE_SUFFIX) else Path(name).stem or "machine"


# ----------------------------------------------------------------------------- composing

def compose(text: str, file: str) -> tuple[Any, SourceMap, list[Diagnostic]]:
    """Plain data from YAML plus the marks of every node and key."""
    source = SourceMap(file)
    try:
        node = yaml.compose(text, Loader=yaml.SafeLoader)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line, column = (mark.line + 1, mark.column + 1) if mark else (1, 1)
        problem = exc.problem or exc.context or "invalid YAML"
        return None, source, [Diagnostic(file, line, column, "(yaml)", f"YAML error: {problem}")]
    if node is None:
        return None, source, [Diagnostic(file, 1, 1, "(machine)", "the file is empty")]
    diagnostics: list[Diagnostic] = []
    constructor = yaml.SafeLoader("")  # turns scalar nodes into Python values
    return _plain(node, (), source, diagnostics, constructor), source, diagnostics


def _mark(node: yaml.Node) -> tuple[int, int]:
    line, column = node.start_mark.line + 1, node.start_mark.column + 1
    if isinstance(node, yaml.ScalarNode) and node.style in ("'", '"'):
        column += 1  # point at the content, so expression columns add up
    return line, column


def _plain(node: yaml.Node, path: tuple, source: SourceMap, diagnostics: list,
           constructor: yaml.SafeLoader) -> Any:
    source.values[path] = _mark(node)
    if isinstance(node, yaml.MappingNode):
        out: dict[str, Any] = {}
        for key_node, value_node in node.value:
            if not isinstance(key_node, yaml.ScalarNode):
                diagnostics.append(Diagnostic(source.file, *_mark(key_node), field_name(path),
                                              "keys must be plain names"))
                continue
            key = key_node.value  # the text as written: `on:` stays "on", not True
            if key in out:
                first = source.keys[path + (key,)][0]
                message = f"duplicate key '{key}' (first defined on line {first})"
                diagnostics.append(Diagnostic(source.file, *_mark(key_node),
                                              field_name(path + (key,)), message))
                continue
            source.keys[path + (key,)] = _mark(key_node)
            out[key] = _plain(value_node, path + (key,), source, diagnostics, constructor)
        return out
    if isinstance(node, yaml.SequenceNode):
        return [_plain(item, path + (i,), source, diagnostics, constructor)
                for i, item in enumerate(node.value)]
    return constructor.construct_object(node)


# ----------------------------------------------------------------------------- schema

def schema_diagnostics(data: Any, source: SourceMap) -> list[Diagnostic]:
    out = []
    for error in schema_validator().iter_errors(data):
        for path, message, at_key in _describe(error):
            out.append(diagnose(source, path, message, at_key=at_key))
    return out


def _describe(error: jsonschema.ValidationError) -> Iterator[tuple[tuple, str, bool]]:
    """Short messages placed on the offending key or value."""
    path = tuple(error.absolute_path)
    if error.validator == "additionalProperties" and isinstance(error.instance, dict):
        known = list(error.schema.get("properties", {}))
        for key in error.instance:
            if key not in known:
                yield path + (key,), f"unknown field '{key}'" + suggestion(key, known), True
    elif error.validator == "pattern":  # only identifiers have patterns
        in_key = "propertyNames" in error.absolute_schema_path
        yield (path + (error.instance,) if in_key else path), \
            f"'{error.instance}' is not a valid name " \
            "(letters, digits and '_', starting with a letter)", in_key
    elif error.validator in ("anyOf", "oneOf") and error.context:
        deepest = max(error.context, key=lambda e: len(e.absolute_path))
        if len(deepest.absolute_path) > len(path):
            yield from _describe(deepest)
        else:
            yield path, f"unexpected value {_show(error.instance)}", False
    elif error.validator == "type":
        yield path, f"expected {_types(error.validator_value)}, got {_show(error.instance)}", False
    else:
        yield path, error.message, False


def _types(value: Any) -> str:
    names = value if isinstance(value, list) else [value]
    return " or ".join({"object": "a mapping", "array": "a list"}.get(n, n) for n in names)


def _show(value: Any) -> str:
    text = repr(value) if isinstance(value, str) else json.dumps(value, default=str)
    return text if len(text) < 40 else text[:37] + "..."


# ----------------------------------------------------------------------------- building

class _Builder:
    """Turns schema-checked (or partly broken) data into model objects, skipping bad parts."""

    def __init__(self, base_dir: Path, reading: _Reading, diagnostics: list[Diagnostic]):
        self.base_dir, self.reading, self.diagnostics = base_dir, reading, diagnostics

    def machine(self, data: dict, source: SourceMap, default_name: str) -> Machine:
        states = _mapping(data.get("states"))
        return Machine(
            name=_string(data.get("name"), default_name),
            initial=_string(data.get("initial"), ""),
            states={name: self.state(name, raw, source) for name, raw in states.items()
                    if isinstance(raw, dict) or raw is None},
            parameters=_literals(data.get("parameters")),
            variables=_literals(data.get("variables")),
            start=_start(data.get("start")),
            tick=_number(data.get("tick"), DEFAULT_TICK),
            timeout=_number(data.get("timeout"), DEFAULT_TIMEOUT),
            description=_string(data.get("description"), ""),
            source=source,
        )

    def state(self, name: str, raw: dict | None, source: SourceMap) -> State:
        raw = raw or {}
        state = State(
            name=name,
            directive=_directive(raw.get("directive")),
            arguments=dict(_mapping(raw.get("with"))),
            on_entry=_actions(raw.get("on_entry")),
            on_exit=_actions(raw.get("on_exit")),
            transitions=_transitions(raw.get("transitions")),
            timeout=_number(raw.get("timeout"), None),
            on_timeout=_string(raw.get("on_timeout"), None),
            final=raw.get("final") is True,
            success=raw.get("success") is True,
            description=_string(raw.get("description"), ""),
        )
        sub = raw.get("machine")
        if isinstance(sub, str):
            state.machine_file = sub
            state.machine = self.referenced(sub, source, ("states", name, "machine"))
        elif isinstance(sub, dict):
            state.machine = self.machine(sub, source.child(("states", name, "machine")), name)
        return state

    def referenced(self, reference: str, source: SourceMap, path: tuple) -> Machine | None:
        file = (self.base_dir / reference).resolve()
        if file in self.reading.stack:
            chain = " -> ".join(p.name for p in (*self.reading.stack, file))
            self.diagnostics.append(diagnose(source, path,
                                             f"machine files include each other: {chain}"))
            return None
        if not file.is_file():
            self.diagnostics.append(diagnose(source, path, f"machine file not found: {file}"))
            return None
        machine, diagnostics = read_machine_file(file, self.reading)
        self.diagnostics.extend(diagnostics)
        return machine


def _mapping(value: Any) -> dict:
    return value if isinstance(value, dict) else {}


def _string(value: Any, default: Any) -> Any:
    return value if isinstance(value, str) else default


def _number(value: Any, default: Any) -> Any:
    numeric = isinstance(value, (int, float)) and not isinstance(value, bool)
    return float(value) if numeric else default


def _literals(value: Any) -> dict[str, Any]:
    return {k: v for k, v in _mapping(value).items() if type_of_value(v) is not None}


def _start(value: Any) -> Start:
    raw = _mapping(value)
    return Start(position=raw.get("position", [0.0, 0.0]), heading=raw.get("heading", 0.0),
                 pose=_string(raw.get("pose"), None))


def _directive(value: Any) -> Directive | None:
    if isinstance(value, str):
        return Directive(value)
    if isinstance(value, dict) and len(value) == 1:
        (builder, args), = value.items()
        args = _mapping(args)
        return Directive(builder, {k: (_directive(v) if isinstance(v, dict) else v)
                                   for k, v in args.items()})
    return None


# Broken list items become harmless placeholders rather than disappearing, so the positions
# of the items after them (and so their diagnostics) stay right.

def _actions(value: Any) -> list[Action]:
    actions: list[Action] = []
    for item in value if isinstance(value, list) else []:
        item = _mapping(item)
        if isinstance(item.get("set"), dict):
            actions.append(SetVariables(dict(item["set"])))
        else:
            actions.append(Log(_string(item.get("log"), "")))
    return actions


def _transitions(value: Any) -> list[Transition]:
    out = []
    for item in value if isinstance(value, list) else []:
        item = _mapping(item)
        guard = item.get("guard", True)
        if isinstance(guard, bool):
            guard = "True" if guard else "False"
        out.append(Transition(_string(item.get("to"), ""), _string(guard, "True")))
    return out
