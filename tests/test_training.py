import csv
import dataclasses

import pytest
import torch

from mhc_core import config as config_io
from mhc_core.paths import REPO_ROOT
from mhc_core.training.checkpoint import CheckpointError, load_policy
from mhc_core.training.config import TrainConfig
from mhc_core.training.runner import Trainer

SMOKE = config_io.load(TrainConfig, REPO_ROOT / "configs" / "smoke.yaml")


def _rows(run_dir):
    with open(run_dir / "progress.csv") as f:
        return list(csv.DictReader(f))


def test_smoke_run_improves_tracking(tmp_path):
    Trainer(SMOKE, tmp_path).train(progress=False)
    rows = _rows(tmp_path)
    evals = [float(r["eval_mpjpe_mm"]) for r in rows if r["eval_mpjpe_mm"]]
    assert len(evals) >= 3
    assert evals[-1] < 0.5 * evals[0], evals
    lengths = [float(r["episode_length"]) for r in rows if r["episode_length"]]
    assert sum(lengths[-5:]) / 5 > sum(lengths[:5]) / 5
    model, env_cfg, meta = load_policy(tmp_path / "policy.pt")
    assert env_cfg == SMOKE.env and meta["samples"] == SMOKE.run.max_samples


def _small(samples):
    run = dataclasses.replace(SMOKE.run, max_samples=samples, save_every=2, eval_every=2)
    env = dataclasses.replace(SMOKE.env, n_envs=8)
    return dataclasses.replace(SMOKE, run=run, env=env, ppo=dataclasses.replace(SMOKE.ppo, steps_per_env=16, minibatch=64))


def test_resume_continues_bit_for_bit(tmp_path):
    per_iter = 8 * 16
    Trainer(_small(6 * per_iter), tmp_path / "straight").train(progress=False)
    Trainer(_small(2 * per_iter), tmp_path / "split").train(progress=False)
    Trainer(_small(6 * per_iter), tmp_path / "split", resume=True).train(progress=False)
    a = torch.load(tmp_path / "straight" / "resume.pt", weights_only=False)
    b = torch.load(tmp_path / "split" / "resume.pt", weights_only=False)
    assert a["iteration"] == b["iteration"] == 6
    for k in a["model"]:
        assert torch.equal(a["model"][k], b["model"][k]), k
    assert [r["reward"] for r in _rows(tmp_path / "straight")] == [r["reward"] for r in _rows(tmp_path / "split")]


def test_corrupt_checkpoint_gives_a_clear_error(tmp_path):
    bad = tmp_path / "policy.pt"
    bad.write_bytes(b"\x00garbage")
    with pytest.raises(CheckpointError, match="policy.pt: not a readable checkpoint"):
        load_policy(bad)
    torch.save({"format": 99}, bad)
    with pytest.raises(CheckpointError, match="field 'format'"):
        load_policy(bad)
    with pytest.raises(CheckpointError, match="not found"):
        load_policy(tmp_path / "missing.pt")
