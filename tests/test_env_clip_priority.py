"""env.clip_priority: bank entries drawn in proportion to how often their clip's episodes fail."""
import dataclasses

import numpy as np
import pytest

from mhc_core.directives.episodes import EpisodeConfig
from mhc_core.motion.clip import short_name
from mhc_core.sim.env import CLIP_FAILURE_RATE, EnvConfig, MHCEnv

CFG = EnvConfig(n_envs=8, nthread=1, clips=("Atk_SlashRight", "Idle_Ready"), bank_size=16, fallen_init_prob=0.0,
                clip_priority=1.0,
                episode=EpisodeConfig(length=10, mask_presets=("full",), joint_mask_prob=0.0, mplus_prob=0.0,
                                      one_segment=True))


def _entry_clips(env):
    return [short_name(segs[0][0]) for segs in env.bank.segments]


def test_entries_are_drawn_by_their_clips_failure_shares():
    env = MHCEnv(CFG)
    try:
        clips = _entry_clips(env)
        assert set(clips) == {"Atk_SlashRight", "Idle_Ready"}
        np.testing.assert_allclose(env.entry_weights(), 1 / CFG.bank_size)  # nothing learnt: uniform
        label = {short_name(segs[0][0]): segs[0][0] for segs in env.bank.segments}
        env.clip_failure = {label["Atk_SlashRight"]: 0.6, label["Idle_Ready"]: 0.0}
        w = env.entry_weights()
        slash = np.array([c == "Atk_SlashRight" for c in clips])
        assert w[~slash].sum() == 0 and w.sum() == pytest.approx(1.0)
        np.testing.assert_allclose(w[slash], 1 / slash.sum())
        env.reset()
        assert all(short_name(segs[0][0]) == "Atk_SlashRight" for segs in env.segments)
        half = MHCEnv(dataclasses.replace(CFG, clip_priority=0.5))
        half.clip_failure = dict(env.clip_failure)
        w = half.entry_weights()
        f = np.where(slash, 0.6, 0.0)
        want = 0.5 + 0.5 * f / f.mean()
        np.testing.assert_allclose(w, want / want.sum())
        half.close()
    finally:
        env.close()


def test_episode_ends_move_their_clips_failure_share_and_resume_with_the_env():
    env = MHCEnv(CFG)
    try:
        env.reset()
        for _ in range(25):  # 10-step episodes of a PD-held clip: they end by running out, not falling
            env.step(np.zeros((CFG.n_envs, env.model.nu), np.float32))
        held = dict(env.clip_failure)
        assert held and all(0.0 < f < 1.0 for f in held.values())
        long = MHCEnv(dataclasses.replace(CFG, episode=dataclasses.replace(CFG.episode, length=90)))
        long.reset()
        long.clip_failure = dict.fromkeys(held, 0.5)
        rng, falls = np.random.default_rng(0), 0
        for _ in range(60):  # flailing: they fall before their directives end
            falls += int(long.step(rng.uniform(-1, 1, (CFG.n_envs, long.model.nu)).astype(np.float32)).terminated.sum())
        assert falls >= CFG.n_envs and all(f > 0.5 for f in long.clip_failure.values())
        long.close()
        before = dict(env.clip_failure)
        clip = env.segments[0][0][0]
        env._record_outcomes(np.array([0, 0]), np.array([True, False]))
        f = before[clip] + CLIP_FAILURE_RATE * (1.0 - before[clip])
        assert env.clip_failure[clip] == pytest.approx(f + CLIP_FAILURE_RATE * (0.0 - f))
        # neither a joystick episode nor a fallen start counts for its entry's clip
        counted = dict(env.clip_failure)
        env.labels[1] = "joystick:root"
        env.fallen_start[2] = True
        env._record_outcomes(np.array([1, 2]), np.array([True, True]))
        assert env.clip_failure == counted
        env.labels[1], env.fallen_start[2] = "full", False
        again = MHCEnv(CFG)
        again.set_state(env.get_state())
        assert again.clip_failure == env.clip_failure
        np.testing.assert_array_equal(again.entry_weights(), env.entry_weights())
        a = np.zeros((CFG.n_envs, env.model.nu), np.float32)
        for _ in range(12):  # the same draws after the resume
            out, out2 = env.step(a), again.step(a)
            np.testing.assert_array_equal(out.obs, out2.obs)
        again.close()
    finally:
        env.close()
    with pytest.raises(ValueError, match=r"clip_priority must be in \[0, 1\], got 1.5"):
        EnvConfig(clip_priority=1.5)


def test_a_clip_no_episode_has_ended_on_counts_as_the_mean_of_those_known():
    env = MHCEnv(CFG)
    try:
        first = env.bank.segments[0][0][0]
        env.clip_failure = {first: 0.4}
        f = np.array([0.4] * CFG.bank_size)  # the other clip's entries count as the known mean, 0.4
        np.testing.assert_allclose(env.entry_weights(), 1 / CFG.bank_size)
        assert f.mean() == pytest.approx(0.4)
    finally:
        env.close()
