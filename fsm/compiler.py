"""Machine -> CompiledMachine: every expression compiled and type-checked, every directive
checked against the builders it names.

The same pass serves validation (which reports its diagnostics) and the runner (which
refuses to run a machine that has any), so the two can never disagree.
"""
from __future__ import annotations

import inspect
import re
from dataclasses import dataclass, field
from typing import Any, Mapping, Union

from .clips import resolve_clip, short_name
from .diagnostics import Diagnostic, diagnose, suggestion
from .expr import (BOOL, NUMBER, STANDARD_FUNCTIONS, CompiledExpr, ExprError, FunctionSig,
                   Type, compile_expr, type_of_value)
from .model import NAME_ARGUMENTS, Directive, Log, Machine, State, scope, value_source

_PLACEHOLDER = re.compile(r"\{([^{}]*)\}")  # {expression} inside a log message


@dataclass(frozen=True)
class Catalog:
    """What machines may refer to. None leaves that kind of name unchecked."""

    registry: Mapping[str, Any] | None = None  # directive builder name -> callable
    clips: frozenset[str] | None = None  # full clip names (file stems)
    masks: frozenset[str] | None = None  # mask preset names (a clip's `mask`)
    functions: Mapping[str, FunctionSig] = field(default_factory=lambda: STANDARD_FUNCTIONS)


@dataclass
class CompiledDirective:
    builder: str
    args: dict[str, Any]  # CompiledExpr, CompiledDirective, or a resolved name (str)


@dataclass
class CompiledSet:
    assignments: list[tuple[str, CompiledExpr]]


@dataclass
class CompiledLog:
    parts: list[Union[str, CompiledExpr]]


CompiledAction = Union[CompiledSet, CompiledLog]


@dataclass
class CompiledTransition:
    to: str
    guard: CompiledExpr
    label: str  # the guard as logged and drawn


@dataclass
class CompiledState:
    state: State
    directive: CompiledDirective | None
    transitions: list[CompiledTransition]  # in priority order; a state timeout comes last
    on_entry: list[CompiledAction]
    on_exit: list[CompiledAction]
    arguments: dict[str, CompiledExpr]  # values for the sub-machine's parameters
    machine: "CompiledMachine | None"


@dataclass
class CompiledMachine:
    machine: Machine
    states: dict[str, CompiledState]
    start_position: CompiledExpr | None
    start_heading: CompiledExpr | None


def compile_machine(machine: Machine, catalog: Catalog = Catalog()
                    ) -> tuple[CompiledMachine, list[Diagnostic]]:
    """Compile everything compilable; problems come back as diagnostics, never raised."""
    compiler = _MachineCompiler(machine, catalog)
    return compiler.run(), compiler.diagnostics


def timeout_label(seconds: float) -> str:
    return f"time_in_state >= {seconds:g} (timeout)"


class _MachineCompiler:
    def __init__(self, machine: Machine, catalog: Catalog):
        self.machine, self.catalog = machine, catalog
        self.diagnostics: list[Diagnostic] = []

    def report(self, path: tuple, message: str, **where: Any) -> None:
        self.diagnostics.append(diagnose(self.machine.source, path, message,
                                         default_file=self.machine.name, **where))

    def run(self) -> CompiledMachine:
        start_names = scope(self.machine)
        start = self.machine.start
        return CompiledMachine(
            machine=self.machine,
            states={name: self.state(state) for name, state in self.machine.states.items()},
            start_position=self.expr(start.position, ("start", "position"), start_names,
                                     frozenset({Type.VEC2})),
            start_heading=self.expr(start.heading, ("start", "heading"), start_names, NUMBER),
        )

    # --- expressions
    def expr(self, value: Any, path: tuple, names: Mapping[str, Type],
             expected: frozenset[Type] | None = None, column: int = 1) -> CompiledExpr | None:
        if value is None or isinstance(value, (dict, Directive)):
            self.report(path, "expected a value or an expression")
            return None
        source = value_source(value)
        try:
            compiled = compile_expr(source, names, self.catalog.functions)
        except ExprError as exc:
            # only a string's columns map onto the file; a list's do not
            where = {"expr_column": exc.column + column - 1} if isinstance(value, str) else {}
            self.report(path, exc.message, **where)
            return None
        if expected is not None and compiled.type not in expected:
            wanted = " or ".join(sorted(map(str, expected)))
            self.report(path, f"expected {wanted}, got {compiled.type}: {source}")
            return None
        return compiled

    # --- states
    def state(self, state: State) -> CompiledState:
        path = ("states", state.name)
        names = scope(self.machine, state, guards=False)
        guard_names = scope(self.machine, state, guards=True)
        transitions = []
        for i, t in enumerate(state.transitions):
            guard = self.expr(t.guard, path + ("transitions", i, "guard"), guard_names, BOOL)
            if guard is not None:
                transitions.append(CompiledTransition(t.to, guard, t.guard))
        if state.timeout is not None and state.on_timeout:
            guard = compile_expr(f"time_in_state >= {state.timeout!r}", names)
            transitions.append(CompiledTransition(state.on_timeout, guard,
                                                  timeout_label(state.timeout)))
        sub = None
        if state.machine is not None:
            sub, diagnostics = compile_machine(state.machine, self.catalog)
            self.diagnostics += diagnostics
        return CompiledState(
            state=state,
            directive=(self.directive(state.directive, path + ("directive",), names)
                       if state.directive else None),
            transitions=transitions,
            on_entry=self.actions(state.on_entry, path + ("on_entry",), names),
            on_exit=self.actions(state.on_exit, path + ("on_exit",), names),
            arguments=self.arguments(state, path + ("with",), names),
            machine=sub,
        )

    def arguments(self, state: State, path: tuple, names: Mapping[str, Type]
                  ) -> dict[str, CompiledExpr]:
        if state.arguments and state.machine is None:
            if state.machine_file is None:  # a missing file is reported already
                self.report(path, "'with' passes parameters to a sub-machine; "
                                  "this state has no 'machine'", at_key=True)
            return {}
        wanted = state.machine.parameter_types() if state.machine else {}
        out = {}
        for name, value in state.arguments.items():
            if name not in wanted:
                self.report(path + (name,), f"the sub-machine has no parameter '{name}'"
                            + suggestion(name, wanted), at_key=True)
                continue
            compiled = self.expr(value, path + (name,), names, frozenset({wanted[name]}))
            if compiled is not None:
                out[name] = compiled
        return out

    def actions(self, actions: list, path: tuple, names: Mapping[str, Type]
                ) -> list[CompiledAction]:
        out: list[CompiledAction] = []
        for i, action in enumerate(actions):
            if isinstance(action, Log):
                out.append(self.log(action.message, path + (i, "log"), names))
            else:
                out.append(self.assignments(action.values, path + (i, "set"), names))
        return out

    def log(self, message: str, path: tuple, names: Mapping[str, Type]) -> CompiledLog:
        parts: list[Union[str, CompiledExpr]] = []
        last = 0
        for match in _PLACEHOLDER.finditer(message):
            parts.append(message[last:match.start()])
            compiled = self.expr(match.group(1), path, names, column=match.start(1) + 1)
            parts.append(compiled if compiled is not None else match.group(0))
            last = match.end()
        parts.append(message[last:])
        return CompiledLog([p for p in parts if p != ""])

    def assignments(self, values: dict, path: tuple, names: Mapping[str, Type]) -> CompiledSet:
        variables = self.machine.variable_types()
        out = []
        for name, value in values.items():
            if name not in variables:
                what = ("is a parameter (read-only); declare a variable"
                        if name in self.machine.parameters else "is not a declared variable")
                self.report(path + (name,), f"'{name}' {what}" + suggestion(name, variables),
                            at_key=True)
                continue
            compiled = self.expr(value, path + (name,), names, frozenset({variables[name]}))
            if compiled is not None:
                out.append((name, compiled))
        return CompiledSet(out)

    # --- directives
    def directive(self, directive: Directive, path: tuple, names: Mapping[str, Type]
                  ) -> CompiledDirective:
        registry = self.catalog.registry
        builder = registry.get(directive.builder) if registry is not None else None
        params, any_keyword = _signature(builder)
        here = path + (directive.builder,)
        if registry is not None and builder is None:
            self.report(here, f"unknown directive '{directive.builder}'"
                        + suggestion(directive.builder, registry), at_key=True)
        args: dict[str, Any] = {}
        for name, value in directive.args.items():
            arg_path = here + (name,)
            if params is not None and name not in params and not any_keyword:
                self.report(arg_path, f"{directive.builder}() has no argument '{name}' "
                            f"(it takes: {', '.join(params) or 'none'})", at_key=True)
                continue
            if (directive.builder, name) in NAME_ARGUMENTS:
                args[name] = self.name_argument(NAME_ARGUMENTS[directive.builder, name],
                                                value, arg_path)
            elif isinstance(value, Directive):
                args[name] = self.directive(value, arg_path, names)
            else:
                args[name] = self.expr(value, arg_path, names,
                                       _expected_type(params.get(name) if params else None))
        for name in _required(params):
            if name not in directive.args:
                self.report(here, f"{directive.builder}() needs argument '{name}'", at_key=True)
        return CompiledDirective(directive.builder, args)

    def name_argument(self, kind: str, value: Any, path: tuple) -> str | None:
        if not isinstance(value, str):
            self.report(path, f"expected a {kind} name, got {value!r}")
            return None
        if kind == "mask":
            masks = self.catalog.masks
            if masks is not None and value not in masks:
                self.report(path, f"unknown mask preset '{value}'" + suggestion(value, sorted(masks)))
                return None
            return value
        clips = self.catalog.clips
        if clips is None:
            return value
        resolved = resolve_clip(value, clips)
        if resolved is None:
            self.report(path, f"unknown clip '{value}'"
                        + suggestion(value, sorted({*clips, *map(short_name, clips)})))
        return resolved


def _signature(builder: Any) -> tuple[dict[str, inspect.Parameter] | None, bool]:
    """The builder's named parameters (None: not inspectable) and whether it takes **kwargs."""
    if builder is None:
        return None, False
    try:
        parameters = inspect.signature(builder).parameters.values()
    except (TypeError, ValueError):
        return None, False
    named = {p.name: p for p in parameters if p.kind in (p.POSITIONAL_OR_KEYWORD, p.KEYWORD_ONLY)}
    return named, any(p.kind is p.VAR_KEYWORD for p in parameters)


def _required(params: dict[str, inspect.Parameter] | None) -> list[str]:
    return [n for n, p in (params or {}).items() if p.default is p.empty]


def _expected_type(param: inspect.Parameter | None) -> frozenset[Type] | None:
    """A builder's default tells the argument's type (velocity=0.0: number); None: any."""
    if param is None or param.default is param.empty or param.default is None:
        return None
    typ = type_of_value(param.default)
    return frozenset({typ}) if typ is not None else None
