import numpy as np

from bench.student_gap import rollout_gap, teacher_of
from mhc_core.evaluation.stage1 import track_clip
from mhc_core.executor import MHCExecutor
from mhc_core.paths import REPO_ROOT

SHIPPED = str(REPO_ROOT / "checkpoints" / "mhc_policy.pt")


def test_a_policy_is_no_distance_from_itself_on_the_clip_checks_own_rollout():
    ex = MHCExecutor(SHIPPED, n=1, seed=0)
    gap, body, g = rollout_gap(ex, teacher_of(ex, SHIPPED), "Atk_SlashRight")
    # a gap for every control step; the positions leave out the first (placed) state
    assert gap.shape == (len(body) + 1, ex.model.n_actions) and np.abs(gap).max() == 0.0
    expect_body, expect_g = track_clip(ex, "Atk_SlashRight")  # a step at a time, the same rollout
    np.testing.assert_array_equal(body, expect_body)
    np.testing.assert_array_equal(g, expect_g)
    ex.close()


def test_another_teacher_is_translated_into_the_students_mapping_and_differs():
    # checkpoints/clip_teacher.pt maps actions otherwise (actions.residual_scale 0.5, the student's 1.0):
    # its labels go through DAgger's translation
    teacher = str(REPO_ROOT / "checkpoints" / "clip_teacher.pt")
    ex = MHCExecutor(SHIPPED, n=1, seed=0)
    gap, body, _ = rollout_gap(ex, teacher_of(ex, teacher), "Atk_SlashRight")
    assert np.isfinite(gap).all() and 0.0 < np.sqrt((gap ** 2).mean()) < 1.0
    ex.close()
