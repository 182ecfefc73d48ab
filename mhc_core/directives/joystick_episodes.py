"""Synthetic joystick episodes: a training episode whose root channels are a sequence of joystick
commands (builders.joystick: constant velocity, heading and height, a new command every few
seconds) instead of a clip's root motion.

Why: under the joystick the executor, the FSMs and the planner give, the controller trained on
clip root motion alone moved at 0.4-0.6 of the commanded speed and turned late under a slash
(model card, curriculum step 5). The clips' root channels oscillate with every stride and never
hold a heading apart from the walk's direction; the commands the controller is driven by do. The
upper body (joystick_upper masks) still comes from the entry's clip, so a slash is paired with a
walk in any direction, which is what an FSM's combine(slash, joystick) asks for.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mhc_core import rotations as R
from mhc_core.directives.layout import LAYOUT

# m, a joystick's pelvis height: the data's median over its walks, runs, turns and idles (0.726;
# 0.719 over all 87 clips). It was 0.89, above every walk the controller learnt from: there the shipped
# checkpoint leans into a faster walk and falls in 12 of 20 20-s episodes (0 at 0.73; model card).
STAND_HEIGHT = 0.73


@dataclass(frozen=True)
class JoystickEpisodes:
    prob: float = 0.0  # chance that an episode's root channels are joystick commands (0: the paper's episodes)
    masks: tuple[str, ...] = ("root", "joystick_upper")  # mask presets such an episode samples from
    command_seconds: tuple[float, float] = (1.5, 3.0)  # each command lasts uniform(lo, hi) s
    stand_prob: float = 0.15  # a command with zero velocity
    speed: tuple[float, float] = (0.3, 1.6)  # m/s, forward commands
    side_speed: tuple[float, float] = (0.3, 1.2)  # m/s, backward and sideways commands
    # Direction of travel relative to the heading: forward, backward, left, right (the data's walks and runs)
    direction_probs: tuple[float, float, float, float] = (0.6, 0.14, 0.13, 0.13)
    crouch_prob: float = 0.15  # a command with the pelvis lowered
    crouch_height: tuple[float, float] = (0.5, 0.65)  # m

    def __post_init__(self):
        p = np.asarray(self.direction_probs, float)
        if not 0.0 <= self.prob <= 1.0:
            raise ValueError(f"joystick.prob must be in [0, 1], got {self.prob}")
        if p.shape != (4,) or (p < 0).any() or not np.isclose(p.sum(), 1.0):
            raise ValueError(f"joystick.direction_probs must be 4 probabilities summing to 1, got {self.direction_probs}")
        for name in ("command_seconds", "speed", "side_speed", "crouch_height"):
            lo, hi = getattr(self, name)
            if not 0 < lo <= hi:
                raise ValueError(f"joystick.{name} must be (lo, hi) with 0 < lo <= hi, got {(lo, hi)}")


def command_sequence(rng: np.random.Generator, cfg: JoystickEpisodes, n_steps: int, fps: float,
                     start_heading: float, stand_height: float) -> np.ndarray:
    """(n_steps, 4) rows of (velocity, direction, heading, height): piecewise-constant commands,
    the first heading relative to `start_heading`, each later one relative to the one before."""
    out = np.empty((n_steps, 4))
    t, heading = 0, start_heading
    offsets = (0.0, np.pi, np.pi / 2, -np.pi / 2)
    while t < n_steps:
        k = min(n_steps - t, max(1, int(round(rng.uniform(*cfg.command_seconds) * fps))))
        heading = float(R.wrap_angle(heading + rng.uniform(-np.pi, np.pi)))
        way = int(rng.choice(4, p=cfg.direction_probs))
        speed = 0.0 if rng.random() < cfg.stand_prob else rng.uniform(*(cfg.speed if way == 0 else cfg.side_speed))
        height = rng.uniform(*cfg.crouch_height) if rng.random() < cfg.crouch_prob else stand_height
        out[t:t + k] = (speed, heading + offsets[way], heading, height)
        t += k
    return out


def write_commands(values: np.ndarray, commands: np.ndarray) -> np.ndarray:
    """Write the commands into the root channels of directive values (L, D), in place, as
    builders.joystick does: height, yaw-only orientation, planar velocity, zero angular velocity."""
    sl = LAYOUT.slices
    speed, direction, heading, height = commands.T
    values[:, sl["root_z"]] = height[:, None]
    values[:, sl["root_rot"]] = R.quat_to_6d(R.yaw_quat(heading))
    values[:, sl["root_linvel"]] = np.stack([speed * np.cos(direction), speed * np.sin(direction), np.zeros_like(speed)], -1)
    values[:, sl["root_angvel"]] = 0.0
    return values
