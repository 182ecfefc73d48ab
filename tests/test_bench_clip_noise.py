"""bench/clip_noise.py and MHCExecutor.perturb_actions: the clip check's rollout with noise on the
action means."""
import numpy as np
import pytest

from bench.clip_noise import noisy_track
from mhc_core.evaluation.stage1 import track_clip
from mhc_core.executor import MHCExecutor


def test_noise_free_rollout_is_the_clip_checks_and_noise_changes_it():
    ex = MHCExecutor(n=1, seed=0)
    body, g = track_clip(ex, "Atk_SlashLeft")
    quiet, g0 = noisy_track(ex, "Atk_SlashLeft", 0.0, 0)
    assert quiet.shape == body.shape == (45, 17, 3)  # the clip's 46 frames, frame 0 left out
    np.testing.assert_array_equal(quiet, body)
    np.testing.assert_array_equal(g0, g)
    noisy, _ = noisy_track(ex, "Atk_SlashLeft", 0.05, 0)
    assert np.abs(noisy[-1] - body[-1]).max() > 1e-3  # the noise reached the humanoid
    assert np.abs(noisy[0] - body[0]).max() > 0  # from the first step on
    again, _ = noisy_track(ex, "Atk_SlashLeft", 0.05, 0)
    np.testing.assert_array_equal(again, noisy)  # seeded: the same rollout
    other, _ = noisy_track(ex, "Atk_SlashLeft", 0.05, 1)
    assert np.abs(other[-1] - noisy[-1]).max() > 1e-4  # another seed, another rollout
    after, _ = noisy_track(ex, "Atk_SlashLeft", 0.0, 0)
    np.testing.assert_array_equal(after, body)  # the noise stops with its rollout
    ex.close()


@pytest.mark.parametrize("sigma", [-0.1, float("nan"), float("inf")])
def test_perturb_actions_rejects_a_bad_sigma(sigma):
    ex = MHCExecutor(n=1, seed=0)
    with pytest.raises(ValueError, match="sigma"):
        ex.perturb_actions(sigma)
    assert ex.action_noise == 0.0
    ex.close()


def test_a_rollout_from_a_later_frame_follows_the_rest_of_the_clip():
    """track_clip(start=F): the clip's frames after F, as the clip check compares them."""
    ex = MHCExecutor(n=1, seed=0)
    whole_body, whole_g = track_clip(ex, "Fall_Backward")
    body, g = noisy_track(ex, "Fall_Backward", 0.0, 0, start=80)
    assert len(whole_g) == 180 and body.shape == g.shape == (100, 17, 3)
    # the clip's rows after frame 80 (heights: the plane's placement differs)
    np.testing.assert_allclose(g[:, :, 2], whole_g[80:, :, 2], atol=1e-5)
    frame80 = ex.env.lib.features[ex.env.lib.index("Fall_Backward")].qpos[80]
    np.testing.assert_allclose(ex.trajectories[0].qpos[0][7:], frame80[7:], atol=1e-6)  # placed at frame 80
    with pytest.raises(ValueError, match="start must be a frame"):
        track_clip(ex, "Fall_Backward", start=-1)
    ex.close()
