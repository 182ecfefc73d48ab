"""MHCEnv's full view (full_view=True): each drawn clip episode's directive as its clip gives it,
before the episode's mask, what a privileged teacher sees (distill.full_view)."""
import dataclasses

import numpy as np
import pytest

from mhc_core.directives.builders import joystick
from mhc_core.sim.actions import ActionConfig
from mhc_core.sim.env import EnvConfig, MHCEnv
from mhc_core.directives.episodes import EpisodeConfig

# Absolute actions read no directive, and neither termination runs: the same actions move twins
# whose masks differ alike, so one's full view can be compared with the other's own observations.
# Every reset renews a bank entry (bank_refresh 1): entries change under humanoids still showing them.
TWIN = EnvConfig(n_envs=6, nthread=1, clips=("Atk_SlashRight", "Idle_Ready"), bank_size=8, fallen_init_prob=0.0,
                 bank_refresh=1.0,
                 terminate_on_fall=False, terminate_on_drift=False, actions=ActionConfig(mode="absolute"),
                 episode=EpisodeConfig(length=40, mask_presets=("root",), joint_mask_prob=0.0, mplus_prob=0.0))


def _twins():
    masked = MHCEnv(TWIN, full_view=True)
    whole = MHCEnv(dataclasses.replace(TWIN, episode=dataclasses.replace(TWIN.episode, mask_presets=("full",))))
    return masked, whole


def test_the_full_view_of_a_masked_episode_is_what_the_full_mask_would_show():
    masked, whole = _twins()
    try:
        masked.reset(), whole.reset()
        rng, crossed = np.random.default_rng(0), False
        for step in range(50):  # past the episodes' ends: auto-resets draw new ones, rows placed as reached
            assert masked.has_full.all()
            np.testing.assert_array_equal(masked.observe_full(), whole.observe())
            assert not np.array_equal(masked.observe(), whole.observe())  # the root mask hides the pose
            ref, vel, mask = masked.full_action_inputs(velocity=True)
            want_ref, want_vel = whole.action_inputs(velocity=True)
            np.testing.assert_array_equal(ref, want_ref)
            np.testing.assert_array_equal(vel, want_vel)
            np.testing.assert_array_equal(mask, whole.mask)
            a = rng.normal(0, 0.1, (TWIN.n_envs, masked.model.nu)).astype(np.float32)
            out_m, out_w = masked.step(a), whole.step(a)
            np.testing.assert_array_equal(out_m.truncated, out_w.truncated)
            crossed |= bool(out_m.truncated.any())
        assert crossed  # the loop crossed resets
    finally:
        masked.close(), whole.close()


def test_a_directive_set_from_outside_has_no_full_view_and_shows_its_own():
    masked, whole = _twins()
    whole.close()
    try:
        masked.reset()
        masked.set_directive(2, joystick(0.5, 0.0, seconds=2.0))
        assert masked.has_full.tolist() == [True, True, False, True, True, True]
        full, own = masked.observe_full(), masked.observe()
        np.testing.assert_array_equal(full[2], own[2])
        assert not np.array_equal(full[0], own[0])
        ref, _, mask = masked.full_action_inputs(velocity=False)
        np.testing.assert_array_equal(ref[2], masked.action_inputs(velocity=False)[0][2])
        np.testing.assert_array_equal(mask[2], masked.mask[2])
    finally:
        masked.close()


def test_the_full_view_resumes_with_the_env_state_and_is_asked_of_an_env_that_keeps_it():
    masked, plain = _twins()
    try:
        masked.reset()
        for _ in range(5):
            masked.step(np.zeros((TWIN.n_envs, masked.model.nu), np.float32))
        again = MHCEnv(TWIN, full_view=True)
        again.set_state(masked.get_state())
        np.testing.assert_array_equal(again.observe_full(), masked.observe_full())
        for _ in range(5):  # rows placed after the resume are the same too
            a = np.zeros((TWIN.n_envs, masked.model.nu), np.float32)
            masked.step(a), again.step(a)
        np.testing.assert_array_equal(again.observe_full(), masked.observe_full())
        again.close()
        plain.reset()
        with pytest.raises(ValueError, match="full view needs an env made with full_view=True"):
            plain.observe_full()
        # a state saved without the full view (a run resumed with it turned on): none until each resets
        keeping = MHCEnv(TWIN, full_view=True)
        keeping.set_state(plain.get_state())
        assert not keeping.has_full.any()
        np.testing.assert_array_equal(keeping.observe_full(), keeping.observe())
        for _ in range(TWIN.episode.length + 1):
            keeping.step(np.zeros((TWIN.n_envs, keeping.model.nu), np.float32))
        assert keeping.has_full.all()
        keeping.close()
    finally:
        masked.close(), plain.close()
