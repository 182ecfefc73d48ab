"""End to end: batched suite runs (PD baseline and a checkpoint trained here), the JSON files,
reproducibility, the CLI and the report."""
import dataclasses
import json

import numpy as np
import pytest
import torch
from click.testing import CliRunner

from mhc_core import config as config_io
from mhc_core.directives.directive import Directive, from_features
from mhc_core.evaluation import suites as S
from mhc_core.evaluation.baselines import ZeroPolicy, baseline
from mhc_core.evaluation.cli import eval_group
from mhc_core.evaluation.harness import load_controller, run_cases, run_suite
from mhc_core.evaluation.metrics import episode_metrics
from mhc_core.evaluation.report import PAPER_TABLE1, load_results, write_report
from mhc_core.evaluation.rollout import run_directives
from mhc_core.paths import REPO_ROOT
from mhc_core.sim.env import MHCEnv
from mhc_core.training.config import TrainConfig
from mhc_core.training.runner import Trainer

BALANCED = ("Counter_Atk01", 45)  # the one standing frame PD holds up for 5 s (tests/test_env.py)
TOP_KEYS = {"format", "suite", "controller", "seed", "batch", "episodes", "mpjpe_mm", "success", "mpjpe_mm_successful",
            "global_mm", "root_vel_error", "jitter", "failed_fraction", "fallen_fraction", "ref_jitter", "groups",
            "best", "worst", "wall_s", "cases"}
ROW_KEYS = {"case", "label", "group", "frames", "joints", "fail_threshold", "mpjpe_mm", "failed_fraction", "success",
            "global_mm", "root_vel_error", "jitter", "fallen_fraction", "ref_jitter"}


@pytest.fixture(scope="module")
def pd():
    return load_controller(None, "pd")


def hold_case(lib, steps=91, init=None):
    f = lib.features[lib.index(BALANCED[0])].slice(slice(BALANCED[1], BALANCED[1] + 1))
    d = from_features(f, label="hold")
    d = Directive(np.repeat(d.values, steps, 0), d.mask, 30, "hold", np.repeat(d.qpos, steps, 0), np.zeros((steps, 37)))
    return S.make_case("hold" if init is None else "hold-fallen", d, lib, init=init)


def test_zero_policy_is_the_pd_baseline(pd):
    assert isinstance(pd.model, ZeroPolicy) and pd.kind == "baseline" and pd.tag == "-pd"
    assert pd.env_cfg.actions.mode == "residual"
    assert torch.equal(pd.model.act_mean(torch.ones(3, 9)), torch.zeros(3, 31))
    with pytest.raises(ValueError, match="unknown baseline"):
        baseline("nope")


def test_success_separates_a_held_pose_from_a_fallen_start(lib, pd):
    from mhc_core.sim.character import build_model
    from mhc_core.sim.fallen import FallenPool

    pool = FallenPool.get(build_model(pd.env_cfg.physics), pd.env_cfg.physics)
    ok = hold_case(lib)
    fallen = hold_case(lib, init=pool.sample(np.random.default_rng(0), ok.directive.qpos[0, :2]))
    rows, metrics, qpos = run_cases(pd, [ok, fallen], batch=2, progress=False, library=lib)
    assert metrics[0].success and metrics[0].mpjpe_mm < 60 and rows[0]["fallen_fraction"] == 0
    assert not metrics[1].success and metrics[1].failed_fraction > 0.9 and rows[1]["fallen_fraction"] > 0.9
    assert qpos[0].shape == (91, 38)


def test_batching_sorting_and_padding_do_not_mix_cases_up(lib, pd):
    cases = S.build("combine", lib, episodes=5, seed=2)
    rows, metrics, _ = run_cases(pd, cases, batch=2, progress=False, library=lib)  # 3 batches, the last padded
    # each case alone, scored by hand from run_directives
    env = MHCEnv(dataclasses.replace(pd.env_cfg, n_envs=1, auto_reset=False, terminate_on_fall=False, fallen_init_prob=0.0,
                                     bank_size=1, compute_rewards=False, clips=None,
                                     episode=dataclasses.replace(pd.env_cfg.episode, length=400)), library=lib)
    for k, c in enumerate(cases):
        rec = run_directives(env, pd.model, [c.directive], c.length - 1)
        m = episode_metrics(rec.body_pos[1:, 0], c.ref_pos[1:], 1 / 30, joints=c.joints,
                            sim_root_vel=rec.root_vel[1:, 0], ref_root_vel=c.ref_root_vel[1:])
        assert m == metrics[k], c.name
        assert rows[k]["case"] == c.name and rows[k]["frames"] == c.length - 1
    env.close()
    assert len({m.mpjpe_mm for m in metrics}) == len(cases)  # the comparison can tell cases apart


def test_suite_json_schema_and_seeded_reproducibility(tmp_path, pd):
    a = run_suite("catchup", pd, episodes=4, seed=3, batch=4, progress=False, out_dir=tmp_path)
    on_disk = json.loads((tmp_path / "catchup-pd.json").read_text())
    assert TOP_KEYS <= set(on_disk) and on_disk["episodes"] == 4 == len(on_disk["cases"])
    assert all(ROW_KEYS <= set(r) for r in on_disk["cases"])
    assert on_disk["controller"] == {"kind": "baseline", "name": "pd"}
    assert set(on_disk["groups"]) <= {"pose", "fallen"}
    assert 0 <= on_disk["success"] <= 1 and on_disk["mpjpe_mm"] > 0
    assert on_disk["mpjpe_mm"] == pytest.approx(np.mean([r["mpjpe_mm"] for r in on_disk["cases"]]), abs=1e-3)
    with np.load(tmp_path / "catchup-pd.episodes.npz") as z:
        assert z["best_qpos"].shape[1] == 38 and json.loads(str(z["worst_row"]))["case"] == on_disk["worst"]
    b = run_suite("catchup", pd, episodes=4, seed=3, batch=4, progress=False, out_dir=None)
    c = run_suite("catchup", pd, episodes=4, seed=4, batch=4, progress=False, out_dir=None)
    strip = lambda r: {k: v for k, v in r.items() if k != "wall_s"}  # noqa: E731
    assert strip(a) == strip(b)
    assert [r["case"] for r in a["cases"]] != [r["case"] for r in c["cases"]]


@pytest.fixture(scope="module")
def checkpoint(tmp_path_factory):
    smoke = config_io.load(TrainConfig, REPO_ROOT / "configs" / "smoke.yaml")
    cfg = dataclasses.replace(smoke, run=dataclasses.replace(smoke.run, max_samples=2 * 8 * 16, save_every=1, eval_every=100),
                              env=dataclasses.replace(smoke.env, n_envs=8),
                              ppo=dataclasses.replace(smoke.ppo, steps_per_env=16, minibatch=64))
    run_dir = tmp_path_factory.mktemp("run")
    Trainer(cfg, run_dir).train(progress=False)
    return run_dir / "policy.pt"


def test_cli_runs_a_trained_checkpoint_and_the_baseline_then_reports(tmp_path, checkpoint):
    runner = CliRunner()
    out = tmp_path / "eval"
    args = ["imitation", "--checkpoint", str(checkpoint), "--episodes", "1", "--json", "--no-progress", "--batch", "2"]
    r = runner.invoke(eval_group, args + ["--out", str(out)])
    assert r.exit_code == 0, r.output
    res = json.loads(r.output)
    assert res["controller"]["kind"] == "policy" and res["episodes"] == 1 and (out / "imitation.json").is_file()
    again = runner.invoke(eval_group, args + ["--out", str(tmp_path / "again")])
    assert json.loads(again.output)["cases"] == res["cases"]  # a trained policy, seeded: identical numbers
    for suite in ("imitation", "complete-channels"):
        r = runner.invoke(eval_group, [suite, "--baseline", "pd", "--episodes", "1", "--out", str(out), "--no-progress"])
        assert r.exit_code == 0, r.output
        assert "MPJPE" in r.output
    assert (out / "imitation-pd.json").is_file() and (out / "complete-channels-pd.json").is_file()
    # without --checkpoint or --baseline: a usage error, not a traceback
    r = runner.invoke(eval_group, ["combine"])
    assert r.exit_code == 2 and "--checkpoint" in r.output
    r = runner.invoke(eval_group, ["combine", "--checkpoint", str(tmp_path / "missing.pt")])
    assert r.exit_code == 1 and "not found" in r.output

    res = load_results(out)
    assert set(res) == {"", "-pd"} and set(res["-pd"]) == {"imitation", "complete-channels"}
    text = write_report(out, videos=False, progress=False).read_text()
    for name, row in PAPER_TABLE1.items():  # the paper's rows, verbatim
        assert name in text and f"{row['imitation'][0]:.2f} | {row['imitation'][1]:.2f}" in text
    assert "PD baseline (no policy)" in text and "Ours (" in text
    assert f"{res['']['imitation']['mpjpe_mm']:.2f}" in text and f"{res['-pd']['imitation']['mpjpe_mm']:.2f}" in text
    assert (out / "fig6_channels.png").stat().st_size > 1000 and not (out / "fig6_joints.png").exists()


def test_report_renders_short_small_captioned_videos(tmp_path, pd):
    run_suite("imitation", pd, episodes=1, batch=1, progress=False, out_dir=tmp_path)
    text = write_report(tmp_path, videos=True, video_seconds=0.1, progress=False).read_text()
    import imageio.v2 as imageio

    frames = imageio.mimread(tmp_path / "videos" / "imitation-pd_best.mp4")
    assert len(frames) == 3 and frames[0].shape == (240, 320, 3)  # 0.1 s at 30 Hz, 320x240
    assert (tmp_path / "videos" / "imitation-pd_worst.mp4").is_file()
    assert "| Imitation | pd baseline (no policy) | [best](videos/imitation-pd_best.mp4)" in text


def test_the_report_labels_a_checkpoints_samples_as_its_last_runs():
    from mhc_core.evaluation.report import controller_label

    ours = {"imitation": {"controller": {"name": "checkpoints/mhc_policy.pt", "samples": 561152}}}
    assert controller_label("", ours) == "Ours (checkpoints/mhc_policy.pt, 0.6M samples in its last run)"
    assert controller_label("", {"imitation": {"controller": {"name": "runs/x/policy.pt"}}}) == "Ours (x/policy.pt)"
    assert controller_label("-pd", ours) == "PD baseline (no policy)"
