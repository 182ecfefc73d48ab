"""TEST STAND-IN for the planner's tests: a batched point-mass executor. Not the controller.

PointMassBatch has the batched interface of mhc_core.executor.MHCExecutor (n, control_dt,
reset_batch, execute_batch) and, for n == 1, the Executor protocol (reset, execute) the FSM
runner uses. Each humanoid is tests/test_fsm_standins.PointMassExecutor (a point that faces a
joystick's heading and moves at its velocity), reporting qpos = (x, y, z, heading) and, when
`speed_noise` > 0, with its speed scaled by a seeded random factor per decision, so collected
data are not exactly repeatable moves. The directive builders are test_fsm_standins.REGISTRY.
The tests at the bottom pin the stand-in's behaviour.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from mhc_core.executor_api import HumanoidState, StepResult
from test_fsm_standins import REGISTRY, PointMassExecutor, StubDirective, joystick

__all__ = ["PointMassBatch", "REGISTRY", "make_standin"]


class _Unit(PointMassExecutor):
    def state(self) -> HumanoidState:
        s = super().state()
        qpos = np.array([*self.pos, self.heading])
        return HumanoidState(time=s.time, root_pos=s.root_pos, heading=s.heading,
                             root_vel=s.root_vel, fallen=s.fallen, qpos=qpos,
                             qvel=np.array([*self.vel, 0.0]))


class PointMassBatch:
    """TEST STAND-IN for MHCExecutor(n=N): N independent point masses."""

    control_dt = 1.0 / 30.0

    def __init__(self, n: int = 1, seed: int = 0, speed_noise: float = 0.0):
        self.n, self.speed_noise = n, speed_noise
        self.rng = np.random.default_rng(seed)
        self.units = [_Unit() for _ in range(n)]
        self.resets = 0
        self.reset_batch()

    def reset_batch(self, positions=None, headings=None, poses=None, seed=None):
        if seed is not None:
            self.rng = np.random.default_rng(seed)
        positions = np.zeros((self.n, 2)) if positions is None else np.asarray(positions)
        headings = np.zeros(self.n) if headings is None else np.asarray(headings)
        poses = [None] * self.n if poses is None else list(poses)
        self.resets += 1
        return [u.reset(seed=seed, position=tuple(p), heading=float(h), pose=pose)
                for u, p, h, pose in zip(self.units, positions.reshape(self.n, 2), headings,
                                         poses)]

    def execute_batch(self, directives, duration):
        if len(directives) != self.n:
            raise ValueError(f"execute_batch needs {self.n} directives, got {len(directives)}")
        return [self._execute(u, d, duration) for u, d in zip(self.units, directives)]

    def _execute(self, unit: _Unit, directive, duration) -> StepResult:
        if self.speed_noise and isinstance(directive, StubDirective) \
                and directive.kind == "joystick":
            factor = 1.0 + self.speed_noise * self.rng.uniform(-1, 1)
            directive = joystick(**{**directive.args,
                                    "velocity": directive.args["velocity"] * factor})
        return unit.execute(directive, duration)

    # the single-humanoid Executor protocol (fsm.runner)
    def reset(self, seed=None, position=(0.0, 0.0), heading=0.0, pose=None):
        return self.reset_batch([position] * self.n, [heading] * self.n, [pose] * self.n,
                                seed)[0]

    def execute(self, directive, duration):
        return self.execute_batch([directive] * self.n, duration)[0]


def make_standin(speed_noise: float = 0.05):
    """An executor factory for planning.cli.run_plan: (n, seed) -> PointMassBatch."""
    return lambda n, seed: PointMassBatch(n=n, seed=seed, speed_noise=speed_noise)


# ----------------------------------------------------------------------------- the stand-in

def test_batch_moves_each_humanoid_by_its_own_joystick():
    ex = PointMassBatch(n=2)
    ex.reset_batch([(0, 0), (1, 1)], [0.0, math.pi / 2])
    out = ex.execute_batch([joystick(velocity=1.0, heading=0.0),
                            joystick(velocity=2.0, heading=math.pi / 2)], 0.5)
    assert out[0].state.root_pos[:2] == pytest.approx([0.5, 0.0])
    assert out[1].state.root_pos[:2] == pytest.approx([1.0, 2.0])
    assert out[1].state.qpos[3] == pytest.approx(math.pi / 2)
    assert out[0].state.time == pytest.approx(0.5)


def test_speed_noise_is_seeded_and_bounded():
    def run(seed):
        ex = PointMassBatch(n=3, speed_noise=0.1)
        ex.reset_batch(seed=seed)
        return [r.state.root_pos[0] for r in ex.execute_batch([joystick(velocity=1.0)] * 3, 1.0)]
    assert run(4) == run(4) and run(4) != run(5)
    assert all(0.9 - 1e-9 <= x <= 1.1 + 1e-9 for x in run(4))


def test_single_humanoid_protocol():
    ex = PointMassBatch(n=1)
    ex.reset(position=(2.0, 0.0), heading=1.0)
    result = ex.execute(joystick(velocity=0.0, heading=1.0), 0.2)
    assert result.state.root_pos[:2] == pytest.approx([2.0, 0.0])
    assert result.state.heading == pytest.approx(1.0)
    assert "joystick" in REGISTRY
