"""The machines in tasks/: they validate against the real builder signatures and clip names,
and do what they describe on the point-mass stand-in."""
import math
from pathlib import Path

import numpy as np
import pytest

from fsm.compiler import Catalog
from fsm.io import load_file
from fsm.runner import Runner
from mhc_core.directives.masks import PRESETS
from test_fsm_standins import REAL_CLIPS, REGISTRY, PointMassExecutor, _parts

TASKS = Path(__file__).resolve().parent.parent / "tasks"
REQUIRED = ["go_to_location", "a1_slash_walk_fall", "a2_crouch_walk_backwards",
            "patrol_taunt", "run_stop_slash", "get_up_and_stand"]

needs_dataset = pytest.mark.skipif(not REAL_CLIPS, reason="motion dataset not on this machine")
REAL = Catalog(registry=REGISTRY, clips=REAL_CLIPS, masks=frozenset(PRESETS))


def run(task, seed=0, executor=None, **overrides):
    machine = load_file(TASKS / f"{task}.fsm.yaml", REAL)
    executor = executor or PointMassExecutor()
    return Runner(machine, executor, REAL).run_episode(seed, overrides), executor


def states_visited(record, machine=None):
    return [t.target for t in record.transitions if t.machine == (machine or record.machine)]


class StaysCrouched(PointMassExecutor):
    """A point mass that gets up only to a crouch (pelvis 0.56 m, as the shipped checkpoint often
    does under idle) and stands only when a joystick asks for the pelvis at 0.85 m or higher.
    reset(pose="fallen") starts it on the ground."""

    CROUCH = 0.56

    def reset(self, seed=None, position=(0.0, 0.0), heading=0.0, pose=None):
        super().reset(seed, position, heading, pose)
        self.crouched = False
        if pose == "fallen":
            self.fallen, self.down_since, self.pos[2] = True, 0.0, 0.2
        return self.state()

    def step(self, directive, events):
        was_down = self.fallen
        super().step(directive, events)
        lower = _parts(directive)[1]
        if was_down and not self.fallen:
            self.crouched = True
        if lower is not None and lower.kind == "joystick" and (lower.args["height"] or 0.0) >= 0.85:
            self.crouched = False
        if self.crouched:
            self.pos[2] = self.CROUCH


def test_the_required_tasks_exist():
    present = {p.name[: -len(".fsm.yaml")] for p in TASKS.glob("*.fsm.yaml")}
    assert set(REQUIRED) <= present


@needs_dataset
@pytest.mark.parametrize("task", sorted(p.name for p in TASKS.glob("*.fsm.yaml")))
def test_tasks_validate_against_real_signatures_and_clips(task):
    machine = load_file(TASKS / task, REAL)
    assert machine.states and machine.initial in machine.states


@needs_dataset
def test_go_to_location_stops_within_half_a_metre():
    record, _ = run("go_to_location", goal=[-3.0, 2.0])
    end = np.array(record.trajectory.position[-1][:2])
    assert record.success and np.linalg.norm(end - [-3.0, 2.0]) < 0.5


@needs_dataset
def test_a1_slashes_while_walking_then_falls_and_gets_up():
    record, executor = run("a1_slash_walk_fall")
    assert record.success
    visited = states_visited(record)
    assert visited[-3:] == ["fall", "get_up", "standing"]
    assert {"slash_right", "slash_left"} <= set(visited[:-3])
    walking = [d for d in executor.directives if d.kind == "combine"]
    assert {d.args["upper"].args["name"] for d in walking} == {
        "RL_Avatar_Atk_SlashRight_Motion", "RL_Avatar_Atk_SlashLeft_Motion"}
    assert all(d.args["lower"].args["velocity"] == 1.0 for d in walking)
    assert "slashes" in record.messages[0]["message"]
    assert visited[0] == "face_goal"  # it faces the goal before it sets off


@needs_dataset
def test_get_up_and_stand_asks_for_a_taller_pelvis_once_off_the_ground():
    record, executor = run("get_up_and_stand", executor=StaysCrouched())
    assert executor.resets[0]["pose"] == "fallen"
    assert record.success and states_visited(record) == ["get_off_the_ground", "stand_up", "standing"]
    assert executor.pos[2] > 0.7
    # asked only for the standing height, it stays crouched until the machine's timeout
    record, _ = run("get_up_and_stand", executor=StaysCrouched(), rise_height=0.726)
    assert not record.success and record.trajectory.time[-1] == pytest.approx(10.0)


@needs_dataset
def test_a1_stands_up_from_a_crouch_after_the_fall():
    record, _ = run("a1_slash_walk_fall", executor=StaysCrouched())
    assert record.success and states_visited(record)[-3:] == ["fall", "get_up", "standing"]
    assert "stand_up" in states_visited(record, "a1_slash_walk_fall/get_up")


class SlashDrift(PointMassExecutor):
    """A point mass that, while slashing, veers off by 0.6 rad/s instead of taking the commanded
    heading (the shipped controller turns far worse slashing than standing)."""

    def step(self, directive, events):
        veer = directive.kind == "combine"
        heading = self.heading
        super().step(directive, events)
        if veer and not self.fallen:
            self.pos -= self.vel * self.control_dt  # undo the commanded motion: go where it faces instead
            self.heading = heading + 0.6 * self.control_dt
            speed = float(np.linalg.norm(self.vel[:2]))
            self.vel[:2] = speed * np.array([math.cos(self.heading), math.sin(self.heading)])
            self.pos += self.vel * self.control_dt


@needs_dataset
def test_a1_faces_the_goal_again_between_slashes_when_off_course():
    record, _ = run("a1_slash_walk_fall", executor=SlashDrift(), goal=[8.0, 0.0])
    visited = states_visited(record)
    assert record.success
    again = [i for i, state in enumerate(visited) if state == "face_goal" and i > 0]
    assert again and all(visited[i - 1] in ("slash_right", "slash_left") for i in again)
    record, _ = run("a1_slash_walk_fall", executor=SlashDrift(), goal=[8.0, 0.0], off_course=100.0)
    assert not record.success  # never re-aiming, the veering point mass misses the goal


@needs_dataset
def test_a2_crouch_walks_toward_the_goal_facing_away():
    record, executor = run("a2_crouch_walk_backwards")
    assert record.success
    visited = states_visited(record)
    assert visited[0] == "turn_away" and "crouch_swing" in visited  # back to the goal before it sets off
    walking = [d for d in executor.directives if d.kind == "combine"]
    assert walking
    for directive in walking:
        lower, upper = directive.args["lower"].args, directive.args["upper"].args
        assert lower["height"] == 0.55 and upper["name"] == "RL_Avatar_Standoff_Swing_Motion"
        # facing is the travel direction turned around
        assert math.cos(lower["heading"] - lower["direction"]) == pytest.approx(-1.0)
    assert np.linalg.norm(np.array(record.trajectory.position[-1][:2]) - [4.0, 2.0]) < 0.6


class FallsOnceSwinging(PointMassExecutor):
    """A point mass that falls once, 1.5 s into crouch-walking while swinging, and gets up
    recover_seconds (default 1 s) later."""

    def step(self, directive, events):
        super().step(directive, events)
        swinging = directive.kind == "combine"
        if swinging and not getattr(self, "fell_once", False) and self.time > 1.5:
            self.fell_once, self.fallen, self.down_since = True, True, self.time
            events.add("fallen")


@needs_dataset
def test_a2_gets_up_after_a_fall_and_carries_on():
    record, _ = run("a2_crouch_walk_backwards", executor=FallsOnceSwinging(), goal=[6.0, 0.0])
    visited = states_visited(record)
    assert record.success
    i = visited.index("get_up")
    assert visited[i - 1] == "crouch_swing" and visited[i + 1] == "turn_away" and "crouch_swing" in visited[i + 1:]
    assert states_visited(record, "a2_crouch_walk_backwards/get_up")[-1] == "standing"
    assert any("fall 1" in m["message"] for m in record.messages)


@needs_dataset
def test_a2_tries_the_get_up_again_when_it_does_not_stand_in_time():
    # down 12 s after its fall: the get-up sub-machine's 10 s run out once, not the episode
    record, _ = run("a2_crouch_walk_backwards", executor=FallsOnceSwinging(recover_seconds=12.0), goal=[6.0, 0.0])
    visited = states_visited(record)
    assert record.success
    i = visited.index("get_up")
    assert visited[i + 1] == "get_up_again" and visited[i + 2] == "turn_away"
    assert states_visited(record, "a2_crouch_walk_backwards/get_up_again")[-1] == "standing"
    messages = [m["message"] for m in record.messages]
    assert any("fall 1" in m for m in messages) and not any("fall 2" in m for m in messages)  # one fall
    assert any("getting up again" in m for m in messages)


@needs_dataset
def test_run_stop_slash_stops_short_then_slashes():
    record, executor = run("run_stop_slash")
    assert record.success and states_visited(record) == ["run", "stop", "slash", "done"]
    goal = np.array([6.0, -2.0])
    slash_at = record.trajectory.position[-1][:2]
    assert 1.0 < np.linalg.norm(goal - slash_at) < 1.5
    assert max(d.args["velocity"] for d in executor.directives if d.kind == "joystick") == 3.0


@needs_dataset
def test_patrol_taunts_at_every_waypoint():
    record, _ = run("patrol_taunt")
    assert record.success
    assert [t for t in states_visited(record) if t.startswith("taunt")] == [
        "taunt_a", "taunt_b", "taunt_c"]
    assert [m["message"].split(" at ")[0] for m in record.messages] == [
        "taunt 1", "taunt 2", "taunt 3"]
    legs = {t.machine for t in record.transitions if "/" in t.machine}
    assert legs == {"patrol_taunt/leg_a", "patrol_taunt/leg_b", "patrol_taunt/leg_c"}
