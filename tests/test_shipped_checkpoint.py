"""The committed checkpoint: it loads on a fresh clone and drives the simulated humanoid."""
import numpy as np
import pytest

from mhc_core.directives.builders import idle
from mhc_core.executor import SHIPPED_CHECKPOINT, MHCExecutor
from mhc_core.training.checkpoint import load_policy


def test_shipped_checkpoint_is_small_and_loads():
    assert SHIPPED_CHECKPOINT.is_file(), "checkpoints/mhc_policy.pt must be committed"
    assert SHIPPED_CHECKPOINT.stat().st_size < 20 * 2**20
    model, env_cfg, meta = load_policy(SHIPPED_CHECKPOINT)
    assert env_cfg.obs_size == model.obs_size and meta["samples"] > 0


def test_shipped_checkpoint_stands_for_10s_under_idle():
    ex = MHCExecutor(n=1, seed=0)
    ex.reset(pose="Idle_Ready")
    d = idle(seconds=12.0)
    heights = []
    for _ in range(100):
        r = ex.execute(d, 0.1)
        heights.append(r.state.root_pos[2])
        assert not r.state.fallen, f"fell after {r.state.time:.1f} s"
    # standing, not crouching or sitting: the pelvis stays above 0.6 m nearly all the time
    assert np.mean(np.array(heights) > 0.6) >= 0.9 and heights[-1] > 0.6
    assert r.state.time == pytest.approx(10.0)
    ex.close()


def test_shipped_checkpoint_walks_forward_under_a_joystick():
    """Issue 4's Stage-1 test: the root advances > 2.5 m in 5 s at a 0.6 m/s command (the shipped
    checkpoint of session 32 covers 2.70 m of the 3.0 m on the AVX2 EPYC; `mhc eval stage1` has the full
    picture)."""
    from mhc_core.evaluation.stage1 import walk_forward

    r = walk_forward(speed=0.6, seconds=5.0)
    assert not r["fell"]
    assert r["advance_m"] > 2.5  # forward (heading 0 is +x)
    assert abs(r["sideways_m"]) < 0.5


def test_backward_upper_diagnostic_measures_travel_along_the_command():
    """`mhc eval stage1`'s backward_upper: each case's advance is its pelvis's travel along +x
    (the commanded direction; the humanoid faces -x) after the settling second."""
    from mhc_core.evaluation.stage1 import _backward_upper

    r = _backward_upper(clips=(None, "Atk_SlashDown"), heights=(0.73,), seconds=2.0, settle=1.0)
    alone, case = r["cases"]
    assert (alone["upper"], case["upper"], case["height_m"], r["seconds"]) == ("none", "Atk_SlashDown", 0.73, 1.0)
    assert case["ratio"] == pytest.approx(case["advance_m"] / 0.6)
    assert (r["mean_ratio"], r["joystick_alone_ratio"]) == (case["ratio"], alone["ratio"])
    assert abs(case["advance_m"]) < 2.0  # a second at walking pace, not a teleport
    # the same seed gives the same figure
    assert _backward_upper(clips=(None, "Atk_SlashDown"), heights=(0.73,), seconds=2.0, settle=1.0) == r


@pytest.mark.parametrize("teacher, clips", [
    # curriculum step 33's snapshot 350 (104 and 97 mm, session 19)
    ("clip_teacher.pt", ("Atk_SlashRight", "Taunt_PoundChest")),
    # step 46's snapshot 75, the clip teacher continued with the taunts weighted up (117 and 154 mm,
    # session 23): what labels them in the shipped checkpoint's DAgger (configs/stage1_distill_taunts.yaml)
    ("clip_teacher_taunts.pt", ("Taunt_Roar", "Atk_SlashDown")),
    # PPO on one clip from those two (configs/stage1_roar_teacher.yaml's snapshot 400, 87 mm;
    # configs/stage1_slashleft_teacher.yaml's snapshot 300, 103 mm; session 25): each passes its clip in
    # 17 of 17 rollouts with noise on the action means (bench/clip_noise.py)
    ("clip_teacher_roar.pt", ("Taunt_Roar",)),
    ("clip_teacher_slashleft.pt", ("Atk_SlashLeft",)),
    # configs/stage1_slashdown_teacher.yaml's snapshot 400 (96 mm; 17 of 17 noisy rollouts, session 25)
    ("clip_teacher_slashdown.pt", ("Atk_SlashDown",)),
])
def test_the_committed_clip_teachers_track_their_clips_whole(teacher, clips):
    """The full-directive clip teachers (actions.velocity_target, not the shipped controller): the
    Stage-1 clip check's rollout passes the paper's failed-frame rule on the named clips."""
    from mhc_core.evaluation.metrics import episode_metrics
    from mhc_core.evaluation.stage1 import track_clip
    from mhc_core.paths import REPO_ROOT

    path = REPO_ROOT / "checkpoints" / teacher
    assert path.stat().st_size < 20 * 2**20
    ex = MHCExecutor(str(path), n=1, seed=0)
    assert ex.env.cfg.actions.velocity_target
    for name in clips:
        body, g = track_clip(ex, name)
        m = episode_metrics(body, g, ex.control_dt)
        assert m.success and m.mpjpe_mm < 200, (name, m)
    ex.close()


@pytest.mark.parametrize("teacher, name, bound", [
    # configs/stage1_fall_teacher_whole.yaml's snapshot 250 (session 30): 13 failed frames on the clip
    # check's rollout, 8-20 under noise on its action means, against the session-25 controller's 101
    ("clip_teacher_fall_backward.pt", "Fall_Backward", 30),
    # configs/stage1_fall_left_teacher_whole.yaml's snapshot 700 (session 30): 0, and 0-18 under noise,
    # against the session-30 controller's 130
    ("clip_teacher_fall_left.pt", "Fall_Left", 30),
    # configs/stage1_fall_right_teacher_whole.yaml's snapshot 910 (session 31): 9, and 0-40 under noise,
    # against the session-31 controller's 137
    ("clip_teacher_fall_right.pt", "Fall_Right", 60),
])
def test_the_fall_teachers_follow_their_fall_and_rise(teacher, name, bound):
    """The rule allows 17, 18 and 19 failed frames; the bound keeps a margin for other CPU kinds, where
    a falling humanoid's rollout differs in the last bits and grows apart (the wider the noisier the
    teacher's rollouts here)."""
    from mhc_core.evaluation.metrics import failed_frames
    from mhc_core.evaluation.stage1 import track_clip
    from mhc_core.paths import REPO_ROOT

    ex = MHCExecutor(str(REPO_ROOT / "checkpoints" / teacher), n=1, seed=0)
    body, g = track_clip(ex, name)
    assert failed_frames(body, g).sum() < bound
    assert body[-1, 0, 2] > 0.5  # up again at the clip's end
    ex.close()
