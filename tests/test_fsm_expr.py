"""The expression language: operators, types, the standard library, refused constructs."""
import math

import numpy as np
import pytest

from fsm.expr import (HUMANOID_NAMES, RNG_KEY, STANDARD_FUNCTIONS, ExprError, FunctionSig,
                      NUMBER, Type, angle_wrap, compile_expr, humanoid_env)
from mhc_core.executor_api import HumanoidState

NAMES = {**HUMANOID_NAMES, "goal": Type.VEC2, "target": Type.VEC3, "n": Type.NUMBER,
         "flag": Type.BOOL, "time_in_state": Type.NUMBER}


def env(**overrides):
    state = HumanoidState(time=2.0, root_pos=np.array([1.0, 1.0, 0.9]), heading=0.0,
                          root_vel=np.array([3.0, 4.0, 0.0]), fallen=False)
    values = {**humanoid_env(state, {"clip_finished"}), "goal": np.array([4.0, 5.0]),
              "target": np.array([1.0, 2.0, 3.0]), "n": 2.0, "flag": True,
              "time_in_state": 0.5, RNG_KEY: np.random.default_rng(0)}
    values.update(overrides)
    return values


def evaluate(source, **overrides):
    return compile_expr(source, NAMES).evaluate(env(**overrides))


@pytest.mark.parametrize("source, expected", [
    ("1 + 2 * 3", 7.0), ("(1 + 2) * 3", 9.0), ("7 - 10", -3.0), ("7 / 2", 3.5),
    ("7 // 2", 3.0), ("7 % 4", 3.0), ("2 ** 10", 1024.0), ("-n", -2.0), ("+n", 2.0),
    ("n < 3", True), ("n <= 2", True), ("n > 2", False), ("n >= 3", False),
    ("n == 2", True), ("n != 2", False), ("flag == True", True), ("1 < n < 3", True),
    ("1 < n < 1.5", False), ("3 > n > 1 >= 1", True),
    ("flag and n > 1", True), ("flag and n > 5", False), ("not flag or n > 1", True),
    ("not flag", False), ("1 if flag else 2", 1.0), ("1 if not flag else 2", 2.0),
    ("pos[0]", 1.0), ("target[2]", 3.0), ("goal[n - 1]", 5.0), ("pi", math.pi),
    ("true and not false", True),
    ("x", 1.0), ("y", 1.0), ("heading", 0.0), ("speed", 5.0), ("time", 2.0),
    ("fallen", False), ("clip_finished", True), ("got_up", False), ("time_in_state", 0.5),
])
def test_operators_and_names(source, expected):
    assert evaluate(source) == pytest.approx(expected)


@pytest.mark.parametrize("source, expected", [
    ("goal + goal", [8.0, 10.0]), ("goal - vec2(1, 1)", [3.0, 4.0]), ("goal * 2", [8.0, 10.0]),
    ("2 * goal", [8.0, 10.0]), ("goal / 2", [2.0, 2.5]), ("-goal", [-4.0, -5.0]),
    ("vec3(1, 2, 3) + target", [2.0, 4.0, 6.0]),
])
def test_vector_arithmetic(source, expected):
    assert list(evaluate(source)) == pytest.approx(expected)


def test_short_circuit_skips_the_right_operand():
    # the right side would divide by zero if evaluated
    assert evaluate("not flag and 1 / (n - 2) > 0") is False
    assert evaluate("flag or 1 / (n - 2) > 0") is True


@pytest.mark.parametrize("source, expected", [
    ("distance_to(goal)", 5.0), ("distance_to(target)", 1.0),
    ("heading_to(goal)", math.atan2(4, 3)), ("heading_error(pi / 2)", math.pi / 2),
    ("heading_error(2 * pi + 0.25)", 0.25), ("angle_wrap(3 * pi / 2)", -math.pi / 2),
    ("abs(-3)", 3.0), ("min(3, 1, 2)", 1.0), ("max(3, 1, 2)", 3.0), ("clip(5, 0, 2)", 2.0),
    ("clip(-5, 0, 2)", 0.0), ("sqrt(16)", 4.0), ("sin(pi / 2)", 1.0), ("cos(0)", 1.0),
    ("atan2(1, 1)", math.pi / 4), ("norm(vec2(3, 4))", 5.0), ("norm(target)", math.sqrt(14)),
    ("local_x(goal)", 3.0), ("local_y(goal)", 4.0),
])
def test_standard_library(source, expected):
    assert evaluate(source) == pytest.approx(expected)


def test_local_frame_follows_heading():
    # facing +y, a point straight ahead has local_x > 0, local_y == 0
    assert evaluate("local_x(vec2(1, 4))", heading=math.pi / 2) == pytest.approx(3.0)
    assert evaluate("local_y(vec2(1, 4))", heading=math.pi / 2) == pytest.approx(0.0)
    assert evaluate("local_y(vec2(4, 1))", heading=math.pi / 2) == pytest.approx(-3.0)


def test_random_draws_follow_the_seed():
    draws = [compile_expr(s, NAMES) for s in ("random()", "uniform(2, 3)", "choice(1, 2, 3)")]

    def run(seed):
        e = env(**{RNG_KEY: np.random.default_rng(seed)})
        return [d.evaluate(e) for d in draws for _ in range(5)]
    assert run(7) == run(7)
    assert run(7) != run(8)
    values = run(7)
    assert all(0 <= v < 1 for v in values[:5]) and all(2 <= v < 3 for v in values[5:10])
    assert set(values[10:]) <= {1.0, 2.0, 3.0}


@pytest.mark.parametrize("source, typ", [
    ("n", Type.NUMBER), ("n > 1", Type.BOOL), ("goal * 2", Type.VEC2), ("pos", Type.VEC3),
    ("choice(goal, goal)", Type.VEC2), ("goal if flag else vec2(0, 0)", Type.VEC2),
])
def test_static_types(source, typ):
    assert compile_expr(source, NAMES).type is typ


def test_names_lists_what_is_read():
    assert compile_expr("distance_to(goal) < n + pi", NAMES).names == {"goal", "n"}


@pytest.mark.parametrize("source, message, column", [
    ("distance_to(goal) and 3", "'and' needs bool, got number", 1),
    ("flag and 3", "'and' needs bool, got number", 10),
    ("not n", "'not' needs bool, got number", 5),
    ("n + flag", "cannot apply '+' to number and bool", 5),
    ("goal + pos", "cannot apply '+' to vec2 and vec3", 8),
    ("goal * goal", "cannot apply '*' to vec2 and vec2", 8),
    ("n < flag", "'<' needs number, got bool", 5),
    ("goal == goal", "cannot compare vec2 == vec2 (compare norm(a - b) instead)", 9),
    ("n == flag", "cannot compare number == bool", 6),
    ("1 if n else 2", "a conditional's test needs bool, got number", 6),
    ("1 if flag else goal", "conditional branches differ: number and vec2", 16),
    ("n[0]", "only vectors can be indexed, not number", 1),
    ("goal[2]", "index 2 out of range for a vector of 2", 6),
    ("goal[flag]", "an index needs number, got bool", 6),
    ("distance_to(n)", "argument 1 of distance_to() needs vec2 or vec3, got number", 13),
    ("sqrt(1, 2)", "sqrt() takes 1 argument(s), got 2", 1),
    ("min(1)", "min() takes at least 2 argument(s), got 1", 1),
    ("choice(1, goal)", "choice() arguments must share one type, got number and vec2", 11),
])
def test_type_errors(source, message, column):
    with pytest.raises(ExprError) as info:
        compile_expr(source, NAMES)
    assert info.value.message == message
    assert info.value.column == column


@pytest.mark.parametrize("source, fragment, column", [
    ("pos.real", "attribute access not allowed", 1),
    ("n + (lambda: 1)()", "lambda expressions not allowed", 6),
    ("[v for v in pos]", "comprehensions not allowed", 1),
    ("abs(v for v in pos)", "comprehensions not allowed", 4),
    ("__import__('os')", "names starting with '_'", 1),
    ("n + __builtins__", "names starting with '_'", 5),
    ("_secret", "names starting with '_'", 1),
    ("open('x')", "unknown function 'open'", 1),
    ("eval('1')", "unknown function 'eval'", 1),
    ("distance_too(goal)", "did you mean 'distance_to'", 1),
    ("n(1)", "is not a function 'n'", 1),
    ("goall", "unknown name 'goall' (did you mean 'goal'?)", 1),
    ("distance_to", "'distance_to' is a function", 1),
    ("'text'", "strings not allowed", 1),
    ("[1, 2]", "list literals", 1),
    ("(1, 2)", "tuples", 1),
    ("{1: 2}", "dict literals", 1),
    ("goal[0:1]", "slicing not allowed", 6),
    ("(n := 3)", "assignment expressions not allowed", 2),
    ("f'{n}'", "f-strings not allowed", 1),
    ("abs(x=1)", "keyword arguments not allowed", 7),
    ("n | 1", "operator 'BitOr' not allowed", 1),
    ("~n", "bitwise operators not allowed", 1),
    ("n in goal", "'In' comparisons not allowed", 6),
    ("n is None", "'Is' comparisons not allowed", 6),
    ("None", "NoneType constants not allowed", 1),
    ("n +", "syntax error", 1),
    ("", "empty expression", 1),
    ("1 +" + " 1 +" * 1000 + " 1", "longer than", 1),
])
def test_unsafe_or_unknown_constructs_are_refused(source, fragment, column):
    with pytest.raises(ExprError) as info:
        compile_expr(source, NAMES)
    assert fragment in info.value.message
    assert info.value.column == column


def test_columns_count_characters_not_bytes():
    with pytest.raises(ExprError) as info:
        compile_expr("n + 1 if n > 0 else flag", NAMES)
    assert info.value.column == 21
    # a non-ASCII name is unknown; the error after it is still placed by characters
    with pytest.raises(ExprError) as info:
        compile_expr("é + n", {**NAMES, "é": Type.NUMBER, "n": Type.BOOL})
    assert info.value.column == 5


def test_functions_needing_the_humanoid_are_refused_without_it():
    with pytest.raises(ExprError, match=r"distance_to\(\) needs pos"):
        compile_expr("distance_to(goal)", {"goal": Type.VEC2})


@pytest.mark.parametrize("source", ["1 / (n - 2)", "n % 0", "sqrt(-n)", "(-8) ** 0.5",
                                    "10 ** 400", "goal / 0"])
def test_evaluation_errors_are_expr_errors(source):
    compiled = compile_expr(source, NAMES)
    with pytest.raises(ExprError, match="evaluation failed"):
        compiled.evaluate(env())


def test_missing_value_and_generator_are_reported():
    with pytest.raises(ExprError, match="'n' has no value"):
        compile_expr("n + 1", NAMES).evaluate({})
    with pytest.raises(ExprError, match="generator"):
        compile_expr("random()", NAMES).evaluate({})


def test_custom_functions_extend_the_library():
    functions = {**STANDARD_FUNCTIONS,
                 "double": FunctionSig(lambda v: 2 * v, (NUMBER,), Type.NUMBER)}
    assert compile_expr("double(n)", NAMES, functions).evaluate(env()) == 4.0
    with pytest.raises(ExprError, match="unknown function 'double'"):
        compile_expr("double(n)", NAMES)


def test_angle_wrap_range():
    for angle in np.linspace(-10, 10, 41):
        wrapped = angle_wrap(angle)
        assert -math.pi <= wrapped < math.pi
        assert math.isclose(math.cos(wrapped), math.cos(angle), abs_tol=1e-9)
