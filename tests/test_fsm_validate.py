"""Load-time validation: every kind of problem, placed at file:line:col, all reported at once."""
import dataclasses
import textwrap

import pytest
from click.testing import CliRunner

from fsm.cli import fsm as fsm_cli
from fsm.compiler import Catalog
from fsm.diagnostics import Diagnostic, FSMValidationError
from fsm.io import load, load_file
from test_fsm_standins import CATALOG

GOOD = """\
parameters:
  goal: [3.0, 4.0]
initial: walk
states:
  walk:
    directive:
      joystick: {velocity: 1.0, heading: "heading_to(goal)"}
    transitions:
      - {to: done, guard: "distance_to(goal) < 0.5"}
  done:
    final: true
    success: true
"""


def problems(tmp_path, text, catalog=CATALOG, name="m.fsm.yaml"):
    """The diagnostics of a file as 'name:line:col: field: message' strings."""
    path = tmp_path.resolve() / name
    path.write_text(textwrap.dedent(text))
    with pytest.raises(FSMValidationError) as info:
        load_file(path, catalog)
    return [str(d).replace(str(tmp_path.resolve()) + "/", "") for d in info.value.diagnostics]


def with_lines(*replacements):
    text = GOOD
    for old, new in replacements:
        assert old in text
        text = text.replace(old, new)
    return text


def test_the_good_machine_loads(tmp_path):
    path = tmp_path / "m.fsm.yaml"
    path.write_text(GOOD)
    machine = load_file(path, CATALOG)
    assert list(machine.states) == ["walk", "done"] and machine.initial == "walk"


def test_yaml_syntax_error(tmp_path):
    assert problems(tmp_path, "initial: walk\nstates: [a,\n") == [
        "m.fsm.yaml:3:1: (yaml): YAML error: expected the node content, but found '<stream end>'"]


def test_duplicate_keys(tmp_path):
    text = GOOD + "  walk:\n    final: true\n"
    assert problems(tmp_path, text) == [
        "m.fsm.yaml:13:3: states.walk: duplicate key 'walk' (first defined on line 5)"]
    inner = with_lines(("{velocity: 1.0,", "{velocity: 1.0, velocity: 2.0,"))
    assert problems(tmp_path, inner) == [
        "m.fsm.yaml:7:33: states.walk.directive.joystick.velocity: "
        "duplicate key 'velocity' (first defined on line 7)"]


def test_unknown_fields_and_bad_types(tmp_path):
    text = with_lines(("initial: walk", "initial: walk\ntick: fast"),
                      ("    transitions:", "    transition:"),
                      ("    success: true", "    success: yes please"))
    # the misspelt transitions also leave walk without a way out and done unreachable
    assert sorted(problems(tmp_path, text)) == sorted([
        "m.fsm.yaml:4:7: tick: expected number, got 'fast'",
        "m.fsm.yaml:9:5: states.walk.transition: unknown field 'transition' "
        "(did you mean 'transitions'?)",
        "m.fsm.yaml:13:14: states.done.success: expected boolean, got 'yes please'",
        "m.fsm.yaml:6:3: states.walk: no way out: add a transition or mark it final",
        "m.fsm.yaml:11:3: states.done: unreachable from the initial state 'walk'",
    ])


def test_bad_state_name(tmp_path):
    text = with_lines(("  done:", "  2done:"), ("{to: done,", "{to: 2done,"))
    assert problems(tmp_path, text) == [
        "m.fsm.yaml:9:14: states.walk.transitions[0].to: '2done' is not a valid name "
        "(letters, digits and '_', starting with a letter)",
        "m.fsm.yaml:10:3: states.2done: '2done' is not a valid name "
        "(letters, digits and '_', starting with a letter)"]


def test_missing_and_unknown_initial_state(tmp_path):
    assert problems(tmp_path, with_lines(("initial: walk\n", ""))) == [
        "m.fsm.yaml:1:1: (machine): missing 'initial': name the state the machine starts in"]
    assert problems(tmp_path, with_lines(("initial: walk", "initial: wlak"))) == [
        "m.fsm.yaml:3:10: initial: initial state 'wlak' is not defined (did you mean 'walk'?)"]


def test_unknown_transition_target(tmp_path):
    assert problems(tmp_path, with_lines(("{to: done,", "{to: dnoe,"))) == [
        "m.fsm.yaml:9:14: states.walk.transitions[0].to: unknown state 'dnoe' "
        "(did you mean 'done'?)",
        "m.fsm.yaml:10:3: states.done: unreachable from the initial state 'walk'"]


def test_unknown_directive_argument_and_missing_argument(tmp_path):
    assert problems(tmp_path, with_lines(("joystick: {", "joystik: {"))) == [
        "m.fsm.yaml:7:7: states.walk.directive.joystik: unknown directive 'joystik' "
        "(did you mean 'joystick'?)"]
    assert problems(tmp_path, with_lines(("{velocity: 1.0,", "{speed: 1.0,"))) == [
        "m.fsm.yaml:7:18: states.walk.directive.joystick.speed: joystick() has no argument "
        "'speed' (it takes: velocity, heading, height, direction)"]
    text = with_lines(('joystick: {velocity: 1.0, heading: "heading_to(goal)"}',
                       "clip: {speed: 2.0}"))
    assert problems(tmp_path, text) == [
        "m.fsm.yaml:7:7: states.walk.directive.clip: clip() needs argument 'name'"]


def test_unknown_clip_full_and_short_names(tmp_path):
    text = with_lines(('joystick: {velocity: 1.0, heading: "heading_to(goal)"}',
                       "clip: {name: Atk_SlashRigth}"))
    assert problems(tmp_path, text) == [
        "m.fsm.yaml:7:20: states.walk.directive.clip.name: unknown clip 'Atk_SlashRigth' "
        "(did you mean 'Atk_SlashRight'?)"]
    for good in ("Atk_SlashRight", "RL_Avatar_Atk_SlashRight_Motion"):
        path = tmp_path / "ok.fsm.yaml"
        path.write_text(with_lines(('joystick: {velocity: 1.0, heading: "heading_to(goal)"}',
                                    f"clip: {{name: {good}}}")))
        load_file(path, CATALOG)


JOYSTICK = 'joystick: {velocity: 1.0, heading: "heading_to(goal)"}'


def test_a_clip_mask_is_a_preset_name(tmp_path):
    catalog = dataclasses.replace(CATALOG, masks=frozenset({"full", "sword_arm"}))
    text = with_lines((JOYSTICK, "clip: {name: Atk_SlashRight, mask: sword_arn}"))
    assert problems(tmp_path, text, catalog) == [
        "m.fsm.yaml:7:42: states.walk.directive.clip.mask: unknown mask preset 'sword_arn' "
        "(did you mean 'sword_arm'?)"]
    text = with_lines((JOYSTICK, "clip: {name: Atk_SlashRight, mask: 3}"))
    assert problems(tmp_path, text, catalog) == [
        "m.fsm.yaml:7:42: states.walk.directive.clip.mask: expected a mask name, got 3"]
    path = tmp_path / "ok.fsm.yaml"
    path.write_text(with_lines((JOYSTICK, "clip: {name: Atk_SlashRight, mask: sword_arm}")))
    load_file(path, catalog)


def test_unknown_names_and_functions_inside_expressions(tmp_path):
    text = with_lines(('"distance_to(goal) < 0.5"', '"distance_to(gaol) < radius"'),
                      ('"heading_to(goal)"', '"heading_toward(goal)"'))
    assert problems(tmp_path, text) == [
        "m.fsm.yaml:7:43: states.walk.directive.joystick.heading: unknown function "
        "'heading_toward' (did you mean 'heading_to'?)",
        "m.fsm.yaml:9:40: states.walk.transitions[0].guard: unknown name 'gaol' "
        "(did you mean 'goal'?)"]


def test_type_errors(tmp_path):
    text = with_lines(('"distance_to(goal) < 0.5"', '"distance_to(goal) and 3"'),
                      ("{velocity: 1.0,", "{velocity: goal,"))
    assert problems(tmp_path, text) == [
        "m.fsm.yaml:7:28: states.walk.directive.joystick.velocity: expected number, "
        "got vec2: goal",
        "m.fsm.yaml:9:28: states.walk.transitions[0].guard: 'and' needs bool, got number"]
    text = with_lines(('"distance_to(goal) < 0.5"', '"distance_to(goal)"'))
    assert problems(tmp_path, text) == [
        "m.fsm.yaml:9:28: states.walk.transitions[0].guard: expected bool, got number: "
        "distance_to(goal)"]


def test_unreachable_states_and_states_without_a_way_out(tmp_path):
    text = GOOD + "  lost:\n    directive: idle\n"
    assert problems(tmp_path, text) == [
        "m.fsm.yaml:13:3: states.lost: no way out: add a transition or mark it final",
        "m.fsm.yaml:13:3: states.lost: unreachable from the initial state 'walk'"]


def test_final_states_and_their_flags(tmp_path):
    text = with_lines(("  done:\n    final: true\n    success: true\n",
                       "  done:\n    final: true\n    transitions: [{to: walk}]\n"),
                      ("    transitions:\n      - {to: done",
                       "    success: true\n    transitions:\n      - {to: done"))
    assert problems(tmp_path, text) == [
        "m.fsm.yaml:8:5: states.walk.success: 'success' applies to final states only",
        "m.fsm.yaml:11:3: states.done: a final state ends its machine; its transitions never fire"]
    text = with_lines(("    final: true\n    success: true\n", "    directive: idle\n"
                                                             "    transitions: [{to: walk}]\n"))
    assert problems(tmp_path, text) == [
        "m.fsm.yaml:4:1: states: no state is final: the machine can never finish"]


def test_state_timeouts_need_a_target(tmp_path):
    text = with_lines(("    transitions:\n      - {to: done",
                       "    timeout: 2.0\n    transitions:\n      - {to: done"))
    assert problems(tmp_path, text) == [
        "m.fsm.yaml:5:3: states.walk: 'timeout' and 'on_timeout' go together; "
        "'on_timeout' is missing"]
    text = with_lines(("    transitions:\n      - {to: done",
                       "    timeout: 2.0\n    on_timeout: nowhere\n    transitions:\n"
                       "      - {to: done"))
    assert problems(tmp_path, text) == [
        "m.fsm.yaml:9:17: states.walk.on_timeout: unknown state 'nowhere'"]


def test_a_state_needs_exactly_one_of_directive_and_machine(tmp_path):
    text = with_lines(("    directive:\n      joystick: {velocity: 1.0, "
                       "heading: \"heading_to(goal)\"}\n", ""))
    assert problems(tmp_path, text) == [
        "m.fsm.yaml:5:3: states.walk: needs a 'directive' or a 'machine'"]


def test_parameter_and_variable_names(tmp_path):
    text = with_lines(("  goal: [3.0, 4.0]\n",
                       "  goal: [3.0, 4.0]\n  speed: 1.0\n  distance_to: 2.0\n"
                       "variables:\n  goal: 0\n  pi: 1.0\n"))
    assert problems(tmp_path, text) == [
        "m.fsm.yaml:3:3: parameters.speed: 'speed' is a built-in name; choose another",
        "m.fsm.yaml:4:3: parameters.distance_to: 'distance_to' is a built-in name; "
        "choose another",
        "m.fsm.yaml:6:3: variables.goal: 'goal' is already a parameter",
        "m.fsm.yaml:7:3: variables.pi: 'pi' is a built-in name; choose another"]


def test_actions(tmp_path):
    text = with_lines(("parameters:", "variables:\n  count: 0\n  seen: false\nparameters:"),
                      ("    transitions:\n      - {to: done",
                       "    on_entry:\n"
                       "      - set: {count: \"count + 1\", cnt: 1, goal: [0, 0]}\n"
                       "      - set: {seen: count}\n"
                       "      - log: \"at {pos} after {count + seen}\"\n"
                       "    transitions:\n      - {to: done"))
    assert problems(tmp_path, text) == [
        "m.fsm.yaml:12:35: states.walk.on_entry[0].set.cnt: 'cnt' is not a declared variable "
        "(did you mean 'count'?)",
        "m.fsm.yaml:12:43: states.walk.on_entry[0].set.goal: 'goal' is a parameter "
        "(read-only); declare a variable",
        "m.fsm.yaml:13:21: states.walk.on_entry[1].set.seen: expected bool, got number: count",
        "m.fsm.yaml:14:39: states.walk.on_entry[2].log: cannot apply '+' to number and bool"]


def test_sub_machines_by_file_and_inline(tmp_path):
    (tmp_path / "leg.fsm.yaml").write_text(GOOD)
    text = with_lines(("    directive:\n      joystick: {velocity: 1.0, "
                       "heading: \"heading_to(goal)\"}\n",
                       "    machine: leg.fsm.yaml\n    with: {goal: \"vec2(1, 2)\", gaol: 1.0,"
                       " }\n"),
                      ('"distance_to(goal) < 0.5"', '"sub_done and sub_success"'))
    assert problems(tmp_path, text) == [
        "m.fsm.yaml:7:32: states.walk.with.gaol: the sub-machine has no parameter 'gaol' "
        "(did you mean 'goal'?)"]
    text = with_lines(("    directive:\n      joystick: {velocity: 1.0, "
                       "heading: \"heading_to(goal)\"}\n",
                       "    machine:\n      initial: go\n      states:\n"
                       "        go: {directive: idle, "
                       "transitions: [{to: end, guard: \"x > y > 1 and 3\"}]}\n"
                       "        end: {final: true}\n"),
                      ('"distance_to(goal) < 0.5"', '"sub_done"'))
    assert problems(tmp_path, text) == [
        "m.fsm.yaml:9:77: states.walk.machine.states.go.transitions[0].guard: "
        "'and' needs bool, got number"]


def test_problems_inside_a_referenced_file_name_that_file(tmp_path):
    (tmp_path / "leg.fsm.yaml").write_text(with_lines(("initial: walk", "initial: wlak")))
    text = with_lines(("    directive:\n      joystick: {velocity: 1.0, "
                       "heading: \"heading_to(goal)\"}\n", "    machine: leg.fsm.yaml\n"),
                      ('"distance_to(goal) < 0.5"', '"sub_done"'))
    assert problems(tmp_path, text) == [
        "leg.fsm.yaml:3:10: initial: initial state 'wlak' is not defined (did you mean 'walk'?)"]


def test_missing_and_cyclic_machine_files(tmp_path):
    state = ("    directive:\n      joystick: {velocity: 1.0, heading: \"heading_to(goal)\"}\n")
    text = with_lines((state, "    machine: nowhere.fsm.yaml\n"),
                      ('"distance_to(goal) < 0.5"', '"sub_done"'))
    found = problems(tmp_path, text)
    assert len(found) == 1 and found[0].startswith(
        "m.fsm.yaml:6:14: states.walk.machine: machine file not found: ")
    (tmp_path / "a.fsm.yaml").write_text(with_lines((state, "    machine: b.fsm.yaml\n")))
    (tmp_path / "b.fsm.yaml").write_text(with_lines((state, "    machine: a.fsm.yaml\n")))
    found = problems(tmp_path, (tmp_path / "a.fsm.yaml").read_text(), name="a.fsm.yaml")
    assert "b.fsm.yaml:6:14: states.walk.machine: machine files include each other: " \
           "a.fsm.yaml -> b.fsm.yaml -> a.fsm.yaml" in found


def test_every_problem_is_reported_at_once(tmp_path):
    text = """\
    parameters:
      goal: [3.0, 4.0]
    initial: walk
    states:
      walk:
        directive:
          joystick: {velocity: 1.0, heading: "heading_to(goal)", colour: red}
        transitions:
          - {to: done, guard: "distance_to(goal) and 3"}
          - {to: nowhere, guard: fallen}
      done:
        final: true
        success: true
      slash:
        directive: {clip: {name: Atk_Nope}}
        trasitions: []
      walk:
        final: true
    """
    found = problems(tmp_path, text)
    assert found == [
        "m.fsm.yaml:7:62: states.walk.directive.joystick.colour: joystick() has no argument "
        "'colour' (it takes: velocity, heading, height, direction)",
        "m.fsm.yaml:9:28: states.walk.transitions[0].guard: 'and' needs bool, got number",
        "m.fsm.yaml:10:14: states.walk.transitions[1].to: unknown state 'nowhere'",
        "m.fsm.yaml:14:3: states.slash: no way out: add a transition or mark it final",
        "m.fsm.yaml:14:3: states.slash: unreachable from the initial state 'walk'",
        "m.fsm.yaml:15:30: states.slash.directive.clip.name: unknown clip 'Atk_Nope' "
        "(did you mean 'Atk_Spin'?)",
        "m.fsm.yaml:16:5: states.slash.trasitions: unknown field 'trasitions' "
        "(did you mean 'transitions'?)",
        "m.fsm.yaml:17:3: states.walk: duplicate key 'walk' (first defined on line 5)",
    ]


def test_error_text_and_strings_without_files():
    error = FSMValidationError([Diagnostic("b.yaml", 2, 1, "x", "second"),
                                Diagnostic("a.yaml", 9, 4, "y", "first")])
    assert str(error) == "a.yaml:9:4: y: first\nb.yaml:2:1: x: second"
    with pytest.raises(FSMValidationError) as info:
        load(GOOD.replace("initial: walk", "initial: nope"), file="inline.yaml")
    assert str(info.value).startswith("inline.yaml:3:10: initial: ")


def test_without_a_catalog_directives_and_clips_are_not_checked(tmp_path):
    path = tmp_path / "m.fsm.yaml"
    path.write_text(with_lines(("joystick: {velocity: 1.0,", "anything: {velocity: 1.0,")))
    load_file(path, Catalog())
    with pytest.raises(FSMValidationError, match="unknown directive 'anything'"):
        load_file(path, CATALOG)


def test_cli_validate(tmp_path):
    good, bad = tmp_path / "good.fsm.yaml", tmp_path / "bad.fsm.yaml"
    good.write_text(GOOD)
    bad.write_text(with_lines(("initial: walk", "initial: wlak"), ("{to: done,", "{to: dnoe,")))
    result = CliRunner().invoke(fsm_cli, ["validate", str(good)])
    assert result.exit_code == 0 and "ok (2 states)" in result.output
    result = CliRunner().invoke(fsm_cli, ["validate", str(bad)])
    assert result.exit_code == 1
    assert f"{bad.resolve()}:3:10: initial: initial state 'wlak' is not defined" in result.output
    assert f"{bad.resolve()}:9:14: states.walk.transitions[0].to: unknown state 'dnoe'" \
        in result.output
