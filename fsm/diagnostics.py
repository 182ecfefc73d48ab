"""Where things are in an FSM file and what is wrong with them."""
from __future__ import annotations

import difflib
from dataclasses import dataclass, field
from typing import Iterable

Path = tuple  # a YAML path: ("states", "walk", "transitions", 0, "guard")
Mark = tuple[int, int]  # 1-based (line, column)


@dataclass(frozen=True, order=True)
class Diagnostic:
    file: str
    line: int
    column: int
    field: str
    message: str

    def __str__(self) -> str:
        return f"{self.file}:{self.line}:{self.column}: {self.field}: {self.message}"


class FSMValidationError(Exception):
    """Every problem found in a machine, raised once with all of them."""

    def __init__(self, diagnostics: Iterable[Diagnostic]):
        self.diagnostics = sorted(set(diagnostics))
        super().__init__("\n".join(str(d) for d in self.diagnostics))


def field_name(path: Path) -> str:
    """("states", "walk", "transitions", 0, "guard") -> "states.walk.transitions[0].guard"."""
    text = ""
    for part in path:
        text += f"[{part}]" if isinstance(part, int) else (f".{part}" if text else str(part))
    return text or "(machine)"


@dataclass
class SourceMap:
    """Marks of a machine's YAML nodes, keyed by path relative to the machine's root.

    `values` holds where each value's content starts (after an opening quote, so expression
    columns add up); `keys` where the mapping key naming it is. Inline sub-machines share
    their file's maps through `prefix`.
    """

    file: str
    values: dict[Path, Mark] = field(default_factory=dict)
    keys: dict[Path, Mark] = field(default_factory=dict)
    prefix: Path = ()

    def child(self, path: Path) -> "SourceMap":
        return SourceMap(self.file, self.values, self.keys, self.prefix + tuple(path))

    def locate(self, path: Path, at_key: bool = False) -> Mark:
        """The mark of `path`, or of its nearest ancestor present in the file."""
        full = self.prefix + tuple(path)
        if at_key and full in self.keys:
            return self.keys[full]
        for n in range(len(full), -1, -1):
            if full[:n] in self.values:
                return self.values[full[:n]]
        return (1, 1)

    def has(self, path: Path) -> bool:
        return self.prefix + tuple(path) in self.values


def diagnose(source: SourceMap | None, path: Path, message: str, *,
             expr_column: int | None = None, at_key: bool = False,
             default_file: str = "<machine>") -> Diagnostic:
    """A diagnostic for `path`; `expr_column` (1-based) points inside an expression value."""
    if source is None:  # a machine built in code (e.g. by the planner) has no file
        return Diagnostic(default_file, 0, 0, field_name(path), message)
    line, column = source.locate(path, at_key)
    if expr_column is not None and source.has(path):
        column += expr_column - 1
    return Diagnostic(source.file, line, column, field_name(source.prefix + tuple(path)), message)


def suggestion(name: str, candidates: Iterable[str]) -> str:
    """" (did you mean 'x'?)" for the closest candidate, or ""."""
    close = difflib.get_close_matches(name, list(candidates), n=1)
    return f" (did you mean '{close[0]}'?)" if close else ""
