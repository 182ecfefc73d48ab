"""A small, safe expression language for guards, directive arguments and planner features.

Sources are parsed with Python's `ast` module and compiled by walking a whitelist of node
types into closures; nothing is ever passed to eval/exec. A static type checker (number,
bool, vec2, vec3) runs during compilation, so `distance_to(goal) and 3` fails at load time.
This module knows nothing about state machines: the planner uses it as well.
"""
from __future__ import annotations

import ast
import math
from dataclasses import dataclass, field
from enum import Enum
from typing import Any, Callable, Iterable, Mapping

import numpy as np

from .diagnostics import suggestion

MAX_SOURCE_LENGTH = 2000  # keeps parsing and evaluation cheap; real guards are one-liners
# The env entry holding the run's numpy Generator. Names starting with '_' cannot be written
# in a source, so no user name can collide with it.
RNG_KEY = "__rng__"


class Type(str, Enum):
    NUMBER = "number"
    BOOL = "bool"
    VEC2 = "vec2"
    VEC3 = "vec3"

    def __str__(self) -> str:
        return self.value


NUMBER = frozenset({Type.NUMBER})
BOOL = frozenset({Type.BOOL})
VECTORS = frozenset({Type.VEC2, Type.VEC3})
ANY = frozenset(Type)
VECTOR_SIZE = {Type.VEC2: 2, Type.VEC3: 3}


class ExprError(Exception):
    """A parse, type or evaluation error; `column` is 1-based within the source."""

    def __init__(self, message: str, column: int = 1):
        super().__init__(message)
        self.message = message
        self.column = column

    def __str__(self) -> str:
        return f"{self.message} (column {self.column})"


@dataclass(frozen=True)
class FunctionSig:
    """A function callable from expressions.

    `params` lists the accepted types of each positional argument; with `variadic` the last
    one may repeat. `returns=None` means every argument shares one type and that type is
    returned (choice). `requires` names env entries the function reads; when non-empty the
    implementation is called as impl(env, *args).
    """

    impl: Callable[..., Any]
    params: tuple[frozenset[Type], ...]
    returns: Type | None
    variadic: bool = False
    requires: tuple[str, ...] = ()
    doc: str = ""


@dataclass(frozen=True)
class CompiledExpr:
    source: str
    type: Type
    names: frozenset[str]  # the names the expression reads (functions excluded)
    _fn: Callable[[Mapping[str, Any]], Any] = field(repr=False, compare=False)

    def evaluate(self, env: Mapping[str, Any]) -> Any:
        return self._fn(env)


# ----------------------------------------------------------------------------- the library

def angle_wrap(angle: float) -> float:
    """Wrap an angle to [-pi, pi)."""
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


def _planar_offset(env: Mapping[str, Any], p: np.ndarray) -> tuple[float, float]:
    pos = env["pos"]
    return float(p[0] - pos[0]), float(p[1] - pos[1])


def _distance_to(env, p):
    return math.hypot(*_planar_offset(env, p))


def _heading_to(env, p):
    dx, dy = _planar_offset(env, p)
    return math.atan2(dy, dx)


def _heading_error(env, yaw):
    return angle_wrap(yaw - env["heading"])


def _local_x(env, p):
    dx, dy = _planar_offset(env, p)
    h = env["heading"]
    return dx * math.cos(h) + dy * math.sin(h)


def _local_y(env, p):
    dx, dy = _planar_offset(env, p)
    h = env["heading"]
    return -dx * math.sin(h) + dy * math.cos(h)


def _rng(env) -> np.random.Generator:
    try:
        return env[RNG_KEY]
    except KeyError:
        raise ExprError("random draws need the run's generator in the env") from None


def _choice(env, *options):
    return options[int(_rng(env).integers(len(options)))]


def _sqrt(v):
    if v < 0:
        raise ValueError("sqrt of a negative number")
    return math.sqrt(v)


_HUMANOID = ("pos",)
_HUMANOID_FRAME = ("pos", "heading")

STANDARD_FUNCTIONS: Mapping[str, FunctionSig] = {
    "distance_to": FunctionSig(_distance_to, (VECTORS,), Type.NUMBER, requires=_HUMANOID,
                               doc="planar (x, y) distance from the pelvis to p"),
    "heading_to": FunctionSig(_heading_to, (VECTORS,), Type.NUMBER, requires=_HUMANOID,
                              doc="world yaw from the humanoid to p"),
    "heading_error": FunctionSig(_heading_error, (NUMBER,), Type.NUMBER, requires=("heading",),
                                 doc="yaw - heading wrapped to [-pi, pi)"),
    "local_x": FunctionSig(_local_x, (VECTORS,), Type.NUMBER, requires=_HUMANOID_FRAME,
                           doc="p's forward coordinate in the humanoid's heading frame"),
    "local_y": FunctionSig(_local_y, (VECTORS,), Type.NUMBER, requires=_HUMANOID_FRAME,
                           doc="p's leftward coordinate in the humanoid's heading frame"),
    "angle_wrap": FunctionSig(angle_wrap, (NUMBER,), Type.NUMBER, doc="wrap to [-pi, pi)"),
    "abs": FunctionSig(abs, (NUMBER,), Type.NUMBER),
    "min": FunctionSig(min, (NUMBER, NUMBER), Type.NUMBER, variadic=True),
    "max": FunctionSig(max, (NUMBER, NUMBER), Type.NUMBER, variadic=True),
    "clip": FunctionSig(lambda v, lo, hi: min(max(v, lo), hi), (NUMBER,) * 3, Type.NUMBER,
                        doc="clip(v, lo, hi)"),
    "sqrt": FunctionSig(_sqrt, (NUMBER,), Type.NUMBER),
    "sin": FunctionSig(math.sin, (NUMBER,), Type.NUMBER),
    "cos": FunctionSig(math.cos, (NUMBER,), Type.NUMBER),
    "atan2": FunctionSig(math.atan2, (NUMBER, NUMBER), Type.NUMBER, doc="atan2(y, x)"),
    "norm": FunctionSig(lambda v: float(np.linalg.norm(v)), (VECTORS,), Type.NUMBER),
    "vec2": FunctionSig(lambda a, b: np.array([a, b], float), (NUMBER,) * 2, Type.VEC2),
    "vec3": FunctionSig(lambda a, b, c: np.array([a, b, c], float), (NUMBER,) * 3, Type.VEC3),
    "random": FunctionSig(lambda env: float(_rng(env).random()), (), Type.NUMBER,
                          requires=(RNG_KEY,), doc="uniform draw in [0, 1) from the run's seed"),
    "uniform": FunctionSig(lambda env, a, b: float(_rng(env).uniform(a, b)), (NUMBER, NUMBER),
                           Type.NUMBER, requires=(RNG_KEY,)),
    "choice": FunctionSig(_choice, (ANY,), None, variadic=True, requires=(RNG_KEY,),
                          doc="one of the arguments, drawn uniformly"),
}

CONSTANTS: Mapping[str, tuple[Type, Any]] = {
    "pi": (Type.NUMBER, math.pi),
    "true": (Type.BOOL, True),  # YAML spelling, for convenience
    "false": (Type.BOOL, False),
}

# What a humanoid state provides (see humanoid_env); the FSM and the planner add their own.
HUMANOID_NAMES: Mapping[str, Type] = {
    "pos": Type.VEC3, "x": Type.NUMBER, "y": Type.NUMBER, "heading": Type.NUMBER,
    "speed": Type.NUMBER, "time": Type.NUMBER,
    "fallen": Type.BOOL, "clip_finished": Type.BOOL, "got_up": Type.BOOL,
}


def humanoid_env(state: Any, events: Iterable[str] = ()) -> dict[str, Any]:
    """The HUMANOID_NAMES values of an executor_api.HumanoidState and a step's events."""
    events = frozenset(events)
    pos = np.asarray(state.root_pos, float)
    vel = np.asarray(state.root_vel, float)
    return {
        "pos": pos, "x": float(pos[0]), "y": float(pos[1]), "heading": float(state.heading),
        # summed control steps drift by ulps; rounding lets `time >= 2` fire at 2 s
        "speed": float(math.hypot(vel[0], vel[1])), "time": round(float(state.time), 9),
        "fallen": bool(state.fallen) or "fallen" in events,
        "clip_finished": "clip_finished" in events, "got_up": "got_up" in events,
    }


def type_of_value(value: Any) -> Type | None:
    """The expression type of a Python/YAML literal (number, bool, list of 2 or 3 numbers)."""
    if isinstance(value, bool):
        return Type.BOOL
    if isinstance(value, (int, float)):
        return Type.NUMBER
    if isinstance(value, (list, tuple, np.ndarray)) and len(value) in (2, 3) and all(
            isinstance(v, (int, float)) and not isinstance(v, bool) for v in value):
        return Type.VEC2 if len(value) == 2 else Type.VEC3
    return None


def as_runtime_value(value: Any) -> Any:
    """A literal as expressions see it: floats, bools and numpy vectors."""
    if isinstance(value, bool):
        return value
    if isinstance(value, (int, float)):
        return float(value)
    return np.asarray(value, float)


# ----------------------------------------------------------------------------- the compiler

_REFUSED = {  # friendly names for constructs outside the whitelist
    ast.Attribute: "attribute access", ast.Lambda: "lambda expressions",
    ast.ListComp: "comprehensions", ast.SetComp: "comprehensions",
    ast.DictComp: "comprehensions", ast.GeneratorExp: "comprehensions",
    ast.NamedExpr: "assignment expressions", ast.Starred: "starred arguments",
    ast.JoinedStr: "f-strings", ast.List: "list literals (use vec2/vec3)",
    ast.Tuple: "tuples (use vec2/vec3)", ast.Dict: "dict literals", ast.Set: "set literals",
    ast.Slice: "slicing", ast.Await: "await", ast.Yield: "yield", ast.YieldFrom: "yield",
}

_ARITHMETIC = {
    ast.Add: ("+", lambda a, b: a + b), ast.Sub: ("-", lambda a, b: a - b),
    ast.Mult: ("*", lambda a, b: a * b), ast.Div: ("/", lambda a, b: a / b),
    ast.FloorDiv: ("//", lambda a, b: a // b), ast.Mod: ("%", lambda a, b: a % b),
    ast.Pow: ("**", math.pow),  # math.pow raises instead of returning complex numbers
}

_ORDERING = {ast.Lt: ("<", lambda a, b: a < b), ast.LtE: ("<=", lambda a, b: a <= b),
             ast.Gt: (">", lambda a, b: a > b), ast.GtE: (">=", lambda a, b: a >= b)}
_EQUALITY = {ast.Eq: ("==", lambda a, b: a == b), ast.NotEq: ("!=", lambda a, b: a != b)}

_Compiled = tuple[Type, Callable[[Mapping[str, Any]], Any]]
_EVAL_ERRORS = (ZeroDivisionError, OverflowError, ValueError)


def compile_expr(source: str, names: Mapping[str, Type],
                 functions: Mapping[str, FunctionSig] | None = None) -> CompiledExpr:
    """Parse, type-check and compile `source`; raises ExprError with a 1-based column."""
    if not isinstance(source, str) or not source.strip():
        raise ExprError("empty expression")
    if len(source) > MAX_SOURCE_LENGTH:
        raise ExprError(f"expression longer than {MAX_SOURCE_LENGTH} characters")
    flat = source.replace("\n", " ")  # YAML block scalars may wrap long guards
    stripped = flat.lstrip()  # ast refuses leading blanks ("unexpected indent")
    indent = len(flat) - len(stripped)
    try:
        tree = ast.parse(stripped, mode="eval")
    except SyntaxError as exc:
        raise ExprError(f"syntax error: {exc.msg}", indent + (exc.offset or 1)) from None
    compiler = _Compiler(flat, indent, names,
                         STANDARD_FUNCTIONS if functions is None else functions)
    typ, fn = compiler.compile(tree.body)
    return CompiledExpr(source, typ, frozenset(compiler.used_names), fn)


class _Compiler:
    def __init__(self, source: str, indent: int, names: Mapping[str, Type],
                 functions: Mapping[str, FunctionSig]):
        self.source, self.indent = source, indent
        self.names, self.functions = names, functions
        self.used_names: set[str] = set()

    def column(self, node: ast.AST) -> int:
        # ast offsets count UTF-8 bytes; columns count characters
        stripped = self.source[self.indent:]
        prefix = stripped.encode()[:getattr(node, "col_offset", 0)].decode(errors="ignore")
        return self.indent + len(prefix) + 1

    def error(self, node: ast.AST, message: str) -> ExprError:
        return ExprError(message, self.column(node))

    def compile(self, node: ast.AST) -> _Compiled:
        method = getattr(self, "_" + type(node).__name__, None)
        if method is None:
            what = _REFUSED.get(type(node), f"'{type(node).__name__}' expressions")
            raise self.error(node, f"{what} not allowed")
        return method(node)

    def guarded(self, node: ast.AST, fn: Callable) -> Callable:
        """Turn arithmetic failures at run time into ExprErrors pointing at `node`."""
        column = self.column(node)

        def run(env):
            try:
                return fn(env)
            except _EVAL_ERRORS as exc:
                raise ExprError(f"evaluation failed: {exc}", column) from None
        return run

    # --- leaves
    def _Constant(self, node: ast.Constant) -> _Compiled:
        value = node.value
        if isinstance(value, bool):
            return Type.BOOL, lambda env: value
        if isinstance(value, (int, float)):
            try:
                number = float(value)
            except OverflowError:
                raise self.error(node, "number too large") from None
            return Type.NUMBER, lambda env: number
        kind = "strings" if isinstance(value, str) else f"{type(value).__name__} constants"
        raise self.error(node, f"{kind} not allowed")

    def _Name(self, node: ast.Name) -> _Compiled:
        name = node.id
        if name.startswith("_"):
            raise self.error(node, f"names starting with '_' (like '{name}') not allowed")
        if name in self.names:
            self.used_names.add(name)
            column = self.column(node)

            def lookup(env):
                try:
                    return env[name]
                except KeyError:
                    raise ExprError(f"name '{name}' has no value", column) from None
            return self.names[name], lookup
        if name in CONSTANTS:
            typ, value = CONSTANTS[name]
            return typ, lambda env: value
        if name in self.functions:
            raise self.error(node, f"'{name}' is a function; call it: {name}(...)")
        known = [*self.names, *CONSTANTS]
        raise self.error(node, f"unknown name '{name}'" + suggestion(name, known))

    # --- operators
    def _UnaryOp(self, node: ast.UnaryOp) -> _Compiled:
        typ, operand = self.compile(node.operand)
        if isinstance(node.op, ast.Not):
            self.expect(node.operand, typ, BOOL, "'not'")
            return Type.BOOL, lambda env: not operand(env)
        if isinstance(node.op, (ast.USub, ast.UAdd)):
            self.expect(node.operand, typ, NUMBER | VECTORS, "unary minus/plus")
            if isinstance(node.op, ast.USub):
                return typ, lambda env: -operand(env)
            return typ, operand
        raise self.error(node, "bitwise operators not allowed")

    def _BoolOp(self, node: ast.BoolOp) -> _Compiled:
        word = "and" if isinstance(node.op, ast.And) else "or"
        parts = []
        for value in node.values:
            typ, fn = self.compile(value)
            self.expect(value, typ, BOOL, f"'{word}'")
            parts.append(fn)
        if word == "and":
            return Type.BOOL, lambda env: all(p(env) for p in parts)
        return Type.BOOL, lambda env: any(p(env) for p in parts)

    def _BinOp(self, node: ast.BinOp) -> _Compiled:
        if type(node.op) not in _ARITHMETIC:
            raise self.error(node, f"operator '{type(node.op).__name__}' not allowed")
        symbol, op = _ARITHMETIC[type(node.op)]
        lt, left = self.compile(node.left)
        rt, right = self.compile(node.right)
        result = _arithmetic_type(symbol, lt, rt)
        if result is None:
            raise ExprError(f"cannot apply '{symbol}' to {lt} and {rt}", self.column(node.right))
        if lt in VECTORS and rt is Type.NUMBER and symbol == "/":
            op = _vector_divide
        return result, self.guarded(node, lambda env: op(left(env), right(env)))

    def _Compare(self, node: ast.Compare) -> _Compiled:
        operands = [node.left, *node.comparators]
        for i, op in enumerate(node.ops):  # refuse `in`/`is` before looking at operands
            if type(op) not in _ORDERING and type(op) not in _EQUALITY:
                raise self.error(operands[i + 1], f"'{type(op).__name__}' comparisons not allowed")
        compiled = [self.compile(o) for o in operands]
        checks = []
        for i, op in enumerate(node.ops):
            lt, rt = compiled[i][0], compiled[i + 1][0]
            if type(op) in _ORDERING:
                symbol, fn = _ORDERING[type(op)]
                for operand, typ in ((operands[i], lt), (operands[i + 1], rt)):
                    self.expect(operand, typ, NUMBER, f"'{symbol}'")
            elif type(op) in _EQUALITY:
                symbol, fn = _EQUALITY[type(op)]
                if lt != rt or lt in VECTORS:
                    raise ExprError(f"cannot compare {lt} {symbol} {rt}"
                                    + (" (compare norm(a - b) instead)" if lt in VECTORS else ""),
                                    self.column(operands[i + 1]))
            checks.append((fn, i))
        fns = [fn for _, fn in compiled]

        def chain(env):  # a < b < c evaluates b once and stops at the first false link
            values = {0: fns[0](env)}
            for fn, i in checks:
                values[i + 1] = fns[i + 1](env)
                if not fn(values[i], values[i + 1]):
                    return False
            return True
        return Type.BOOL, chain

    def _IfExp(self, node: ast.IfExp) -> _Compiled:
        ct, cond = self.compile(node.test)
        self.expect(node.test, ct, BOOL, "a conditional's test")
        bt, body = self.compile(node.body)
        et, orelse = self.compile(node.orelse)
        if bt != et:
            raise ExprError(f"conditional branches differ: {bt} and {et}", self.column(node.orelse))
        return bt, lambda env: body(env) if cond(env) else orelse(env)

    def _Subscript(self, node: ast.Subscript) -> _Compiled:
        vt, vector = self.compile(node.value)
        if vt not in VECTORS:
            raise self.error(node.value, f"only vectors can be indexed, not {vt}")
        index_node = node.slice
        it, index = self.compile(index_node)
        self.expect(index_node, it, NUMBER, "an index")
        size, column = VECTOR_SIZE[vt], self.column(index_node)
        if isinstance(index_node, ast.Constant):
            _check_index(index_node.value, size, column)

        def item(env):
            i = index(env)
            _check_index(i, size, column)
            return float(vector(env)[int(i)])
        return Type.NUMBER, item

    def _Call(self, node: ast.Call) -> _Compiled:
        if not isinstance(node.func, ast.Name):
            self.compile(node.func)  # names the refused construct (lambda, attribute) if any
            raise self.error(node.func, "only named functions can be called")
        name = node.func.id
        if name.startswith("_"):
            raise self.error(node.func, f"names starting with '_' (like '{name}') not allowed")
        if node.keywords:
            raise self.error(node.keywords[0].value, "keyword arguments not allowed")
        sig = self.functions.get(name)
        if sig is None:
            what = "is not a function" if name in self.names else "unknown function"
            raise self.error(node.func, f"{what} '{name}'" + suggestion(name, self.functions))
        missing = [r for r in sig.requires if r != RNG_KEY and r not in self.names]
        if missing:
            raise self.error(node.func, f"{name}() needs {', '.join(missing)}, not available here")
        args = [self.compile(a) for a in node.args]
        self.check_arguments(node, name, sig, [t for t, _ in args])
        result = sig.returns if sig.returns is not None else args[0][0]
        fns = [fn for _, fn in args]
        impl = sig.impl
        if sig.requires:
            call = lambda env: impl(env, *(f(env) for f in fns))  # noqa: E731
        else:
            call = lambda env: impl(*(f(env) for f in fns))  # noqa: E731
        return result, self.guarded(node, call)

    # --- type checks
    def expect(self, node: ast.AST, typ: Type, allowed: frozenset[Type], where: str) -> None:
        if typ not in allowed:
            wanted = " or ".join(sorted(str(t) for t in allowed))
            raise self.error(node, f"{where} needs {wanted}, got {typ}")

    def check_arguments(self, node: ast.Call, name: str, sig: FunctionSig,
                        types: list[Type]) -> None:
        n, wanted = len(types), len(sig.params)
        if n < wanted or (n > wanted and not sig.variadic):
            count = f"at least {wanted}" if sig.variadic else str(wanted)
            raise self.error(node, f"{name}() takes {count} argument(s), got {n}")
        for i, typ in enumerate(types):
            allowed = sig.params[min(i, wanted - 1)]
            self.expect(node.args[i], typ, allowed, f"argument {i + 1} of {name}()")
            if sig.returns is None and typ != types[0]:
                raise self.error(node.args[i], f"{name}() arguments must share one type, "
                                               f"got {types[0]} and {typ}")


def _arithmetic_type(symbol: str, lt: Type, rt: Type) -> Type | None:
    if lt is Type.NUMBER and rt is Type.NUMBER:
        return Type.NUMBER
    if symbol in "+-" and lt == rt and lt in VECTORS:
        return lt
    if symbol == "*" and {lt, rt} & VECTORS and Type.NUMBER in (lt, rt):
        return lt if lt in VECTORS else rt
    if symbol == "/" and lt in VECTORS and rt is Type.NUMBER:
        return lt
    return None


def _vector_divide(v: np.ndarray, d: float) -> np.ndarray:
    if d == 0:
        raise ZeroDivisionError("vector division by zero")
    return v / d


def _check_index(i: Any, size: int, column: int) -> None:
    if not float(i).is_integer() or not 0 <= i < size:
        raise ExprError(f"index {i!r} out of range for a vector of {size}", column)
