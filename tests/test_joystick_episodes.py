"""Synthetic joystick episodes: training episodes whose root channels are joystick commands."""
import numpy as np
import pytest

from mhc_core import rotations as R
from mhc_core.directives.builders import STAND_HEIGHT, joystick
from mhc_core.directives.episodes import ClipDirectives, DirectiveBank, EpisodeConfig
from mhc_core.directives.joystick_episodes import JoystickEpisodes, command_sequence
from mhc_core.directives.layout import LAYOUT
from mhc_core.directives.masks import preset

SL = LAYOUT.slices


def _bank(lib, js: JoystickEpisodes, size=4):
    cfg = EpisodeConfig(joystick=js)
    return cfg, DirectiveBank(ClipDirectives(lib), cfg, np.random.default_rng(0), size=size)


def test_the_joystick_builder_writes_what_its_arguments_say():
    d = joystick(1.2, heading=0.5, height=0.6, direction=0.5 + np.pi / 2, seconds=1)
    v = d.values
    assert np.allclose(v[:, SL["root_z"]], 0.6)
    assert np.allclose(v[:, SL["root_linvel"]], [1.2 * np.cos(0.5 + np.pi / 2), 1.2 * np.sin(0.5 + np.pi / 2), 0], atol=1e-6)
    assert np.allclose(v[:, SL["root_rot"]], R.quat_to_6d(R.yaw_quat(np.array([0.5]))), atol=1e-6)
    assert np.allclose(v[:, SL["root_angvel"]], 0)
    assert (d.mask == preset("root")).all()


def test_commands_are_piecewise_constant_with_durations_speeds_and_heights_in_range():
    js = JoystickEpisodes(prob=1.0, crouch_prob=0.5, stand_prob=0.2)
    c = command_sequence(np.random.default_rng(3), js, 3000, 30.0, 0.0, STAND_HEIGHT)
    change = np.flatnonzero((np.diff(c, axis=0) != 0).any(1)) + 1
    runs = np.diff(np.concatenate([[0], change, [len(c)]]))
    assert runs[:-1].min() >= round(1.5 * 30) and runs.max() <= round(3.0 * 30)
    speed, direction, heading, height = c.T
    assert ((speed == 0) | ((speed >= 0.3) & (speed <= 1.6))).all()
    assert 0.1 < (speed == 0).mean() < 0.3
    crouched = height != STAND_HEIGHT
    assert ((height[crouched] >= 0.5) & (height[crouched] <= 0.65)).all() and 0.3 < crouched.mean() < 0.7
    offsets = np.round(R.wrap_angle(direction - heading), 6)
    assert set(np.unique(offsets)) <= {0.0, round(np.pi / 2, 6), round(-np.pi / 2, 6), round(np.pi, 6), round(-np.pi, 6)}
    assert (offsets == 0).mean() > 0.4  # forward is the most common direction


def test_a_joystick_episode_is_a_clip_start_with_commanded_root_channels(lib):
    js = JoystickEpisodes(prob=1.0)
    cfg, bank = _bank(lib, js)
    upper = preset("joystick_upper")
    for seed in range(12):
        start = bank.draw(np.random.default_rng(seed), cfg)
        assert start.label.startswith("joystick:")
        assert not (start.mask & ~upper).any()  # only joystick channels and the clip's upper body
        assert not start.mask[SL["root_xy"]].any() and not start.mask[SL["global_pos"]].any()
        v = start.values
        speed = np.linalg.norm(v[:, SL["root_linvel"]][:, :2], axis=1)
        assert ((speed < 1e-5) | ((speed > 0.3 - 1e-5) & (speed < 1.6 + 1e-5))).all()
        assert np.allclose(v[:, SL["root_linvel"]][:, 2], 0) and np.allclose(v[:, SL["root_angvel"]], 0)
        # a new command every 1.5-3 s: few distinct velocity rows over a 10 s episode
        assert 3 <= len(np.unique(v[:, SL["root_linvel"]], axis=0)) <= 8
    # the same seed draws the same episode
    a, b = bank.draw(np.random.default_rng(7), cfg), bank.draw(np.random.default_rng(7), cfg)
    assert np.array_equal(a.values, b.values) and a.label == b.label


def test_joystick_prob_zero_draws_the_papers_episodes_unchanged(lib):
    cfg, bank = _bank(lib, JoystickEpisodes(prob=0.0))
    plain = EpisodeConfig()
    for seed in range(4):
        a = bank.draw(np.random.default_rng(seed), cfg)
        b = bank.draw(np.random.default_rng(seed), plain)
        assert np.array_equal(a.values, b.values) and a.label == b.label


def test_joystick_episodes_are_configuration_with_checked_values(tmp_path):
    from mhc_core import config as config_io
    from mhc_core.training.config import TrainConfig

    good = tmp_path / "good.yaml"
    good.write_text("env:\n  episode:\n    joystick: {prob: 0.4, crouch_height: [0.5, 0.6], masks: [root]}\n")
    js = config_io.load(TrainConfig, good).env.episode.joystick
    assert js.prob == 0.4 and tuple(js.crouch_height) == (0.5, 0.6) and tuple(js.masks) == ("root",)
    for bad in ("{prob: 1.5}", "{direction_probs: [0.5, 0.5, 0.5, 0.5]}", "{speed: [1.0, 0.5]}"):
        f = tmp_path / "bad.yaml"
        f.write_text(f"env:\n  episode:\n    joystick: {bad}\n")
        with pytest.raises((config_io.ConfigError, ValueError), match="joystick"):
            config_io.load(TrainConfig, f)


def test_a_training_env_with_joystick_episodes_steps_and_ends_when_the_path_is_left(lib):
    from mhc_core.sim.env import EnvConfig, MHCEnv

    cfg = EnvConfig(n_envs=4, bank_size=4, fallen_init_prob=0.0, max_path_error=1.0,
                    episode=EpisodeConfig(joystick=JoystickEpisodes(prob=1.0, stand_prob=0.0, speed=(1.5, 1.6),
                                                                    direction_probs=(1.0, 0.0, 0.0, 0.0))))
    env = MHCEnv(cfg, lib)
    try:
        env.reset()
        assert all(label.startswith("joystick:") for label in env.labels)
        ended = np.zeros(4, bool)
        for _ in range(60):  # zero actions hold the pose: a 1.5 m/s path leaves it behind within 2 s
            out = env.step(np.zeros((4, env.model.nu), np.float32))
            assert np.isfinite(out.obs).all() and np.isfinite(out.reward).all()
            ended |= out.terminated
        assert ended.all()
    finally:
        env.close()
