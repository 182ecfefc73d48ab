import numpy as np
import pytest

from mhc_core import rotations as R
from mhc_core.motion.fk_check import fk_check_all
from mhc_core.motion.library import UnknownClipError
from mhc_core.skeleton import BODY_INDEX, LOWER_BODY, UPPER_BODY


def test_fk_agrees_with_clips_on_every_clip():
    rows = fk_check_all(progress=False)
    assert len(rows) == 87
    assert max(r["max_error_mm"] for r in rows) < 0.1


def test_channel_shapes_for_every_clip(lib):
    for f in lib.features:
        T = f.n_frames
        assert f.root_pos.shape == (T, 3) and f.root_rot.shape == (T, 4)
        assert f.root_linvel.shape == (T, 3) and f.root_angvel.shape == (T, 3)
        assert f.joint_rot6d.shape == (T, 13, 6) and f.dof.shape == (T, 31) and f.dof_vel.shape == (T, 31)
        assert f.local_pos.shape == (T, 17, 3) and f.body_pos.shape == (T, 17, 3)
        assert f.qpos.shape == (T, 38) and f.qvel.shape == (T, 37)
        assert np.isfinite(f.qpos).all() and np.isfinite(f.qvel).all()
    assert lib.fps == 30.0


def test_root_velocity_matches_motion(lib):
    f = lib.features[lib.index("RunForward")]
    speed = np.linalg.norm(f.root_linvel[:, :2], axis=1).mean()
    distance = np.linalg.norm(f.root_pos[-1, :2] - f.root_pos[0, :2]) / ((f.n_frames - 1) / 30)
    assert speed == pytest.approx(distance, rel=0.15)


def test_interpolation_is_continuous(lib):
    times = np.linspace(0, 2, 601)
    m = lib.sample("WalkForward01", times)
    step = np.linalg.norm(np.diff(m.root_pos, axis=0), axis=1)
    assert step.max() < 0.01  # 3.3 ms apart: no jumps
    dots = np.abs(np.sum(m.local_rot[1:] * m.local_rot[:-1], axis=-1))
    assert dots.min() > 0.999
    exact = lib.sample("WalkForward01", np.array([1.0]))
    c = lib.clip("WalkForward01")
    assert np.allclose(exact.root_pos[0], c.root_pos[30])


def test_local_positions_are_rotation_invariant(lib):
    m = lib.motion("Atk_SlashRight")
    turned = m.transformed(yaw=1.3, translation=(2.0, -1.0, 0.0))
    a, b = lib.features_of(m), lib.features_of(turned)
    assert np.allclose(a.local_pos, b.local_pos, atol=1e-9)
    assert not np.allclose(a.body_pos, b.body_pos)
    yaw_a, yaw_b = R.heading(a.root_rot), R.heading(b.root_rot)
    assert np.allclose(R.wrap_angle(yaw_b - yaw_a), 1.3)


def test_mplus_keeps_upper_of_one_and_lower_of_other(lib):
    comb = lib.combine(upper="Atk_SlashRight", lower="WalkForward01")
    up, lo = lib.motion("Atk_SlashRight"), lib.motion("WalkForward01")
    n = comb.n_frames
    assert n == min(up.n_frames, lo.n_frames)
    for b in UPPER_BODY:
        if b != "pelvis":
            assert np.allclose(comb.local_rot[:, BODY_INDEX[b]], up.local_rot[:n, BODY_INDEX[b]])
    for b in LOWER_BODY:
        assert np.allclose(comb.local_rot[:, BODY_INDEX[b]], lo.local_rot[:n, BODY_INDEX[b]])
    assert np.allclose(comb.root_pos, lo.root_pos[:n])


def test_combined_features_are_those_of_the_combined_motion(lib):
    """combine_features reuses the clips' hinge angles: the numbers computing them anew gives."""
    from dataclasses import fields

    for upper, lower, start, stop in [("Atk_SlashRight", "WalkForward01", 0, 120), ("Taunt_Roar", "RunLeft", 17, 90),
                                      ("Idle_Ready", "Fall_Backward", 5, None)]:
        fast = lib.combine_features(upper, lower, start, stop)
        slow = lib.features_of(lib.combine(upper, lower).slice(start, stop))
        for f in fields(slow):
            np.testing.assert_array_equal(getattr(fast, f.name), getattr(slow, f.name), err_msg=f.name)


def test_unknown_clip_names_the_clip(lib):
    with pytest.raises(UnknownClipError, match="Atk_SlashSideways"):
        lib.index("Atk_SlashSideways")
    assert lib.index("Atk_SlashRight") == lib.index("RL_Avatar_Atk_SlashRight_Motion")


def test_rotation_helpers_round_trip(rng):
    q = R.normalize(rng.normal(size=(100, 4)))
    assert np.allclose(np.abs(np.sum(R.matrix_to_quat(R.quat_to_matrix(q)) * q, -1)), 1)
    a, b = R.euler_xyz_from_matrix(R.quat_to_matrix(q))
    from mhc_core.motion.kinematics import dof_to_local_rot  # noqa: F401
    for sol in (a, b):
        m = R.quat_to_matrix(R.quat_mul(R.quat_mul(R.axis_angle_to_quat([1, 0, 0], sol[:, 0]),
                                                   R.axis_angle_to_quat([0, 1, 0], sol[:, 1])),
                                        R.axis_angle_to_quat([0, 0, 1], sol[:, 2])))
        assert np.allclose(m, R.quat_to_matrix(q), atol=1e-9)
