"""The contract between the controller and everything above it (FSM engine, planner).

The executor (mhc_core.executor) implements it with the trained MHC in MuJoCo; tests of the
layers above may implement it with a labelled stand-in. Nothing here imports torch or mujoco.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable, Mapping, Protocol, Sequence

import numpy as np

# Events an execute() call can report.
EVENTS = ("clip_finished", "fallen", "got_up")


@dataclass(frozen=True)
class HumanoidState:
    """What the layers above see of the humanoid after each execute() call (world frame, SI)."""

    time: float  # simulation seconds since reset
    root_pos: np.ndarray  # (3,) pelvis position, z up
    heading: float  # yaw of the pelvis' forward (x) axis, radians, counter-clockwise from +x
    root_vel: np.ndarray  # (3,) pelvis linear velocity
    fallen: bool  # the humanoid is on the ground (a non-foot body touches it, pelvis low)
    body_pos: np.ndarray | None = None  # (17, 3) global body positions, for abstractions
    qpos: np.ndarray | None = None  # raw MuJoCo state, for relabelling and later rewards
    qvel: np.ndarray | None = None


@dataclass(frozen=True)
class StepResult:
    state: HumanoidState
    events: frozenset[str] = field(default_factory=frozenset)  # subset of EVENTS


class DirectiveBuilder(Protocol):
    """A named function returning a directive the executor accepts, e.g. joystick(velocity=1)."""

    def __call__(self, **kwargs: Any) -> Any: ...


class Executor(Protocol):
    control_dt: float  # seconds per control step (1/30)

    def reset(self, seed: int | None = None, position: Sequence[float] = (0.0, 0.0),
              heading: float = 0.0, pose: str | None = None) -> HumanoidState: ...

    def execute(self, directive: Any, duration: float) -> StepResult:
        """Follow `directive` for `duration` seconds of simulation time (whole control steps)."""
        ...


DirectiveRegistry = Mapping[str, Callable[..., Any]]
