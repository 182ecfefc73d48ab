"""The sampling search around the controller (training/sampling_search.py) and the executor's
action offsets it drives."""
import numpy as np
import pytest

from mhc_core.directives.builders import clip
from mhc_core.evaluation.stage1 import track_clip
from mhc_core.executor import MHCExecutor
from mhc_core.training.sampling_search import SearchConfig, SearchResult, failed_counts, frame_cost, replay, search

CLIP = "Atk_SlashLeft"  # 46 frames: the shortest clip of the Stage-1 check
POOR = "Dodgle_Left"  # 41 frames, which the controller tracks less well: the search finds offsets


@pytest.fixture(scope="module")
def ex():
    ex = MHCExecutor(n=6, seed=0)  # recording: track_clip reads the trajectory
    ex.model.actor.bf16 = False
    yield ex
    ex.close()


def test_zero_offsets_replay_the_clip_checks_rollout(ex):
    body, g = track_clip(ex, CLIP)
    err = replay(ex, CLIP, np.zeros((len(body), 31), np.float32))
    assert err.shape == (45, 6, 17)
    np.testing.assert_allclose(err[:, 0], np.linalg.norm(body - g, axis=-1), atol=1e-9)


def test_with_no_spread_the_search_keeps_the_controller_and_with_some_its_first_window_is_no_worse(ex):
    cfg = SearchConfig(window=15, elites=2, sigma=0.0, lookahead=0)
    plain = search(ex, CLIP, cfg)
    assert plain.offsets.shape == (45, 31) and not plain.offsets.any()
    wide = search(ex, POOR, SearchConfig(window=15, elites=2, sigma=0.3, lookahead=0, seed=3))
    assert np.abs(wide.offsets).max() > 0.1
    assert plain.history[0]["best_cost"] == pytest.approx(frame_cost(plain.body_error[:15], cfg).sum())
    # the controller's own continuation is a candidate of the first window (no lookahead ranks it)
    own = search(ex, POOR, cfg)
    assert wide.history[0]["best_cost"] <= own.history[0]["best_cost"] + 1e-9
    again = search(ex, POOR, SearchConfig(window=15, elites=2, sigma=0.3, lookahead=0, seed=3))
    np.testing.assert_array_equal(again.offsets, wide.offsets)  # seeded
    np.testing.assert_array_equal(again.body_error, wide.body_error)
    assert [h["start"] for h in wide.history] == [0, 15, 30]  # 40 steps compared


def test_failed_frames_are_counted_as_the_clip_check_counts_them():
    err = np.zeros((10, 17))
    err[[2, 3, 4, 8], 5] = 1.2
    r = SearchResult("X", np.zeros((10, 31)), err, [])
    assert r.failed_frames == 4 and r.failed_runs == [[2, 4], [8, 8]]
    assert failed_counts(err[:, None]).tolist() == [4]
    cfg = SearchConfig(margin=0.8, penalty=5.0, fail_cost=2.0)
    np.testing.assert_allclose(frame_cost(err, cfg)[[0, 2]], [0.0, 1.2 / 17 + 5 * 0.4 + 2.0])
    err[0, 0] = 0.9  # beyond the margin, short of failing
    assert frame_cost(err, cfg)[0] == pytest.approx(0.9 / 17 + 5 * 0.1)


def test_replicates_rank_each_candidate_by_its_noisy_rollouts(ex):
    """With noise, a candidate's rows differ, and its ranking cost is their mean; the rollout it
    reports is the noise-free one, and the executor is left without noise."""
    cfg = SearchConfig(window=20, elites=1, sigma=0.3, lookahead=0, replicates=3, noise=0.05, seed=1)
    r = search(ex, POOR, cfg)
    assert ex.action_noise == 0.0
    np.testing.assert_allclose(r.body_error, replay(ex, POOR, r.offsets)[:, 0])
    with pytest.raises(ValueError, match="replicates"):
        search(ex, POOR, SearchConfig(elites=3, replicates=4))  # 6 humanoids: not a multiple
    ex.perturb_actions(0.05, seed=1)
    noisy = replay(ex, POOR, r.offsets)
    ex.perturb_actions(0.0)
    assert np.abs(noisy[-1, 0] - noisy[-1, 1]).max() > 1e-3  # each row its own noise


def test_a_candidates_replicates_are_neighbouring_rows():
    """Without noise, 3 replicates of each of 2 candidates on 6 humanoids rank as 1 of each on 2:
    the rows a candidate is rolled out on are the ones its cost is read from."""
    cfg = dict(window=15, elites=1, sigma=0.3, lookahead=0, seed=3)  # a zero row and a drawn one
    six, two = MHCExecutor(n=6, seed=0, record=False), MHCExecutor(n=2, seed=0, record=False)
    for e in (six, two):
        e.model.actor.bf16 = False
    a = search(six, POOR, SearchConfig(replicates=3, **cfg))
    b = search(two, POOR, SearchConfig(replicates=1, **cfg))
    np.testing.assert_array_equal(a.offsets, b.offsets)
    assert np.abs(a.offsets).max() > 0.1
    six.close()
    two.close()


def test_action_offsets_are_checked_and_change_the_rollout(ex):
    ex.reset_batch(poses=[f"{CLIP}@0"] * ex.n)
    d = clip(CLIP)
    with pytest.raises(ValueError, match=r"shape \(3, 6, 31\)"):
        ex.execute_batch([d] * ex.n, 3 * ex.control_dt, action_offsets=np.zeros((3, 6, 30)))
    bad = np.zeros((3, 6, 31))
    bad[1, 2, 3] = np.nan
    with pytest.raises(ValueError, match="NaN"):
        ex.execute_batch([d] * ex.n, 3 * ex.control_dt, action_offsets=bad)
    offsets = np.zeros((10, 31), np.float32)
    offsets[:, :6] = 0.8
    moved = replay(ex, CLIP, offsets)
    still = replay(ex, CLIP, np.zeros_like(offsets))
    assert np.abs(moved[-1, 0] - still[-1, 0]).max() > 0.02


@pytest.mark.parametrize("field,value", [("window", 0), ("elites", 0), ("passes", 0), ("retries", -1),
                                         ("sigma", float("nan")), ("lookahead", -1), ("replicates", 0),
                                         ("noise", -0.1)])
def test_search_settings_are_checked(field, value):
    with pytest.raises(ValueError, match=field):
        SearchConfig(**{field: value})
