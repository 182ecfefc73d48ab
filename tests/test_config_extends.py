"""A config file that extends another: mappings merge key by key, the rest is replaced, and an error
names the file and line its field came from."""
import dataclasses

import pytest

from mhc_core import config as config_io
from mhc_core.paths import REPO_ROOT
from mhc_core.training.config import TrainConfig

BASE = """\
env:
  n_envs: 8
  clips: [WalkForward01, Idle_Ready]
  clip_weight_scale: {WalkForward01: 2, Idle_Ready: 3}
run: {name: base, max_wall_s: 60}
"""


def _write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text)
    return p


def test_a_child_changes_its_bases_fields(tmp_path):
    _write(tmp_path, "base.yaml", BASE)
    child = _write(tmp_path, "child.yaml", "extends: base.yaml\nenv:\n  clips: [RunForward]\n"
                                           "  clip_weight_scale: {RunForward: 5}\nrun: {name: child}\n")
    base, cfg = config_io.load(TrainConfig, tmp_path / "base.yaml"), config_io.load(TrainConfig, child)
    assert cfg.env.n_envs == 8  # kept
    assert cfg.env.clips == ("RunForward",)  # a list is replaced
    assert cfg.env.clip_weight_scale == {"WalkForward01": 2, "Idle_Ready": 3, "RunForward": 5}  # a mapping merges
    assert (cfg.run.name, cfg.run.max_wall_s) == ("child", 60)
    assert cfg == dataclasses.replace(base, env=dataclasses.replace(base.env, clips=("RunForward",),
                                                                    clip_weight_scale=cfg.env.clip_weight_scale),
                                      run=dataclasses.replace(base.run, name="child"))


def test_a_chain_of_three_and_a_base_in_another_folder(tmp_path):
    (tmp_path / "sub").mkdir()
    _write(tmp_path, "base.yaml", BASE)
    _write(tmp_path, "sub/mid.yaml", "extends: ../base.yaml\nrun: {max_wall_s: 30}\n")
    leaf = _write(tmp_path, "sub/leaf.yaml", "extends: mid.yaml\nenv: {n_envs: 4}\n")
    cfg = config_io.load(TrainConfig, leaf)
    assert (cfg.env.n_envs, cfg.run.max_wall_s, cfg.run.name) == (4, 30, "base")


def test_an_error_names_the_file_and_line_the_field_came_from(tmp_path):
    _write(tmp_path, "base.yaml", BASE.replace("n_envs: 8", "n_envs: 8\n  bogus_field: 1"))
    child = _write(tmp_path, "child.yaml", "extends: base.yaml\nrun: {name: child}\n")
    with pytest.raises(config_io.ConfigError, match=r"base\.yaml:3: unknown field 'env\.bogus_field'"):
        config_io.load(TrainConfig, child)
    _write(tmp_path, "base.yaml", BASE)
    child.write_text("extends: base.yaml\n\nenv:\n  n_envs: many\n")
    with pytest.raises(config_io.ConfigError, match=r"child\.yaml:4: field 'env\.n_envs': expected an integer"):
        config_io.load(TrainConfig, child)


@pytest.mark.parametrize("text, message", [
    ("extends: missing.yaml\n", r"child\.yaml:1: 'extends': no such config file .*missing\.yaml"),
    ("extends: [a.yaml]\n", r"child\.yaml:1: 'extends' must name a config file"),
    ("extends: child.yaml\n", r"child\.yaml:1: 'extends' makes a cycle"),
    ("env:\n  extends: base.yaml\n", r"child\.yaml:2: unknown field 'env\.extends'"),  # top level only
])
def test_a_bad_extends_is_a_clear_error(tmp_path, text, message):
    _write(tmp_path, "base.yaml", BASE)
    child = _write(tmp_path, "child.yaml", text)
    with pytest.raises(config_io.ConfigError, match=message):
        config_io.load(TrainConfig, child)


def test_a_base_that_is_not_a_mapping_and_a_nested_error_in_a_base(tmp_path):
    _write(tmp_path, "list.yaml", "- 1\n- 2\n")
    child = _write(tmp_path, "child.yaml", "extends: list.yaml\n")
    with pytest.raises(config_io.ConfigError, match=r"list\.yaml: a config extended by .*child\.yaml must be a mapping"):
        config_io.load(TrainConfig, child)
    _write(tmp_path, "base.yaml", "run: {name: b}\nenv: 5\n")
    child.write_text("extends: base.yaml\n")
    with pytest.raises(config_io.ConfigError, match=r"base\.yaml:2: 'env' must be a mapping"):
        config_io.load(TrainConfig, child)


def test_a_cycle_through_two_files(tmp_path):
    _write(tmp_path, "a.yaml", "extends: b.yaml\n")
    _write(tmp_path, "b.yaml", "extends: a.yaml\n")
    with pytest.raises(config_io.ConfigError, match=r"b\.yaml:1: 'extends' makes a cycle: .*a\.yaml -> .*b\.yaml -> .*a\.yaml"):
        config_io.load(TrainConfig, tmp_path / "a.yaml")


def test_the_step_56_config_is_step_54s_with_its_changes():
    base = config_io.load(TrainConfig, REPO_ROOT / "configs/stage1_distill_roar_slashleft.yaml")
    cfg = config_io.load(TrainConfig, REPO_ROOT / "configs/stage1_distill_slashdown.yaml")
    teachers = dict(base.distill.clip_teachers)
    teachers["checkpoints/clip_teacher_taunts.pt"] = ("Taunt_PoundChest",)
    teachers["checkpoints/clip_teacher_slashdown.pt"] = ("Atk_SlashDown",)
    assert cfg == dataclasses.replace(
        base, distill=dataclasses.replace(base.distill, clip_teachers=teachers),
        run=dataclasses.replace(base.run, name="stage1_distill_slashdown", max_wall_s=960.0,
                                init_from="runs/checkpoint_c5f9913.pt"))
