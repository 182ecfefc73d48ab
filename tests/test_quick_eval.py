import dataclasses

import numpy as np
import pytest

from mhc_core.directives.layout import LAYOUT
from mhc_core.evaluation.baselines import ZeroPolicy, baseline
from mhc_core.evaluation.metrics import episode_metrics
from mhc_core.evaluation.quick import QuickEval
from mhc_core.evaluation.rollout import run_directives


def test_each_clip_is_scored_over_its_own_length():
    # Atk_SlashLeft has 46 frames, Taunt_Roar 169: the short clip no longer cuts the long one to 45 steps
    _, cfg = baseline("pd")
    q = QuickEval(dataclasses.replace(cfg, clips=("Atk_SlashLeft", "Taunt_Roar"), nthread=1), n_clips=2, steps=150)
    assert q.steps == 150 and sorted(q.clip_steps) == [45, 150]
    out = q(ZeroPolicy())

    rec = run_directives(q.env, ZeroPolicy(), q.directives, q.steps)

    def mpjpe(i, n):
        ref = q.directives[i].values[: n + 1, LAYOUT.slices["global_pos"]].reshape(-1, 17, 3)
        return episode_metrics(rec.body_pos[: n + 1, i], ref, 1 / 30).mpjpe_mm

    own = np.mean([mpjpe(i, n) for i, n in enumerate(q.clip_steps)])
    cut = np.mean([mpjpe(i, 45) for i in range(2)])
    assert out["mpjpe_mm"] == pytest.approx(own)
    assert abs(own - cut) > 5.0  # the PD baseline falls on Taunt_Roar after the first 45 steps
