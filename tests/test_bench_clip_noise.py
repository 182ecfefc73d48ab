"""bench/clip_noise.py: the clip check's rollout with noise on the action means."""
import numpy as np

from bench.clip_noise import noisy_track
from mhc_core.evaluation.stage1 import track_clip
from mhc_core.executor import MHCExecutor


def test_noise_free_rollout_is_the_clip_checks_and_noise_changes_it():
    ex = MHCExecutor(n=1, seed=0)
    body, g = track_clip(ex, "Atk_SlashLeft")
    quiet, g0 = noisy_track(ex, "Atk_SlashLeft", 0.0, np.random.default_rng(0))
    assert quiet.shape == body.shape == (45, 17, 3)  # the clip's 46 frames, frame 0 left out
    np.testing.assert_allclose(quiet, body, atol=1e-9)
    np.testing.assert_array_equal(g0, g)
    noisy, _ = noisy_track(ex, "Atk_SlashLeft", 0.05, np.random.default_rng(0))
    assert np.abs(noisy[-1] - body[-1]).max() > 1e-3  # the noise reached the humanoid
    again, _ = noisy_track(ex, "Atk_SlashLeft", 0.05, np.random.default_rng(0))
    np.testing.assert_array_equal(again, noisy)  # seeded: the same rollout
