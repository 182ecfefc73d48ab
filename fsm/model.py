"""The machine as data: what a YAML file describes, without any file positions.

Equality is structural (dataclass __eq__), which is what the round trip
`io.load(io.dump(m)) == m` promises. Values keep their YAML form: a number or bool is a
constant, a list of numbers a vector, a string an expression (see `value_source`).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Union

from .diagnostics import SourceMap
from .expr import HUMANOID_NAMES, Type, type_of_value

DEFAULT_TICK = 0.1  # seconds between directive updates and guard checks
DEFAULT_TIMEOUT = 60.0  # seconds of simulation before an episode counts as failed

# Directive arguments that are names, not expressions; the value says what kind of name.
NAME_ARGUMENTS = {("clip", "name"): "clip", ("clip", "mask"): "mask"}

# Names the runner provides in every state on top of the humanoid's.
STATE_NAMES = {"time_in_state": Type.NUMBER}
# Names guards of a state running a sub-machine may read.
SUB_MACHINE_NAMES = {"sub_done": Type.BOOL, "sub_success": Type.BOOL}


@dataclass
class Directive:
    builder: str  # a key of the directive registry: clip, joystick, combine, ...
    args: dict[str, Any] = field(default_factory=dict)  # values, expressions or Directives


@dataclass
class SetVariables:
    values: dict[str, Any]  # variable -> value or expression


@dataclass
class Log:
    message: str  # text; {expression} parts are evaluated


Action = Union[SetVariables, Log]


@dataclass
class Transition:
    to: str
    guard: str = "True"


@dataclass
class State:
    name: str
    directive: Directive | None = None
    machine: "Machine | None" = None  # a nested machine, inline or loaded from machine_file
    machine_file: str | None = None  # the reference as written, relative to the parent file
    arguments: dict[str, Any] = field(default_factory=dict)  # `with:` sub-machine parameters
    on_entry: list[Action] = field(default_factory=list)
    on_exit: list[Action] = field(default_factory=list)
    transitions: list[Transition] = field(default_factory=list)  # first true guard wins
    timeout: float | None = None  # after this long in the state, go to on_timeout
    on_timeout: str | None = None
    final: bool = False
    success: bool = False
    description: str = ""


@dataclass
class Start:
    """Where executor.reset puts the humanoid (top-level machines only)."""

    position: Any = field(default_factory=lambda: [0.0, 0.0])  # vec2 value or expression
    heading: Any = 0.0
    pose: str | None = None  # passed to executor.reset as is


@dataclass
class Machine:
    name: str
    initial: str
    states: dict[str, State]
    parameters: dict[str, Any] = field(default_factory=dict)  # name -> default value
    variables: dict[str, Any] = field(default_factory=dict)  # name -> initial value
    start: Start = field(default_factory=Start)
    tick: float = DEFAULT_TICK
    timeout: float = DEFAULT_TIMEOUT
    description: str = ""
    source: SourceMap | None = field(default=None, compare=False, repr=False)

    def parameter_types(self) -> dict[str, Type]:
        return _types(self.parameters)

    def variable_types(self) -> dict[str, Type]:
        return _types(self.variables)


def _types(values: dict[str, Any]) -> dict[str, Type]:
    return {name: t for name, v in values.items() if (t := type_of_value(v)) is not None}


def scope(machine: Machine, state: State | None = None, guards: bool = False) -> dict[str, Type]:
    """The names expressions of `state` may read (state=None: the start pose's scope).

    sub_done/sub_success exist only in guards: a sub-machine has not started when entry
    actions and `with:` values are evaluated.
    """
    names: dict[str, Type] = {}
    if state is not None:
        names.update(HUMANOID_NAMES)
        names.update(STATE_NAMES)
        names.update(machine.variable_types())
        if guards and (state.machine is not None or state.machine_file is not None):
            names.update(SUB_MACHINE_NAMES)
    names.update(machine.parameter_types())
    return names


def value_source(value: Any) -> str:
    """A YAML value as expression source: 1.0 -> "1.0", [1, y] -> "vec2(1, y)", str as is."""
    if isinstance(value, bool):
        return "True" if value else "False"
    if isinstance(value, (int, float)):
        return repr(float(value))
    if isinstance(value, (list, tuple)):
        return f"vec{len(value)}({', '.join(value_source(v) for v in value)})"
    return str(value)
