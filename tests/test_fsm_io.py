"""Round trip: a machine loaded and dumped again is the same machine."""
import copy
from pathlib import Path

import pytest

from fsm.io import dump, load, load_file, save
from fsm.model import Directive, Log, Machine, SetVariables, Start, State, Transition
from test_fsm_standins import CATALOG

TASKS = Path(__file__).resolve().parent.parent / "tasks"

EVERYTHING = """\
name: everything
description: uses every field of the format
parameters:
  goal: [3, 4]
  target: [1.0, 2.0, 0.5]
  speed_up: true
  radius: 0.5
variables:
  visits: 0
  last: [0.0, 0.0]
start:
  position: "vec2(uniform(-1, 1), 0)"
  heading: 0.25
  pose: RL_Avatar_Idle_Ready_Motion
tick: 0.2
timeout: 25
initial: approach
states:
  approach:
    description: crouch toward the goal while slashing
    directive:
      combine:
        upper: {clip: {name: Atk_SlashRight, speed: 1.5}}
        lower:
          joystick:
            velocity: "2.0 if speed_up else 1.0"
            direction: "heading_to(goal)"
            heading: "angle_wrap(heading_to(goal) + pi)"
            height: 0.55
    on_entry:
      - set: {visits: "visits + 1", last: [x, "y + 1"]}
      - log: "entering at {pos} (visit {visits})"
    on_exit:
      - log: leaving
    transitions:
      - {to: approach, guard: clip_finished}
      - {to: nested, guard: "distance_to(goal) < radius"}
      - {to: failed, guard: true}
    timeout: 10.0
    on_timeout: failed
  nested:
    machine:
      name: inner
      parameters: {spot: [0.0, 0.0]}
      initial: go
      states:
        go:
          directive: {joystick: {velocity: 1.0, heading: "heading_to(spot)"}}
          transitions: [{to: there, guard: "distance_to(spot) < 0.3"}]
        there: {final: true, success: true}
    with: {spot: "vec2(target[0], target[1])"}
    transitions:
      - {to: done, guard: "sub_done and sub_success"}
  done:
    directive: idle
    final: true
    success: true
  failed:
    final: true
"""


def test_a_machine_using_every_field_round_trips():
    machine = load(EVERYTHING, catalog=CATALOG)
    text = dump(machine)
    again = load(text, catalog=CATALOG)
    assert again == machine
    assert dump(again) == text  # the dumped text is a fixed point


def test_round_trip_keeps_what_matters():
    machine = load(dump(load(EVERYTHING, catalog=CATALOG)), catalog=CATALOG)
    approach = machine.states["approach"]
    assert list(machine.states) == ["approach", "nested", "done", "failed"]  # order kept
    assert [t.guard for t in approach.transitions] == [
        "clip_finished", "distance_to(goal) < radius", "True"]
    assert approach.directive.args["lower"].args["height"] == 0.55
    assert approach.directive.args["upper"] == Directive("clip", {"name": "Atk_SlashRight",
                                                                  "speed": 1.5})
    assert approach.on_entry[0] == SetVariables({"visits": "visits + 1", "last": ["x", "y + 1"]})
    assert machine.states["nested"].machine.states["there"].success
    assert machine.start == Start("vec2(uniform(-1, 1), 0)", 0.25, "RL_Avatar_Idle_Ready_Motion")
    assert machine.tick == 0.2 and machine.timeout == 25.0


def test_a_changed_machine_is_not_equal():
    machine = load(EVERYTHING)
    changed = copy.deepcopy(machine)
    changed.states["approach"].transitions[1].guard = "distance_to(goal) < 2 * radius"
    assert changed != machine
    assert load(dump(changed)) == changed


@pytest.mark.parametrize("task", sorted(p.name for p in TASKS.glob("*.fsm.yaml")))
def test_task_files_round_trip(task, tmp_path):
    machine = load_file(TASKS / task, CATALOG)
    # file references stay references, resolved against the directory given
    assert load(dump(machine), base_dir=TASKS, catalog=CATALOG) == machine
    save(machine, tmp_path / task)  # save and load_file agree too (references resolve
    for other in TASKS.glob("*.fsm.yaml"):  # next to the copy)
        if other.name != task:
            (tmp_path / other.name).write_text(other.read_text())
    assert load_file(tmp_path / task, CATALOG) == machine


def test_a_machine_built_in_code_round_trips():
    # what the planner does: build the model, dump it to a file
    machine = Machine(
        name="planned", initial="s0", parameters={"goal": [2.0, 0.0]},
        states={
            "s0": State("s0", directive=Directive("joystick", {"velocity": 1.0,
                                                               "heading": "heading_to(goal)"}),
                        transitions=[Transition("s1", "distance_to(goal) < 0.5")],
                        on_entry=[Log("start")]),
            "s1": State("s1", final=True, success=True),
        })
    assert load(dump(machine), catalog=CATALOG) == machine
