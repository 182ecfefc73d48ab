import csv
import dataclasses

import numpy as np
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
    track = [float(r["track"]) for r in rows]
    assert sum(track[-10:]) / 10 > sum(track[:10]) / 10 + 0.03, track  # measured: 0.44 -> 0.52 (AVX2 EPYC)
    # One evaluation episode, whose success flips between runs on different CPUs (30 -> 126 -> 90 mm
    # on an AVX2 EPYC): the trained policy's best against the first.
    evals = [float(r["eval_mpjpe_mm"]) for r in rows if r["eval_mpjpe_mm"]]
    assert len(evals) >= 3
    assert min(evals[1:]) < 0.5 * evals[0], evals
    lengths = [float(r["episode_length"]) for r in rows if r["episode_length"]]
    assert sum(lengths[-5:]) / 5 > sum(lengths[:5]) / 5
    model, env_cfg, meta = load_policy(tmp_path / "policy.pt")
    assert env_cfg == SMOKE.env and meta["samples"] == SMOKE.run.max_samples


def _small(samples):
    run = dataclasses.replace(SMOKE.run, max_samples=samples, save_every=2, eval_every=2)
    env = dataclasses.replace(SMOKE.env, n_envs=8)
    return dataclasses.replace(SMOKE, run=run, env=env, ppo=dataclasses.replace(SMOKE.ppo, steps_per_env=16, minibatch=64))


def test_snapshots_keep_the_policy_every_n_iterations(tmp_path):
    cfg = _small(5 * 8 * 16)
    cfg = dataclasses.replace(cfg, run=dataclasses.replace(cfg.run, snapshot_every=2))
    trainer = Trainer(cfg, tmp_path)
    trainer.train(progress=False)
    snaps = sorted(p.name for p in (tmp_path / "snapshots").iterdir())
    assert snaps == ["policy_000002.pt", "policy_000004.pt"]
    model, _, meta = load_policy(tmp_path / "snapshots" / "policy_000004.pt")
    assert meta["iteration"] == 4 and meta["samples"] == 4 * 8 * 16
    # a snapshot is the policy of its iteration, not the run's last one
    last = trainer.model.state_dict()
    assert any(not torch.equal(model.state_dict()[k], last[k]) for k in last)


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


def test_init_from_starts_from_another_runs_weights(tmp_path):
    Trainer(_small(2 * 8 * 16), tmp_path / "first").train(progress=False)
    src, _, _ = load_policy(tmp_path / "first" / "policy.pt")
    cfg = _small(8 * 16)
    cfg = dataclasses.replace(cfg, run=dataclasses.replace(cfg.run, init_from=str(tmp_path / "first" / "policy.pt")))
    warm = Trainer(cfg, tmp_path / "second")
    for k, v in src.state_dict().items():
        assert torch.equal(warm.model.state_dict()[k], v), k
    cold = Trainer(_small(8 * 16), tmp_path / "third")
    assert not torch.equal(cold.model.norm.mean, src.norm.mean)


def test_init_from_a_mismatched_network_is_a_clear_error(tmp_path):
    Trainer(_small(8 * 16), tmp_path / "first").train(progress=False)
    cfg = _small(8 * 16)
    cfg = dataclasses.replace(cfg, network=dataclasses.replace(cfg.network, actor=(64, 32)),
                              run=dataclasses.replace(cfg.run, init_from=str(tmp_path / "first" / "policy.pt")))
    with pytest.raises(CheckpointError, match="run.init_from weights do not fit"):
        Trainer(cfg, tmp_path / "second")


def test_adaptive_lr_follows_the_kl():
    from mhc_core.training.ppo import PPOConfig, adapt_lr

    cfg = PPOConfig(desired_kl=0.01, lr_min=1e-5, lr_max=1e-3)
    opt = torch.optim.Adam([torch.nn.Parameter(torch.zeros(1))], lr=1e-4)
    adapt_lr(opt, 0.05, cfg)
    assert opt.param_groups[0]["lr"] == pytest.approx(1e-4 / 1.5)
    adapt_lr(opt, 0.001, cfg)
    adapt_lr(opt, 0.001, cfg)
    assert opt.param_groups[0]["lr"] == pytest.approx(1.5e-4)
    adapt_lr(opt, 0.01, cfg)  # inside the band: unchanged
    assert opt.param_groups[0]["lr"] == pytest.approx(1.5e-4)
    for _ in range(30):
        adapt_lr(opt, 1.0, cfg)
    assert opt.param_groups[0]["lr"] == pytest.approx(1e-5)


def test_resume_after_a_kill_logs_each_iteration_once(tmp_path):
    import shutil

    per_iter = 8 * 16
    Trainer(_small(4 * per_iter), tmp_path / "straight").train(progress=False)
    run = tmp_path / "killed"
    Trainer(_small(2 * per_iter), run).train(progress=False)
    shutil.copy(run / "resume.pt", tmp_path / "at2.pt")
    Trainer(_small(3 * per_iter), run, resume=True).train(progress=False)
    shutil.copy(tmp_path / "at2.pt", run / "resume.pt")  # killed after logging iteration 3, before saving it
    Trainer(_small(4 * per_iter), run, resume=True).train(progress=False)
    rows = _rows(run)
    assert [r["iteration"] for r in rows] == ["1", "2", "3", "4"]
    assert [r["reward"] for r in rows] == [r["reward"] for r in _rows(tmp_path / "straight")]


def test_a_changed_log_std_wins_over_the_warm_start(tmp_path):
    Trainer(_small(8 * 16), tmp_path / "first").train(progress=False)
    cfg = _small(8 * 16)
    cfg = dataclasses.replace(cfg, network=dataclasses.replace(cfg.network, log_std=-2.9),
                              run=dataclasses.replace(cfg.run, init_from=str(tmp_path / "first" / "policy.pt")))
    assert torch.allclose(Trainer(cfg, tmp_path / "second").model.log_std, torch.tensor(-2.9))


def test_inference_without_autograd_gives_the_training_paths_numbers_after_every_update():
    """Rollouts (no autograd) use bf16 weight copies cast once per update; PPO ratios need them to
    equal autocast's numbers on the update path exactly, also after the weights change."""
    from mhc_core.training.networks import ActorCritic, NetworkConfig

    torch.manual_seed(0)
    model = ActorCritic(300, 5, NetworkConfig(encoder=(32,), embedding=8, actor=(32, 16), critic=(32, 16)))
    model.actor.bf16 = model.critic.bf16 = True  # the bf16 path, also on a CPU that emulates it
    for p in model.parameters():
        p.data.normal_(0, 0.1)
    obs = torch.randn(16, 300)
    opt = torch.optim.Adam(model.parameters(), lr=1e-2)
    before = None
    for _ in range(3):
        model.act(obs)  # a rollout step first: its bf16 copies, made under inference_mode, serve no_grad too
        train_path = model.act_mean(obs).detach()
        with torch.no_grad():
            rollout_path = model.act_mean(obs)
            value_rollout = model.value(obs)
        value_train = model.value(obs).detach()
        assert torch.equal(train_path, rollout_path) and torch.equal(value_train, value_rollout)
        if before is not None:
            assert not torch.equal(train_path, before)  # the update changed the weights, and the copies followed
        before = train_path
        opt.zero_grad()
        (model.act_mean(obs).pow(2).mean() + model.value(obs).pow(2).mean()).backward()
        opt.step()


def test_bf16_runs_only_where_the_cpu_has_bf16_units(monkeypatch):
    """Emulated bf16 is 7x slower than fp32 (networks.native_bf16): without the units, fp32."""
    from mhc_core.training import networks, style
    from mhc_core.training.networks import ActorCritic, NetworkConfig

    small = NetworkConfig(encoder=(16,), embedding=4, actor=(16,), critic=(16,))
    for native in (False, True):
        monkeypatch.setattr(networks, "native_bf16", lambda native=native: native)
        monkeypatch.setattr(style, "native_bf16", lambda native=native: native)
        model = ActorCritic(300, 5, small)
        assert model.actor.bf16 is native and model.critic.bf16 is native
        assert style.PartDiscriminator(8, (4,), bf16=True).bf16 is native
        assert ActorCritic(300, 5, dataclasses.replace(small, bf16=False)).actor.bf16 is False


def test_a_rollout_step_samples_what_the_distribution_does():
    """act() writes distribution(obs)'s sample and log_prob out: the same draws and numbers."""
    from mhc_core.training.networks import ActorCritic, NetworkConfig

    model = ActorCritic(300, 5, NetworkConfig(encoder=(16,), embedding=4, actor=(16,), critic=(16,), log_std=-1.3))
    obs = torch.randn(32, 300)
    torch.manual_seed(11)
    action, logp = model.act(obs)
    torch.manual_seed(11)
    with torch.no_grad():
        dist = model.distribution(obs)
        expected = dist.sample()
    assert torch.equal(action, expected) and torch.equal(logp, dist.log_prob(expected).sum(-1))


def test_blending_two_policies_interpolates_every_weight(tmp_path):
    from click.testing import CliRunner

    from mhc_core.cli import main
    from mhc_core.training.checkpoint import blend_policies, save_policy
    from mhc_core.training.networks import ActorCritic

    cfg = _small(8 * 16)
    models = []
    for k in range(2):
        torch.manual_seed(k)
        m = ActorCritic(cfg.env.obs_size, 31, cfg.network)
        m.norm.mean.normal_()
        save_policy(m, cfg.env, tmp_path / f"p{k}.pt", {"samples": 100 * k})
        models.append(m.state_dict())
    for w in (0.0, 0.3, 1.0):
        model, env_cfg, meta = blend_policies(tmp_path / "p0.pt", tmp_path / "p1.pt", w)
        for name, value in model.state_dict().items():
            expected = (1 - w) * models[0][name] + w * models[1][name]
            if name == "log_std":
                continue  # the same here, and not a weight: the next test
            assert torch.allclose(value, expected, atol=1e-6), name
        assert env_cfg == cfg.env and meta["blend"]["weight"] == w
    result = CliRunner().invoke(main, ["blend", str(tmp_path / "p0.pt"), str(tmp_path / "p1.pt"), "--weight", "0.5",
                                       "--out", str(tmp_path / "mid.pt")])
    assert result.exit_code == 0, result.output
    assert load_policy(tmp_path / "mid.pt")[2]["blend"]["weight"] == 0.5
    other = ActorCritic(cfg.env.obs_size, 31, dataclasses.replace(cfg.network, embedding=cfg.network.embedding + 1))
    save_policy(other, cfg.env, tmp_path / "other.pt")
    with pytest.raises(CheckpointError, match="only the same network blends"):
        blend_policies(tmp_path / "p0.pt", tmp_path / "other.pt", 0.5)


def test_a_blend_keeps_the_second_policys_exploration_noise(tmp_path):
    """A fine-tune that explored with another network.log_std still blends with its start; the
    noise is the second's, not interpolated (the deployed policy acts by its mean)."""
    from mhc_core.training.checkpoint import blend_policies, save_policy
    from mhc_core.training.networks import ActorCritic

    cfg = _small(8 * 16)
    for k, log_std in enumerate((-2.9, -2.3)):
        torch.manual_seed(k)
        save_policy(ActorCritic(cfg.env.obs_size, 31, dataclasses.replace(cfg.network, log_std=log_std)), cfg.env,
                    tmp_path / f"p{k}.pt")
    model, _, _ = blend_policies(tmp_path / "p0.pt", tmp_path / "p1.pt", 0.5)
    assert torch.allclose(model.log_std, torch.full_like(model.log_std, -2.3))
    assert model.cfg.log_std == -2.3


@pytest.mark.parametrize("path", sorted((REPO_ROOT / "configs").glob("*.yaml")), ids=lambda p: p.name)
def test_every_committed_config_loads(path):
    # The model card cites each config as the command that reproduces a step: a renamed field
    # would otherwise surface only when someone reruns it.
    cfg = config_io.load(TrainConfig, path)
    assert cfg.run.name


def test_the_episode_tally_separates_drift_terminations_from_all_terminations():
    from mhc_core.training.runner import EpisodeTally

    tally = EpisodeTally()
    tally.add({"episode_length": np.array([10, 20, 30, 40]), "episode_terminated": np.array([True, True, True, False]),
               "episode_drifted": np.array([True, False, True, False]),
               "episode_fallen_start": np.zeros(4, bool), "episode_got_up": np.zeros(4, bool)})
    tally.add({})  # a step where no episode ended
    row = tally.row()
    assert (row["episode_length"], row["fall_rate"], row["drift_rate"], row["getup_rate"]) == (25.0, 0.75, 0.5, "")
