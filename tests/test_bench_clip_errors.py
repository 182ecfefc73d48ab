"""bench/clip_errors.py reports the Stage-1 clip check's own rollout, per body and per second."""
import numpy as np

from bench.clip_errors import clip_errors
from mhc_core.evaluation.metrics import episode_metrics
from mhc_core.evaluation.stage1 import track_clip
from mhc_core.executor import MHCExecutor
from mhc_core.skeleton import BODY_NAMES


def test_clip_errors_agree_with_the_clip_checks_rollout():
    ex = MHCExecutor(n=1, seed=0)
    body, g = track_clip(ex, "Atk_SlashLeft")
    report = clip_errors(ex, "Atk_SlashLeft")  # the same seeded rollout again
    assert report["frames"] == len(body) == 45  # the clip's 46 frames, frame 0 left out
    m = episode_metrics(body, g, ex.control_dt)
    assert report["failed_frames"] == round(m.failed_fraction * len(body))
    assert sum(report["worst_body_when_failed"].values()) == report["failed_frames"]
    failed = np.flatnonzero(np.linalg.norm(body - g, axis=-1).max(axis=1) > 1.0)
    assert [f for a, b in report["failed_runs"] for f in range(a, b + 1)] == failed.tolist()
    assert list(report["mean_error_mm"]) == list(BODY_NAMES)
    err = np.linalg.norm(body - g, axis=-1)
    assert report["mean_error_mm"]["sword"] == round(1000 * float(err[:, BODY_NAMES.index("sword")].mean()))
    assert [r["t_s"] for r in report["per_second"]] == [0.03, 1.03]
