"""TEST STAND-INS for the FSM tests: directive builder stubs and a point-mass executor.

Nothing here is the real controller. The builder stubs have the signatures of
mhc_core.directives.builders (so validation is checked against the real argument names);
PointMassExecutor implements mhc_core.executor_api.Executor with a point that follows
joysticks, clips that finish after a fixed time, and fall clips that put it down and let it
get up. The other test_fsm_* modules import them; the tests at the bottom pin the
stand-in's behaviour so the FSM tests rest on something known.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pytest

from fsm.clips import clip_names
from fsm.compiler import Catalog
from mhc_core.executor_api import HumanoidState, StepResult


@dataclass(eq=False)  # identity matters: the runner reuses objects while arguments hold
class StubDirective:
    kind: str
    args: dict[str, Any] = field(default_factory=dict)


def clip(name, start=0.0, speed=1.0, rotation=0.0, mask="full"):
    return StubDirective("clip", dict(name=name, start=start, speed=speed, rotation=rotation, mask=mask))


def joystick(velocity=0.0, heading=0.0, height=None, direction=None):
    return StubDirective("joystick", dict(velocity=velocity, heading=heading, height=height,
                                          direction=direction))


def vr(**targets):
    return StubDirective("vr", targets)


def keypoints(**targets):
    return StubDirective("keypoints", targets)


def combine(upper, lower):
    return StubDirective("combine", dict(upper=upper, lower=lower))


def idle():
    return StubDirective("idle")


REGISTRY = {"clip": clip, "joystick": joystick, "vr": vr, "keypoints": keypoints,
            "combine": combine, "idle": idle}

REAL_CLIPS = clip_names()  # empty when the dataset is not on this machine
# Names the small test machines use; real where the dataset is present.
TEST_CLIPS = REAL_CLIPS or frozenset(
    f"RL_Avatar_{n}_Motion" for n in ("Atk_SlashRight", "Atk_SlashLeft", "Atk_SlashDown",
                                      "Fall_Backward", "Taunt_Roar", "Taunt_PoundChest",
                                      "Taunt_ShieldKnock", "Standoff_Swing", "Idle_Ready"))
CATALOG = Catalog(registry=REGISTRY, clips=TEST_CLIPS)

STANDING_HEIGHT = 0.9


class PointMassExecutor:
    """TEST STAND-IN for the MHC executor (see the module docstring)."""

    control_dt = 1.0 / 30.0

    def __init__(self, clip_seconds: float = 1.0, recover_seconds: float = 1.0):
        self.clip_seconds = clip_seconds  # every clip lasts this long
        self.recover_seconds = recover_seconds  # time on the ground before getting up
        self.resets: list[dict[str, Any]] = []
        self.directives: list[Any] = []  # every directive execute() received

    def reset(self, seed=None, position=(0.0, 0.0), heading=0.0, pose=None) -> HumanoidState:
        self.resets.append(dict(seed=seed, position=tuple(position), heading=heading, pose=pose))
        self.time, self.heading = 0.0, float(heading)
        self.pos = np.array([position[0], position[1], STANDING_HEIGHT], float)
        self.vel = np.zeros(3)
        self.fallen, self.down_since = False, 0.0
        self.clip, self.clip_time, self.clip_done, self.clip_fell = None, 0.0, False, False
        return self.state()

    def state(self) -> HumanoidState:
        return HumanoidState(time=self.time, root_pos=self.pos.copy(), heading=self.heading,
                             root_vel=self.vel.copy(), fallen=self.fallen)

    def execute(self, directive: Any, duration: float) -> StepResult:
        self.directives.append(directive)
        events: set[str] = set()
        for _ in range(int(round(duration / self.control_dt))):
            self.step(directive, events)
        return StepResult(self.state(), frozenset(events))

    def step(self, directive: StubDirective, events: set[str]) -> None:
        self.time += self.control_dt  # events below happen at the end of this step
        upper, lower = _parts(directive)
        self.follow_clip(upper, events)
        if self.fallen and self.time - self.down_since >= self.recover_seconds - 1e-9:
            self.fallen = False
            self.pos[2] = STANDING_HEIGHT  # it stands up
            events.add("got_up")
        self.vel = np.zeros(3)
        if lower is not None and lower.kind == "joystick" and not self.fallen:
            a = lower.args
            direction = a["heading"] if a["direction"] is None else a["direction"]
            self.vel[:2] = a["velocity"] * np.array([math.cos(direction), math.sin(direction)])
            self.heading = float(a["heading"])
            self.pos[2] = STANDING_HEIGHT if a["height"] is None else float(a["height"])
        self.pos += self.vel * self.control_dt
        if self.fallen:
            self.pos[2] = 0.2

    def follow_clip(self, clip_directive: StubDirective | None, events: set[str]) -> None:
        if clip_directive is not self.clip:  # a new directive object restarts the clip
            self.clip, self.clip_time = clip_directive, 0.0
            self.clip_done = self.clip_fell = False
        if clip_directive is None:
            return
        self.clip_time += self.control_dt
        name = clip_directive.args["name"]
        half_way = self.clip_time >= self.clip_seconds / 2 - 1e-9
        if "Fall" in name and not self.clip_fell and half_way:
            self.fallen, self.down_since, self.clip_fell = True, self.time, True
            events.add("fallen")
        if not self.clip_done and self.clip_time >= self.clip_seconds - 1e-9:
            self.clip_done = True
            events.add("clip_finished")


def _parts(directive: StubDirective) -> tuple[StubDirective | None, StubDirective | None]:
    """(the clip being played, the movement directive)."""
    if directive.kind == "combine":
        return directive.args["upper"], directive.args["lower"]
    if directive.kind == "clip":
        return directive, None
    return None, directive


# ----------------------------------------------------------------------------- the stand-in

def test_joystick_moves_along_direction_while_facing_heading():
    ex = PointMassExecutor()
    ex.reset(position=(1.0, 2.0))
    result = ex.execute(joystick(velocity=1.5, heading=math.pi, direction=0.0), 1.0)
    assert result.state.root_pos[:2] == pytest.approx([2.5, 2.0])
    assert result.state.heading == pytest.approx(math.pi)
    assert result.state.time == pytest.approx(1.0)


def test_clip_finishes_once_and_a_new_object_restarts_it():
    ex = PointMassExecutor(clip_seconds=0.5)
    ex.reset()
    slash = clip("RL_Avatar_Atk_SlashRight_Motion")
    assert ex.execute(slash, 0.4).events == frozenset()
    assert ex.execute(slash, 0.2).events == {"clip_finished"}
    assert ex.execute(slash, 0.6).events == frozenset()
    assert ex.execute(clip("RL_Avatar_Atk_SlashRight_Motion"), 0.6).events == {"clip_finished"}


def test_fall_clip_puts_it_down_then_it_gets_up():
    ex = PointMassExecutor(clip_seconds=1.0, recover_seconds=1.0)
    ex.reset()
    fall = clip("RL_Avatar_Fall_Backward_Motion")
    first = ex.execute(fall, 0.6)
    assert first.state.fallen and "fallen" in first.events
    later = ex.execute(idle(), 1.0)
    assert not later.state.fallen and "got_up" in later.events
