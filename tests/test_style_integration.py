"""The style reward inside the training loop: resume with style on, and off leaves rewards alone."""
import dataclasses

import torch

from mhc_core import config as config_io
from mhc_core.training.config import TrainConfig
from mhc_core.training.runner import Trainer
from mhc_core.training.style import StyleConfig
from test_training import _rows
from test_training import _small as _small_no_style


def _small(samples, style=True):
    st = StyleConfig(enabled=style, hidden=(32, 16), batch=64, replay_size=1000)
    return dataclasses.replace(_small_no_style(samples), style=st)


def test_resume_bit_for_bit_with_style(tmp_path):
    per_iter = 8 * 16
    Trainer(_small(6 * per_iter), tmp_path / "straight").train(progress=False)
    Trainer(_small(2 * per_iter), tmp_path / "split").train(progress=False)
    Trainer(_small(6 * per_iter), tmp_path / "split", resume=True).train(progress=False)
    a = torch.load(tmp_path / "straight" / "resume.pt", weights_only=False)
    b = torch.load(tmp_path / "split" / "resume.pt", weights_only=False)
    for k in a["model"]:
        assert torch.equal(a["model"][k], b["model"][k]), k
    for k, v in a["style"]["disc"]["nets"].items():
        assert torch.equal(v, b["style"]["disc"]["nets"][k]), k
    ra, rb = _rows(tmp_path / "straight"), _rows(tmp_path / "split")
    assert [r["reward"] for r in ra] == [r["reward"] for r in rb]
    assert all(float(r["style"]) > 0 for r in ra)


def test_style_off_leaves_reward_alone(tmp_path):
    per_iter = 8 * 16
    Trainer(_small(2 * per_iter, style=False), tmp_path / "off").train(progress=False)
    cfg = _small(2 * per_iter, style=False)
    Trainer(dataclasses.replace(cfg, style=StyleConfig()), tmp_path / "default").train(progress=False)
    assert [r["reward"] for r in _rows(tmp_path / "off")] == [r["reward"] for r in _rows(tmp_path / "default")]
    assert all(r["style"] == "" for r in _rows(tmp_path / "off"))

def test_yaml_style_section(tmp_path):
    p = tmp_path / "c.yaml"
    p.write_text("style: {enabled: true, parts: [full, root], hidden: [64, 32]}\n")
    c = config_io.load(TrainConfig, p)
    assert c.style.parts == ("full", "root") and c.style.hidden == (64, 32) and c.style.enabled
