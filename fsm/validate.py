"""Semantic checks of a machine: names, types, the shape of its state graph.

Everything is collected; `check` raises one FSMValidationError listing all of it.
"""
from __future__ import annotations

import networkx as nx

from .compiler import Catalog, compile_machine
from .diagnostics import Diagnostic, FSMValidationError, diagnose, suggestion
from .expr import CONSTANTS, HUMANOID_NAMES
from .graph import state_graph
from .model import STATE_NAMES, SUB_MACHINE_NAMES, Machine, State

RESERVED_NAMES = {*HUMANOID_NAMES, *STATE_NAMES, *SUB_MACHINE_NAMES, *CONSTANTS}


def validate(machine: Machine, catalog: Catalog = Catalog()) -> list[Diagnostic]:
    """All problems of `machine` and of its sub-machines."""
    _, diagnostics = compile_machine(machine, catalog)  # expressions, directives, clips
    diagnostics += _Checks(machine, catalog).run()
    return sorted(set(diagnostics))  # a file used by several states is checked once per use


def check(machine: Machine, catalog: Catalog = Catalog()) -> None:
    diagnostics = validate(machine, catalog)
    if diagnostics:
        raise FSMValidationError(diagnostics)


class _Checks:
    """The checks that need the whole machine rather than one expression."""

    def __init__(self, machine: Machine, catalog: Catalog):
        self.machine, self.catalog = machine, catalog
        self.diagnostics: list[Diagnostic] = []

    def report(self, path: tuple, message: str, at_key: bool = False) -> None:
        self.diagnostics.append(diagnose(self.machine.source, path, message, at_key=at_key,
                                         default_file=self.machine.name))

    def run(self) -> list[Diagnostic]:
        self.names()
        self.initial()
        for state in self.machine.states.values():
            self.state(state)
        self.graph()
        return self.diagnostics

    def names(self) -> None:
        functions = set(self.catalog.functions)
        for kind in ("parameters", "variables"):
            for name in getattr(self.machine, kind):
                if name in RESERVED_NAMES or name in functions:
                    self.report((kind, name), f"'{name}' is a built-in name; choose another",
                                at_key=True)
                elif kind == "variables" and name in self.machine.parameters:
                    self.report((kind, name), f"'{name}' is already a parameter", at_key=True)

    def initial(self) -> None:
        if not self.machine.states:
            self.report(("states",), "the machine has no states", at_key=True)
        elif not self.machine.initial:
            self.report((), "missing 'initial': name the state the machine starts in")
        elif self.machine.initial not in self.machine.states:
            self.report(("initial",), f"initial state '{self.machine.initial}' is not defined"
                        + suggestion(self.machine.initial, self.machine.states))
        if self.machine.states and not any(s.final for s in self.machine.states.values()):
            self.report(("states",), "no state is final: the machine can never finish",
                        at_key=True)

    def state(self, state: State) -> None:
        path = ("states", state.name)
        for i, t in enumerate(state.transitions):
            if not t.to:
                self.report(path + ("transitions", i), "transition needs a target ('to')")
            elif t.to not in self.machine.states:
                self.report(path + ("transitions", i, "to"), f"unknown state '{t.to}'"
                            + suggestion(t.to, self.machine.states))
        if state.on_timeout is not None and state.on_timeout not in self.machine.states:
            self.report(path + ("on_timeout",), f"unknown state '{state.on_timeout}'"
                        + suggestion(state.on_timeout, self.machine.states))
        if (state.timeout is None) != (state.on_timeout is None):
            missing = "on_timeout" if state.on_timeout is None else "timeout"
            self.report(path, f"'timeout' and 'on_timeout' go together; '{missing}' is missing",
                        at_key=True)
        has_machine = state.machine is not None or state.machine_file is not None
        if state.directive is not None and has_machine:
            self.report(path + ("directive",), "a state runs a directive or a machine, not both",
                        at_key=True)
        if not state.final and state.directive is None and not has_machine:
            self.report(path, "needs a 'directive' or a 'machine'", at_key=True)
        if state.final and (state.transitions or state.timeout is not None):
            self.report(path, "a final state ends its machine; its transitions never fire",
                        at_key=True)
        if state.success and not state.final:
            self.report(path + ("success",), "'success' applies to final states only",
                        at_key=True)
        if state.machine is not None:
            self.diagnostics += _Checks(state.machine, self.catalog).run()

    def graph(self) -> None:
        if self.machine.initial not in self.machine.states:
            return  # reported; reachability would only repeat it for every state
        graph = state_graph(self.machine)
        reachable = nx.descendants(graph, self.machine.initial) | {self.machine.initial}
        for state in self.machine.states.values():
            path = ("states", state.name)
            if state.name not in reachable:
                self.report(path, f"unreachable from the initial state "
                                  f"'{self.machine.initial}'", at_key=True)
            if not state.final and not state.transitions and state.timeout is None:
                self.report(path, "no way out: add a transition or mark it final",
                            at_key=True)
