"""bench/clip_handover.py: the clip check's rollout with the policy swapped at a frame."""
import numpy as np
import pytest

from bench.clip_handover import handover
from mhc_core.evaluation.metrics import failed_frames
from mhc_core.evaluation.stage1 import track_clip
from mhc_core.executor import MHCExecutor
from mhc_core.training.checkpoint import load_policy


def test_handing_over_to_the_same_policy_is_the_clip_checks_rollout_and_another_changes_it():
    ex = MHCExecutor(n=1, seed=0)
    body, g = track_clip(ex, "Atk_SlashLeft")
    same = handover(ex, ex.model, "Atk_SlashLeft", at=20)
    assert len(same) == 1
    np.testing.assert_array_equal(same[0], failed_frames(body, g))
    zero = np.zeros((20, ex.env.model.nu), np.float32)
    np.testing.assert_array_equal(handover(ex, ex.model, "Atk_SlashLeft", at=20, offsets=zero)[0], same[0])
    first = ex.model
    other, _, _ = load_policy("checkpoints/clip_teacher.pt")
    other.actor.bf16 = first.actor.bf16
    handover(ex, other, "Atk_SlashLeft", at=20)
    assert ex.model is first  # the executor's own policy again afterwards
    swapped = np.array(ex.trajectories[0].qpos)
    track_clip(ex, "Atk_SlashLeft")
    alone = np.array(ex.trajectories[0].qpos)
    np.testing.assert_array_equal(swapped[:21], alone[:21])  # the same up to the handover
    assert np.abs(swapped[21] - alone[21]).max() > 0  # the other policy's from its first step
    assert np.abs(swapped[-1] - alone[-1]).max() > 1e-3  # then the other policy's
    with pytest.raises(ValueError, match="--at"):
        handover(ex, other, "Atk_SlashLeft", at=0)
    ex.close()
