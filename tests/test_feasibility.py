"""Clip feasibility against free fall (mhc_core/motion/feasibility.py, bench/clip_feasibility.py)."""
import numpy as np
import pytest

from bench.clip_feasibility import scan
from mhc_core.motion.feasibility import G, com_heights, free_fall_gap, vertical_acceleration

FPS = 30.0


def test_a_free_fall_accelerates_at_g_and_outruns_nothing():
    t = np.arange(20) / FPS
    z = 2.0 + 0.5 * t - 0.5 * G * t ** 2
    assert np.allclose(vertical_acceleration(z, FPS, window=1), -G)
    assert np.allclose(vertical_acceleration(z, FPS, window=3)[2:-2], -G)
    assert free_fall_gap(z, FPS)[0] < 1e-9


def test_a_fall_at_twice_g_outruns_free_fall_by_what_the_extra_g_adds():
    t = np.arange(31) / FPS  # 1 s: at 2 g for 0.3 s from rest, then lying still
    z = np.where(t <= 0.3, 1.0 - G * t ** 2, 1.0 - G * 0.09)
    gap, start, worst = free_fall_gap(z, FPS)
    # from rest at frame 1 the extra g adds 0.5 g t^2 by 0.3 s, 0.40 m; the free fall, still
    # above the floor the clip lies on, gains a little more before it passes it
    assert 0.5 * G * (0.3 - 1 / FPS) ** 2 - 0.02 < gap < 0.5 * G * 0.3 ** 2 + 0.1
    assert start <= 2 and 9 <= worst <= 14


def test_com_heights_are_mujocos_mass_weighted_centre(model, lib):
    qpos = lib.features[lib.index("Idle_Ready")].qpos[:3]
    z = com_heights(model, qpos)
    import mujoco
    d = mujoco.MjData(model)
    d.qpos[:] = qpos[2]
    mujoco.mj_kinematics(model, d)
    mass = model.body_mass
    assert z[2] == pytest.approx(float((d.xipos[:, 2] * mass).sum() / mass.sum()), abs=1e-9)


def test_the_fall_clips_outrun_free_fall_and_standing_does_not():
    rows = {r["clip"]: r for r in scan(("Idle_Ready", "Fall_Backward", "Fall_Left"))}
    assert len(rows) == 3
    idle, back, left = (next(r for c, r in rows.items() if name in c) for name in ("Idle_Ready", "Fall_Backward", "Fall_Left"))
    assert idle["feasible"] and idle["free_fall_gap_m"] < 0.02
    for fall in (back, left):
        assert not fall["feasible"] and fall["free_fall_gap_m"] > 0.4 and fall["max_down_acc_g"] > 1.5
        assert 20 < fall["gap_frames"][0] < fall["gap_frames"][1] < 60  # the drop, before the get-up


def test_the_report_splits_imitation_by_feasibility():
    from mhc_core.evaluation.report import _feasibility_table

    cases = [{"case": "RL_Avatar_Idle_Ready_Motion", "mpjpe_mm": 50.0, "success": True},
             {"case": "RL_Avatar_Fall_Backward_Motion", "mpjpe_mm": 400.0, "success": False},
             {"case": "RL_Avatar_Fall_Left_Motion", "mpjpe_mm": 300.0, "success": True}]
    res = {"": {"imitation": {"controller": {"name": "x/ck.pt", "kind": "policy"}, "cases": cases}}}
    lines = _feasibility_table(res)
    assert lines[2].endswith("can follow (CoM within 5 cm of free fall): 1 | 50.0 | 1.000 |")
    assert lines[3].endswith("falling faster than free fall: 2 | 350.0 | 0.500 |")
    assert _feasibility_table({}) == ["(no imitation results)"]
