"""The section-6 metrics on hand-made motions with known answers."""
import numpy as np
import pytest

from mhc_core.directives.layout import LAYOUT
from mhc_core.directives.masks import drop_joints, preset
from mhc_core.evaluation.metrics import FAIL_DISTANCE, episode_metrics, failed_frames, jitter, mpjpe_per_frame, \
    selected_bodies, summarize
from mhc_core.skeleton import BODY_INDEX, N_BODIES

DT = 1 / 30
PARENTS = np.array([-1, 0, 1, 1, 3, 4, 5, 1, 7, 8, 8, 0, 11, 12, 0, 14, 15])


def motion(T=60, seed=0):
    """A smooth random walk of 17 bodies around a moving root."""
    rng = np.random.default_rng(seed)
    root = np.cumsum(rng.normal(0, 0.01, (T, 3)), 0) + [0, 0, 0.9]
    offs = rng.normal(0, 0.3, (1, N_BODIES, 3)) + np.cumsum(rng.normal(0, 0.002, (T, N_BODIES, 3)), 0)
    offs[:, 0] = 0
    return root[:, None] + offs


def test_parents_match_the_library(lib):
    assert np.array_equal(lib.parents, PARENTS)


def test_identical_motion_is_zero_error_and_success():
    p = motion()
    m = episode_metrics(p, p.copy(), DT, sim_root_vel=np.ones((60, 3)), ref_root_vel=np.ones((60, 3)))
    assert m.mpjpe_mm == 0 and m.global_mm == 0 and m.root_vel_error == 0
    assert m.failed_fraction == 0 and m.success


def test_whole_body_offset_is_root_relative_zero_but_global_equals_offset():
    p = motion()
    offset = np.array([0.3, -0.4, 0.0])  # 0.5 m
    m = episode_metrics(p + offset, p, DT)
    assert m.mpjpe_mm == pytest.approx(0.0, abs=1e-9)
    assert m.global_mm == pytest.approx(500.0)
    assert m.success  # 0.5 m < 1 m: no failed frame
    m = episode_metrics(p + 1.98 * offset, p, DT)  # 0.99 m: no frame fails; 1.01 m: all do
    assert m.failed_fraction == 0.0
    m = episode_metrics(p + 2.02 * offset, p, DT)
    assert m.failed_fraction == 1.0 and not m.success and m.mpjpe_mm == pytest.approx(0.0, abs=1e-9)


@pytest.mark.parametrize("body", ["head", "left_hand", "right_foot"])
def test_one_joint_offset_by_d_is_d_over_17(body):
    p = motion()
    q = p.copy()
    d = 0.17
    q[:, BODY_INDEX[body]] += [0.0, d, 0.0]
    m = episode_metrics(q, p, DT)
    assert m.mpjpe_mm == pytest.approx(1000 * d / 17)
    # over a selected subset containing the body: d / len(subset); without it: zero
    j = np.array([BODY_INDEX[body], BODY_INDEX["torso"], BODY_INDEX["pelvis"], BODY_INDEX["sword"]])
    assert episode_metrics(q, p, DT, joints=j).mpjpe_mm == pytest.approx(1000 * d / 4)
    assert episode_metrics(q, p, DT, joints=j[1:]).mpjpe_mm == pytest.approx(0.0)


def test_offsetting_the_root_moves_every_root_relative_joint():
    p = motion()
    q = p.copy()
    q[:, 0] += [0.1, 0, 0]
    assert episode_metrics(q, p, DT).mpjpe_mm == pytest.approx(100 * 16 / 17)


def test_a_frame_fails_when_its_largest_joint_error_exceeds_1m():
    p = motion(T=10)
    q = p.copy()
    q[3, BODY_INDEX["left_foot"]] += [0, 0, 1.01]  # one joint, one frame
    q[5, BODY_INDEX["head"]] += [0, 0, 0.99]
    f = failed_frames(q, p)
    assert f.tolist() == [i == 3 for i in range(10)]
    # a failing joint outside the selected set does not fail the frame
    assert not failed_frames(q, p, joints=np.array([BODY_INDEX["head"]])).any()
    assert FAIL_DISTANCE == 1.0


@pytest.mark.parametrize("n_failed, threshold, success", [
    (9, 0.10, True), (10, 0.10, False), (11, 0.10, False),  # fewer than 10% of 100 frames
    (24, 0.25, True), (25, 0.25, False), (20, 0.10, False), (20, 0.25, True),  # catch-up: 25%
])
def test_success_thresholds(n_failed, threshold, success):
    p = motion(T=100)
    q = p.copy()
    q[:n_failed] += [0, 0, 1.5]
    m = episode_metrics(q, p, DT, fail_threshold=threshold)
    assert m.failed_fraction == pytest.approx(n_failed / 100)
    assert m.success is success


def test_root_velocity_error_catches_standing_still():
    p = motion()
    v = np.tile([1.0, 0.0, 0.0], (60, 1))
    still = episode_metrics(p, p, DT, sim_root_vel=np.zeros((60, 3)), ref_root_vel=v)
    assert still.root_vel_error == pytest.approx(1.0)


def test_jitter_is_mean_jerk_and_catches_shaking():
    T = 40
    t = np.arange(T) * DT
    smooth = np.zeros((T, N_BODIES, 3))
    smooth[..., 0] = (t ** 3)[:, None]  # jerk = 6 m/s^3 exactly, every body
    assert jitter(smooth, DT) == pytest.approx(6.0)
    shaky = smooth.copy()
    shaky[::2, :, 1] += 0.005  # +-5 mm at 15 Hz
    assert jitter(shaky, DT) > 50 * jitter(smooth, DT)
    # same MPJPE for both against the smooth motion is small, jitter tells them apart
    assert episode_metrics(shaky, smooth, DT).mpjpe_mm < 5.0


def test_mpjpe_per_frame_shape():
    p = motion(T=7)
    assert mpjpe_per_frame(p, p).shape == (7,)


def test_selected_bodies_per_mask():
    assert selected_bodies(preset("full"), PARENTS).tolist() == list(range(17))
    assert selected_bodies(preset("keypoints"), PARENTS).tolist() == list(range(17))
    assert selected_bodies(preset("proprio_fk"), PARENTS).tolist() == list(range(17))
    # proprioception: root + every hinge angle determines every body by forward kinematics
    assert selected_bodies(preset("proprio"), PARENTS).tolist() == list(range(17))
    sparse = [BODY_INDEX[b] for b in ("head", "right_hand", "left_hand", "right_foot", "left_foot")]
    assert selected_bodies(preset("sparse_keypoints"), PARENTS).tolist() == sorted(sparse)
    # root only: just the bodies rigidly placed by the root's orientation (children of the pelvis)
    assert selected_bodies(preset("root"), PARENTS).tolist() == [BODY_INDEX[b] for b in ("pelvis", "torso", "right_thigh", "left_thigh")]
    # proprio without the right elbow's hinge: the right hand and sword are no longer determined
    m = preset("proprio") & ~LAYOUT.body_mask(("right_lower_arm",), ("dof", "dof_vel", "joint_rot"))
    sel = set(selected_bodies(m, PARENTS).tolist())
    assert sel == set(range(17)) - {BODY_INDEX["right_hand"], BODY_INDEX["sword"]}


@pytest.mark.parametrize("fraction, visible", [(0.0, 17), (0.25, 13), (0.5, 9), (0.75, 4)])
def test_selected_bodies_after_dropping_joints(fraction, visible):
    m = drop_joints(preset("keypoints"), fraction, np.random.default_rng(3))
    sel = selected_bodies(m, PARENTS)
    assert len(sel) == visible
    g = m[LAYOUT.slices["global_pos"]].reshape(17, 3).all(1)
    assert np.flatnonzero(g).tolist() == sel.tolist()


def test_summarize_means_and_successful_only():
    p = motion(T=20)
    good = episode_metrics(p, p, DT)
    q = p.copy()
    q[:, 2] += [0, 0, 1.7]  # head 1.7 m off: every frame fails, mpjpe = 100 mm
    bad = episode_metrics(q, p, DT)
    s = summarize([good, bad])
    assert s["episodes"] == 2 and s["success"] == 0.5
    assert s["mpjpe_mm"] == pytest.approx(50.0) and s["mpjpe_mm_successful"] == 0.0
    assert summarize([bad])["mpjpe_mm_successful"] is None
