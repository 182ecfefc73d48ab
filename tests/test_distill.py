import csv
import dataclasses
import types

import numpy as np
import pytest
import torch

from mhc_core import config as config_io
from mhc_core.directives.episodes import scaled_weights
from mhc_core.motion.clip import short_name
from mhc_core.motion.library import load_library
from mhc_core.paths import REPO_ROOT
from mhc_core.training.checkpoint import CheckpointError, load_policy, save_policy
from mhc_core.training.config import TrainConfig
from mhc_core.directives.layout import LAYOUT
from mhc_core.sim.observations import PROPRIO_SIZE, directive_root_heights
from mhc_core.training.distill import (DistillConfig, LabelBuffer, Teachers, distill_update, full_teacher_view,
                                      teacher_view)
from mhc_core.training.networks import ActorCritic
from mhc_core.training.runner import DistillTrainer, trainer_for

SMOKE = config_io.load(TrainConfig, REPO_ROOT / "configs" / "smoke.yaml")
N_ACTIONS = 31
# rows for the frame-routed teachers' tests: the same clip under its full and short names, a row
# with joints masked, and a row of the other fall
FALLS_ENV = dataclasses.replace(SMOKE.env, clips=("Fall_Backward", "Fall_Left"))
FALL_EPISODES = ["full", "full", "full", "full+joints", "full", "full"]
FALL_ROW_CLIPS = ["RL_Avatar_Fall_Backward_Motion", "Fall_Backward", "Fall_Backward", "Fall_Backward", "Fall_Left",
                  "Fall_Backward"]


def _teacher(path, seed, env_cfg=SMOKE.env, scale=0.3):
    """A policy whose actions are far from a fresh student's (whose head starts near zero)."""
    torch.manual_seed(seed)
    model = ActorCritic(env_cfg.obs_size, N_ACTIONS, SMOKE.network)
    torch.nn.init.normal_(model.actor.head.weight, std=scale / 8)
    save_policy(model, env_cfg, path)
    return path


def _drawn(clips):
    """check_clips' arguments for an env over `clips` at the data set's sampling weights."""
    lib = load_library(clips)
    return lib, lib.weights


def _distill_cfg(tmp_path, iterations):
    teacher = _teacher(tmp_path / "teacher.pt", seed=1)
    run = dataclasses.replace(SMOKE.run, max_samples=iterations * 8 * 16, save_every=2, eval_every=100)
    env = dataclasses.replace(SMOKE.env, n_envs=8)
    ppo = dataclasses.replace(SMOKE.ppo, steps_per_env=16)
    d = DistillConfig(walk_teacher=str(teacher), buffer=512, minibatch=128, updates=4, lr=1e-3)
    return dataclasses.replace(SMOKE, run=run, env=env, ppo=ppo, distill=d)


def test_the_label_buffer_keeps_the_last_samples_and_round_trips():
    buf = LabelBuffer(5, 2, 1)
    buf.add(torch.arange(6.).reshape(3, 2), torch.tensor([[0.], [1.], [2.]]), torch.tensor([True, False, True]))
    buf.add(torch.arange(6., 14.).reshape(4, 2), torch.tensor([[3.], [4.], [5.], [6.]]), torch.tensor([False] * 4))
    assert buf.size == 5 and sorted(buf.target[:, 0].tolist()) == [2., 3., 4., 5., 6.]
    buf.add(torch.tensor([[14., 15.]]), torch.tensor([[7.]]), torch.tensor([False]), torch.tensor([True]))
    buf.add(torch.tensor([[16., 17.]]), torch.tensor([[8.]]), torch.tensor([False]), None, torch.tensor([3.]))
    obs, target, down, raised, weight = buf.sample(50, torch.Generator().manual_seed(0))
    assert torch.equal(obs[:, 0], 2 * target[:, 0])  # samples stay together
    assert torch.equal(down, target[:, 0] == 2) and torch.equal(raised, target[:, 0] == 7)
    assert torch.equal(weight, torch.where(target[:, 0] == 8, 3.0, 1.0))
    evicting = LabelBuffer(2, 2, 1)
    evicting.add(torch.zeros(2, 2), torch.zeros(2, 1), torch.tensor([False, False]), None, torch.tensor([3., 3.]))
    evicting.add(torch.zeros(1, 2), torch.ones(1, 1), torch.tensor([False]))  # over the first weighted row
    assert sorted(evicting.weight.tolist()) == [1.0, 3.0]
    again = LabelBuffer(5, 2, 1)
    again.load_state_dict(buf.state_dict())
    assert torch.equal(again.obs, buf.obs) and torch.equal(again.down, buf.down)
    assert torch.equal(again.raised, buf.raised) and torch.equal(again.weight, buf.weight)
    assert again.pos == buf.pos and again.size == buf.size
    # saved before distill.rise_height and distill.clip_weights
    old = {k: v for k, v in buf.state_dict().items() if k not in ("raised", "weight")}
    again.load_state_dict(old)
    assert not again.raised.any() and (again.weight == 1).all()
    with pytest.raises(CheckpointError, match="does not fit"):
        LabelBuffer(4, 2, 1).load_state_dict(buf.state_dict())


def test_down_states_get_the_getup_teachers_label(tmp_path):
    walk, getup = _teacher(tmp_path / "w.pt", 1), _teacher(tmp_path / "g.pt", 2)
    teachers = Teachers(DistillConfig(walk_teacher=str(walk), getup_teacher=str(getup)), SMOKE.env)
    obs = torch.randn(6, SMOKE.env.obs_size)
    down = np.array([True, False, False, True, False, False])
    labels = teachers.label(obs, teachers.route(down, [""] * 6))
    with torch.no_grad():
        w, g = load_policy(walk)[0].act_mean(obs), load_policy(getup)[0].act_mean(obs)
    close = dict(atol=1e-6)  # a matmul's rounding moves with the batch it is in
    assert torch.allclose(labels[down], g[down], **close) and torch.allclose(labels[~down], w[~down], **close)
    assert not torch.allclose(w, g, atol=1e-2)
    assert torch.allclose(teachers.label(obs, teachers.route(np.zeros(6, bool), [""] * 6)), w, **close)


def test_the_walking_teacher_sees_a_rising_start_under_a_standing_directive_asked_to_rise():
    n, obs = 5, torch.rand(5, SMOKE.env.obs_size)
    heights = directive_root_heights(obs.numpy())
    assert heights.shape[1] == len(SMOKE.env.window)
    heights[:] = 0.73  # standing
    heights[3] = 0.55  # a crouch: not raised
    assert obs[0, PROPRIO_SIZE + 2] == pytest.approx(0.73)  # the first window step's root height
    mask = np.ones((n, LAYOUT.size), bool)
    mask[4, LAYOUT.slices["root_z"]] = False  # no height given: not raised
    env = types.SimpleNamespace(rising=np.array([True, True, False, True, True]), mask=mask)
    route = np.array([0, 2, 0, 0, 0])  # row 1 has its own teacher
    seen, rows, masks = teacher_view(obs, route, env, rise_height=0.9)
    assert masks is None  # no down_view: every teacher sees the student's masks
    assert rows.tolist() == [True, False, False, False, False]
    raised = directive_root_heights(seen.numpy())
    assert np.allclose(raised[0], 0.9) and torch.equal(seen[0, :PROPRIO_SIZE], obs[0, :PROPRIO_SIZE])
    assert torch.equal(seen[1:], obs[1:])
    plain, none, _ = teacher_view(obs, route, env, rise_height=None)
    assert plain is obs and not none.any()
    again, unchanged, _ = teacher_view(seen, route, env, rise_height=0.9)  # already asking that much
    assert again is seen and not unchanged.any()
    with pytest.raises(ValueError, match="rise_height"):
        DistillConfig(walk_teacher="w.pt", rise_height=0.5)


def test_down_view_shows_the_getup_teacher_the_states_down_through_a_narrower_mask(tmp_path):
    """distill.down_view: the get-up teacher's rows (route 1) are observed through the preset
    (observations.narrowed), and their labels read its PD targets under that mask in the student's
    mapping: residuals around the directive's joints for the student, absolute for the teacher."""
    from mhc_core.directives.masks import preset
    from mhc_core.sim.env import MHCEnv
    from mhc_core.sim.observations import narrowed

    walk, getup = _teacher(tmp_path / "w.pt", 1), _teacher(tmp_path / "g.pt", 2, scale=3.0)
    cfg = DistillConfig(walk_teacher=str(walk), getup_teacher=str(getup), down_view="root")
    teachers = Teachers(cfg, SMOKE.env)
    env = MHCEnv(dataclasses.replace(SMOKE.env, n_envs=4))
    env.reset()
    env.values[3, :, LAYOUT.slices["root_z"]] = 0.2  # a directive on the ground itself: keeps its pose
    obs = torch.from_numpy(env.observe())
    assert (directive_root_heights(obs.numpy())[:3] > 0.6).all()  # Idle_Ready stands
    route = np.array([1, 0, 1, 1])
    seen, raised, masks = teacher_view(obs, route, env, rise_height=None, down_view=cfg.down_view)
    assert not raised.any()
    root = preset("root")
    np.testing.assert_array_equal(masks[[0, 2]], env.mask[[0, 2]] & root)
    np.testing.assert_array_equal(masks[[1, 3]], env.mask[[1, 3]])
    np.testing.assert_array_equal(seen[[0, 2]].numpy(), narrowed(obs[[0, 2]].numpy(), masks[[0, 2]]))
    assert torch.equal(seen[[1, 3]], obs[[1, 3]]) and not torch.equal(seen[0], obs[0])
    route = np.array([1, 0, 1, 0])
    labels = teachers.label(seen, route, env, masks)
    plain = teachers.label(seen, route, env)  # the same observations, read as if under the student's mask
    assert torch.equal(labels[[1, 3]], plain[[1, 3]])
    assert (labels[[0, 2]] - plain[[0, 2]]).abs().max() > 1e-2
    # the labels give the teacher's own PD targets where the student's mapping reaches them
    with torch.no_grad():
        a = load_policy(getup)[0].act_mean(seen[[0, 2]]).clamp(-1, 1).numpy()
    ref, dof_vel = env.action_inputs(velocity=True)
    want = env.action_map.targets(a, ref[[0, 2]], masks[[0, 2]], dof_vel[[0, 2]])
    got = env.action_map.targets(labels[[0, 2]].numpy(), ref[[0, 2]], env.mask[[0, 2]], dof_vel[[0, 2]])
    inside = np.abs(labels[[0, 2]].numpy()) < 1 - 1e-6
    assert inside.mean() > 0.3
    np.testing.assert_allclose(got[inside], want[inside], atol=1e-4)
    env.close()
    with pytest.raises(ValueError, match="down_view: unknown mask preset 'nope'"):
        DistillConfig(walk_teacher="w.pt", getup_teacher="g.pt", down_view="nope")
    with pytest.raises(ValueError, match="down_view needs distill.getup_teacher"):
        DistillConfig(walk_teacher="w.pt", down_view="root")


def test_a_humanoid_down_is_labelled_in_the_absolute_mapping_where_absolute_when_down(tmp_path):
    """actions.absolute_when_down with distill.down_view: a humanoid on the ground under a standing
    full directive gets the get-up teacher's PD targets exactly (no clipping: the absolute mapping
    reaches them), where the residual mapping would clip them."""
    from mhc_core.sim.env import MHCEnv
    from mhc_core.sim.fallen import FallenPool

    walk, getup = _teacher(tmp_path / "w.pt", 1), _teacher(tmp_path / "g.pt", 2, scale=3.0)
    env_cfg = dataclasses.replace(SMOKE.env, n_envs=2,
                                  actions=dataclasses.replace(SMOKE.env.actions, absolute_when_down=True))
    teachers = Teachers(DistillConfig(walk_teacher=str(walk), getup_teacher=str(getup), down_view="root"), env_cfg)
    env = MHCEnv(env_cfg)
    env.reset()
    q, v = FallenPool.get(env.model, env.cfg.physics).sample(np.random.default_rng(0), (0.0, 0.0))
    env.place(np.array([0]), q[None], v[None])
    assert env.is_fallen(env.state).tolist() == [True, False] and env.mask[0].all()
    obs, route = torch.from_numpy(env.observe()), np.array([1, 0])
    seen, _, masks = teacher_view(obs, route, env, rise_height=None, down_view="root")
    labels = teachers.label(seen, route, env, masks).numpy()
    with torch.no_grad():
        a = load_policy(getup)[0].act_mean(seen[:1]).clamp(-1, 1).numpy()
    ref, dof_vel = env.action_inputs(velocity=True)
    down = env.is_fallen(env.state)
    want = env.action_map.targets(a, ref[:1], masks[:1], dof_vel[:1], down[:1])
    got = env.action_map.targets(labels[:1], ref[:1], env.mask[:1], dof_vel[:1], down[:1])
    np.testing.assert_allclose(got, want, atol=1e-4)
    # the teacher's mapping is the student's (smoke's), both absolute here: its actions unchanged
    np.testing.assert_allclose(labels[0], a[0], atol=1e-5)
    residual = dataclasses.replace(env_cfg.actions, absolute_when_down=False)
    from mhc_core.sim.actions import ActionMap
    clipped = ActionMap(env.model, residual).actions_for(want, ref[:1], env.mask[:1], dof_vel[:1], clip=False)
    assert (np.abs(clipped) > 1).any()  # the residual mapping around the standing clip would not
    env.close()


def test_rise_weight_weighs_the_raised_labels_in_the_loss():
    def loss_after_one_step(weight):
        torch.manual_seed(0)
        model = ActorCritic(SMOKE.env.obs_size, 1, SMOKE.network)
        buf = LabelBuffer(64, SMOKE.env.obs_size, 1)
        raised = torch.arange(64) < 8
        buf.add(torch.randn(64, SMOKE.env.obs_size), torch.where(raised, 5.0, 0.0)[:, None], torch.zeros(64, dtype=torch.bool), raised)
        cfg = DistillConfig(walk_teacher="w.pt", minibatch=64, buffer=64, updates=1, rise_weight=weight)
        log = distill_update(model, torch.optim.SGD(model.actor.parameters(), lr=0.0), buf, cfg,
                             torch.Generator().manual_seed(0))
        return log
    plain, weighted = loss_after_one_step(1.0), loss_after_one_step(10.0)
    # the same per-row errors; the raised rows (the large ones) count ten times in the loss
    assert plain["distill_loss_raised"] == pytest.approx(weighted["distill_loss_raised"])
    assert weighted["distill_loss"] > plain["distill_loss"] * 2
    with pytest.raises(ValueError, match="rise_weight"):
        DistillConfig(walk_teacher="w.pt", rise_weight=0.0)


def test_clip_weights_weigh_the_labels_in_the_loss(tmp_path):
    def log_after_one_step(rows_weighted, clip_weights):
        """One update over 64 rows (8 of them labelled under a clip weight of 10 where `rows_weighted`)
        with `clip_weights` in the config: its log, and the per-row errors and weights of the rows it drew."""
        torch.manual_seed(0)
        model = ActorCritic(SMOKE.env.obs_size, 1, SMOKE.network)
        buf = LabelBuffer(64, SMOKE.env.obs_size, 1)
        heavy = torch.arange(64) < 8
        weight = torch.where(heavy, 10.0, 1.0) if rows_weighted else None
        buf.add(torch.randn(64, SMOKE.env.obs_size), torch.where(heavy, 5.0, 0.0)[:, None],
                torch.zeros(64, dtype=torch.bool), None, weight)
        cfg = DistillConfig(walk_teacher="w.pt", clip_teachers={"c.pt": ("Taunt_Roar",)}, clip_weights=clip_weights,
                            minibatch=64, buffer=64, updates=1)
        log = distill_update(model, torch.optim.SGD(model.actor.parameters(), lr=0.0), buf, cfg,
                             torch.Generator().manual_seed(0))
        obs, target, _, _, w = buf.sample(64, torch.Generator().manual_seed(0))  # the rows it drew
        with torch.no_grad():
            err = (model.act_mean(obs) - target).pow(2).sum(-1)
        return log, err, w
    (plain, err, ones), (weighted, same_err, w) = (log_after_one_step(False, None),
                                                   log_after_one_step(True, {"Taunt_Roar": 10.0}))
    assert torch.equal(err, same_err) and (ones == 1).all() and set(w.tolist()) == {1.0, 10.0}
    # the weighted mean of the same per-row errors: the weighted rows count ten times
    assert plain["distill_loss"] == pytest.approx(err.mean().item(), rel=1e-5)
    assert weighted["distill_loss"] == pytest.approx(((w * err).sum() / w.sum()).item(), rel=1e-5)
    assert plain["distill_loss_weighted"] == ""
    assert weighted["distill_loss_weighted"] == pytest.approx(err[w == 10].mean().item(), rel=1e-5)
    # rows labelled under clip weights keep them when a resumed run's config drops the weights
    resumed, resumed_err, resumed_w = log_after_one_step(True, None)
    assert torch.equal(resumed_w, w)
    assert resumed["distill_loss"] == pytest.approx(((w * resumed_err).sum() / w.sum()).item(), rel=1e-5)
    with pytest.raises(ValueError, match=r"clip_weights: Taunt_Roar given twice \(the second as "
                                         r"RL_Avatar_Taunt_Roar_Motion: 2; the first 4\)"):
        Teachers(DistillConfig(walk_teacher=str(_teacher(tmp_path / "w.pt", 1)),
                               clip_teachers={str(_teacher(tmp_path / "c.pt", 2)): ("Taunt_Roar",)},
                               clip_weights={"Taunt_Roar": 4, "RL_Avatar_Taunt_Roar_Motion": 2}), SMOKE.env)
    for bad in (0.0, -1.0, float("nan"), float("inf")):
        with pytest.raises(ValueError, match="clip_weights must be positive and finite"):
            DistillConfig(walk_teacher="w.pt", clip_teachers={"c.pt": ("Taunt_Roar",)}, clip_weights={"Taunt_Roar": bad})
    with pytest.raises(ValueError, match="clip_weights needs a clip, frame or trajectory teacher"):
        DistillConfig(walk_teacher="w.pt", clip_weights={"Taunt_Roar": 2.0})


def test_clip_weights_weigh_only_the_rows_their_clips_teachers_label(tmp_path):
    walk, getup, clip, fall, arm = (str(_teacher(tmp_path / f"{n}.pt", seed)) for n, seed in
                                    (("w", 1), ("g", 2), ("c", 3), ("f", 4), ("a", 5)))
    cfg = DistillConfig(walk_teacher=walk, getup_teacher=getup, clip_teachers={clip: ("Atk_SlashRight", "Taunt_Roar")},
                        frame_teachers={fall: {"Fall_Left": 0}}, label_teachers={"joystick:joystick_sword_arm": arm},
                        clip_weights={"RL_Avatar_Taunt_Roar_Motion": 4.0, "Fall_Left": 2.0})
    teachers = Teachers(cfg, SMOKE.env)
    episodes = ["full", "full", "full+joints", "full", "full", "full", "joystick:joystick_sword_arm"]
    clips = ["Taunt_Roar", "Atk_SlashRight", "Taunt_Roar", "Taunt_Roar", "RL_Avatar_Fall_Left_Motion", "Fall_Left",
             "Taunt_Roar"]
    down = np.array([False, False, False, True, True, False, False])
    route = teachers.route(down, episodes, clips, np.full(7, 5), np.zeros(7, bool))
    assert route.tolist() == [3, 3, 0, 1, 4, 4, 2]
    # Roar's clip teacher's row, not the walking teacher's row of it (joints masked), the get-up
    # teacher's (down) nor the label teacher's (an episode of its own); Fall_Left's frame teacher's
    # rows, down or not, under either name
    assert teachers.weights(route, clips).tolist() == [4.0, 1.0, 1.0, 1.0, 2.0, 2.0, 1.0]
    assert Teachers(dataclasses.replace(cfg, clip_weights=None), SMOKE.env).weights(route, clips) is None
    with pytest.raises(ValueError, match=r"clip_weights: no clip, frame or trajectory teacher labels Fall_Right "
                                         r"\(they label Atk_SlashRight, Fall_Left, Taunt_Roar\)"):
        Teachers(dataclasses.replace(cfg, clip_weights={"Fall_Right": 2.0}), SMOKE.env)


def test_a_label_teacher_labels_its_episodes_states_that_are_not_down(tmp_path):
    walk, getup, arm = (str(_teacher(tmp_path / f"{n}.pt", seed)) for n, seed in (("w", 1), ("g", 2), ("a", 3)))
    cfg = DistillConfig(walk_teacher=walk, getup_teacher=getup, label_teachers={"joystick:joystick_sword_arm": arm})
    teachers = Teachers(cfg, SMOKE.env)
    down = np.array([False, False, True, False, True])
    episodes = ["joystick:joystick_sword_arm+joints", "joystick:joystick_upper", "joystick:joystick_sword_arm",
                "full", "full"]
    route = teachers.route(down, episodes)
    assert route.tolist() == [2, 0, 1, 0, 1]  # down before the episode's own teacher
    obs = torch.randn(5, SMOKE.env.obs_size)
    labels = teachers.label(obs, route)
    with torch.no_grad():
        expect = [load_policy(p)[0].act_mean(obs) for p in (walk, getup, arm)]
    for row, k in enumerate(route):
        assert torch.allclose(labels[row], expect[k][row], atol=1e-6), row
    with pytest.raises(ValueError, match="label_teachers needs distill.walk_teacher"):
        DistillConfig(label_teachers={"full": arm})


def test_a_clip_teacher_labels_full_episodes_on_its_clips_that_are_not_down(tmp_path):
    walk, getup, arm, clip = (str(_teacher(tmp_path / f"{n}.pt", seed)) for n, seed in
                              (("w", 1), ("g", 2), ("a", 3), ("c", 4)))
    cfg = DistillConfig(walk_teacher=walk, getup_teacher=getup, label_teachers={"joystick": arm},
                        clip_teachers={clip: ("Atk_SlashRight", "Taunt_Roar")})
    teachers = Teachers(cfg, SMOKE.env)
    assert teachers.needs_clips
    episodes = ["full", "full", "full+joints", "root", "full", "joystick:root"]
    clips = ["RL_Avatar_Atk_SlashRight_Motion", "WalkForward01", "Taunt_Roar", "Taunt_Roar", "Taunt_Roar", ""]
    down = np.array([False, False, False, False, True, False])
    route = teachers.route(down, episodes, clips)
    # only whole directives (no joints masked) on its clips, and the get-up teacher's when down
    assert route.tolist() == [3, 0, 0, 0, 1, 2]
    obs = torch.randn(6, SMOKE.env.obs_size)
    with torch.no_grad():
        expect = load_policy(clip)[0].act_mean(obs)
    assert torch.allclose(teachers.label(obs, route)[0], expect[0], atol=1e-6)
    with pytest.raises(ValueError, match="needs each row's clip"):
        teachers.route(down, episodes)
    with pytest.raises(ValueError, match="clip_teachers needs distill.walk_teacher"):
        DistillConfig(clip_teachers={clip: ("Taunt_Roar",)})


def test_a_trajectory_teacher_labels_its_clips_full_episodes_down_or_not_by_frame(tmp_path):
    """distill.trajectory_teachers: rows of "full" episodes on its clip at a frame its offsets cover
    take its controller's action plus that frame's offset, clipped to [-1, 1], down or not."""
    from mhc_core.training.trajectory_teacher import TrajectoryTeacher

    walk, getup, base = (str(_teacher(tmp_path / f"{n}.pt", seed)) for n, seed in (("w", 1), ("g", 2), ("b", 3)))
    offsets = np.linspace(-1.5, 1.5, 10 * N_ACTIONS, dtype=np.float32).reshape(10, N_ACTIONS)
    from mhc_core.training.trajectory_teacher import file_sha256

    path = TrajectoryTeacher("Fall_Backward", base, offsets, {"failed_frames": 3}, file_sha256(base)).save(
        tmp_path / "fall.npz")
    cfg = DistillConfig(walk_teacher=walk, getup_teacher=getup, trajectory_teachers=(str(path),))
    falls = FALLS_ENV
    teachers = Teachers(cfg, falls)
    assert teachers.needs_clips and teachers.needs_frames
    episodes, clips = FALL_EPISODES, FALL_ROW_CLIPS
    frames = np.array([0, 9, 4, 4, 4, 10])
    down = np.array([False, True, False, False, True, False])
    route = teachers.route(down, episodes, clips, frames)
    assert route.tolist() == [2, 2, 2, 0, 1, 0]  # past its last frame (10): the others' again
    pool = np.array([False, True, False, False, False, False])  # row 1 began from the fallen pool
    assert teachers.route(down, episodes, clips, frames, pool).tolist() == [2, 1, 2, 0, 1, 0]
    obs = torch.randn(6, SMOKE.env.obs_size)
    labels = teachers.label(obs, route, frames=frames)
    with torch.no_grad():
        own = load_policy(base)[0].act_mean(obs)
    for row, frame in ((0, 0), (1, 9), (2, 4)):
        expect = (own[row] + torch.from_numpy(offsets[frame])).clamp(-1, 1)
        assert torch.allclose(labels[row], expect, atol=1e-6), row
    with pytest.raises(ValueError, match="clip frame"):
        teachers.route(down, episodes, clips)
    with pytest.raises(ValueError, match=r"trajectory_teachers\[.*fall.npz'\]: no clip Fall_Backward in the env's library \(1 clips"):
        Teachers(cfg, SMOKE.env).check_clips(*_drawn(SMOKE.env.clips))  # Idle_Ready alone
    twice = DistillConfig(walk_teacher=walk, trajectory_teachers=(str(path), str(path)))
    with pytest.raises(ValueError, match="two files for one clip"):
        Teachers(twice, falls)
    _teacher(tmp_path / "b.pt", 5)  # another controller at the same path
    with pytest.raises(CheckpointError, match="changed since the search"):
        Teachers(cfg, falls)
    loaded = TrajectoryTeacher.load(path)
    assert loaded.clip == "Fall_Backward" and loaded.meta == {"failed_frames": 3}
    np.testing.assert_array_equal(loaded.offsets, offsets)
    path.write_bytes(b"not an npz")
    with pytest.raises(CheckpointError, match="fall.npz"):
        TrajectoryTeacher.load(path)
    with pytest.raises(CheckpointError, match="no trajectory teacher"):
        TrajectoryTeacher.load(tmp_path / "missing.npz")
    with pytest.raises(ValueError, match="NaN"):
        TrajectoryTeacher("Fall_Backward", base, np.full((2, N_ACTIONS), np.nan))


def test_a_frame_teacher_labels_its_clips_full_episodes_from_its_first_frame_down_or_not(tmp_path):
    """distill.frame_teachers: rows of "full" episodes on its clip from its first frame on, down or
    not, except fallen-pool starts; a trajectory teacher keeps the frames it covers."""
    from mhc_core.training.trajectory_teacher import TrajectoryTeacher, file_sha256

    walk, getup, rise, base = (str(_teacher(tmp_path / f"{n}.pt", seed)) for n, seed in
                               (("w", 1), ("g", 2), ("r", 3), ("b", 4)))
    falls = FALLS_ENV
    cfg = DistillConfig(walk_teacher=walk, getup_teacher=getup, frame_teachers={rise: {"Fall_Backward": 70}})
    teachers = Teachers(cfg, falls)
    assert teachers.needs_clips and teachers.needs_frames
    episodes, clips = FALL_EPISODES, FALL_ROW_CLIPS
    frames = np.array([70, 120, 69, 90, 90, 100])
    down = np.array([False, True, False, False, True, True])
    pool = np.array([False, False, False, False, False, True])
    route = teachers.route(down, episodes, clips, frames, pool)
    assert route.tolist() == [2, 2, 0, 0, 1, 1]
    obs = torch.randn(6, SMOKE.env.obs_size)
    with torch.no_grad():
        expect = load_policy(rise)[0].act_mean(obs)
    labels = teachers.label(obs, route, frames=frames)
    assert torch.allclose(labels[:2], expect[:2], atol=1e-6)
    drop = TrajectoryTeacher("Fall_Backward", base, np.zeros((75, N_ACTIONS), np.float32), {},
                             file_sha256(base)).save(tmp_path / "drop.npz")
    both = dataclasses.replace(cfg, trajectory_teachers=(str(drop),))
    assert Teachers(both, falls).route(down, episodes, clips, frames, pool).tolist() == [3, 2, 3, 0, 1, 1]
    with pytest.raises(ValueError, match="clip frame"):
        teachers.route(down, episodes, clips)
    teachers.check_clips(*_drawn(falls.clips))
    with pytest.raises(ValueError, match=r"frame_teachers\[.*r.pt'\]: no clip Fall_Backward in the env's library"):
        Teachers(cfg, SMOKE.env).check_clips(*_drawn(SMOKE.env.clips))
    typo = DistillConfig(walk_teacher=walk, frame_teachers={rise: {"Fall_Backwards": 0}})
    with pytest.raises(ValueError, match="no clip Fall_Backwards .*did you mean Fall_Backward"):  # all 87 drawn (env.clips null)
        Teachers(typo, falls).check_clips(*_drawn(None))
    lengths = {c.name: c.n_frames for c in load_library(falls.clips).clips}
    end = lengths["RL_Avatar_Fall_Backward_Motion"]
    late = DistillConfig(walk_teacher=walk, frame_teachers={rise: {"Fall_Backward": end}})
    with pytest.raises(ValueError, match=f"Fall_Backward from frame {end} \\(of {end}\\): past the clip's end"):
        Teachers(late, falls).check_clips(*_drawn(falls.clips))
    just_in = dataclasses.replace(late, frame_teachers={rise: {"Fall_Backward": end - 1}})
    Teachers(just_in, falls).check_clips(*_drawn(falls.clips))
    long_late = DistillConfig(walk_teacher=walk, frame_teachers={rise: {"RL_Avatar_Fall_Backward_Motion": end}})
    with pytest.raises(ValueError, match="past the clip's end"):  # the data set's long name, the same clip
        Teachers(long_late, falls).check_clips(*_drawn(falls.clips))
    strays = DistillConfig(walk_teacher=walk, clip_teachers={rise: ("Taunt_Roar",)})
    with pytest.raises(ValueError, match=r"clip_teachers\[.*\]: no clip Taunt_Roar in the env's library"):
        Teachers(strays, falls).check_clips(*_drawn(falls.clips))
    lib = load_library(falls.clips)
    with pytest.raises(ValueError, match=r"frame_teachers\[.*\]: the env draws Fall_Backward at weight 0 \(env.clip_weight_scale"):
        teachers.check_clips(lib, scaled_weights(lib, {"RL_Avatar_Fall_Backward_Motion": 0}))
    teachers.check_clips(lib, scaled_weights(lib, {"Fall_Left": 0}))  # a clip no teacher of it labels
    other = str(_teacher(tmp_path / "o.pt", 5))
    two = DistillConfig(walk_teacher=walk, frame_teachers={rise: {"Fall_Backward": 70}, other: {"Fall_Backward": 0}})
    with pytest.raises(ValueError, match="two teachers for one clip"):
        Teachers(two, falls)
    with pytest.raises(ValueError, match="first frames >= 0"):
        DistillConfig(walk_teacher=walk, frame_teachers={rise: {"Fall_Backward": -1}})
    with pytest.raises(ValueError, match="frame_teachers needs distill.walk_teacher"):
        DistillConfig(frame_teachers={rise: {"Fall_Backward": 70}})


def _record_routes(trainer, keep) -> list:
    """(keep(clips, frames), routes) of every Teachers.route call the trainer makes from now on."""
    seen, route = [], trainer.teachers.route

    def spy(down, labels, clips=None, frames=None, pool_start=None, viewable=None):
        seen.append((keep(clips, frames), route(down, labels, clips, frames, pool_start, viewable)))
        return seen[-1][1]

    trainer.teachers.route = spy
    return seen


def test_a_distilling_run_gives_a_trajectory_teacher_its_clips_frames_through_the_env(tmp_path):
    from mhc_core.motion.library import load_library
    from mhc_core.training.trajectory_teacher import TrajectoryTeacher, file_sha256

    cfg = _distill_cfg(tmp_path, iterations=1)
    name = cfg.env.clips[0]
    frames_in_clip = load_library().clips[load_library().index(name)].n_frames
    base = str(_teacher(tmp_path / "base.pt", seed=4))
    path = TrajectoryTeacher(name, base, np.zeros((frames_in_clip, N_ACTIONS), np.float32), {},
                             file_sha256(base)).save(tmp_path / "t.npz")
    cfg = dataclasses.replace(cfg, distill=dataclasses.replace(cfg.distill, trajectory_teachers=(str(path),)))
    trainer = DistillTrainer(cfg, tmp_path / "run")
    seen = _record_routes(trainer, lambda clips, frames: frames)
    trainer.collect()
    assert len(seen) == cfg.ppo.steps_per_env
    assert all(((0 <= f) & (f < frames_in_clip)).all() for f, _ in seen)
    assert len({int(f[0]) for f, _ in seen}) > 1  # the clock runs
    # the smoke run's episodes are all whole directives of its one clip: the trajectory teacher's
    assert all((routes == trainer.teachers.first_trajectory_route).all() for _, routes in seen)
    trainer.env.close()


def test_a_distilling_run_routes_by_clip_through_the_env(tmp_path):
    cfg = _distill_cfg(tmp_path, iterations=1)
    clip = str(_teacher(tmp_path / "clip.pt", seed=4))
    cfg = dataclasses.replace(cfg, distill=dataclasses.replace(cfg.distill, clip_teachers={clip: tuple(cfg.env.clips)},
                                                               clip_weights={cfg.env.clips[0]: 3.0}))
    trainer = DistillTrainer(cfg, tmp_path / "run")
    seen = _record_routes(trainer, lambda clips, frames: clips)
    trainer.collect()
    assert len(seen) == cfg.ppo.steps_per_env and all(len(clips) == cfg.env.n_envs for clips, _ in seen)
    assert all(short_name(c) in cfg.env.clips for clips, _ in seen for c in clips)
    # the smoke run's episodes are all whole directives of its one clip, none fallen: the clip teacher's
    assert all((routes == 2).all() for _, routes in seen)
    assert trainer.buffer.size == cfg.ppo.steps_per_env * cfg.env.n_envs
    assert (trainer.buffer.weight[:trainer.buffer.size] == 3.0).all()  # the clip teacher's rows, weighted
    trainer.env.close()
    stray = dataclasses.replace(cfg, distill=dataclasses.replace(cfg.distill, clip_teachers={clip: ("Taunt_Roar",)},
                                                                 clip_weights=None))
    with pytest.raises(ValueError, match="no clip Taunt_Roar in the env's library"):
        DistillTrainer(stray, tmp_path / "stray")
    unsampled = dataclasses.replace(cfg, env=dataclasses.replace(FALLS_ENV, n_envs=8, clip_weight_scale={"Fall_Left": 0}),
                                    distill=dataclasses.replace(cfg.distill, clip_teachers={clip: ("Fall_Left",)},
                                                                clip_weights=None))
    with pytest.raises(ValueError, match="draws Fall_Left at weight 0"):
        DistillTrainer(unsampled, tmp_path / "unsampled")


# Two envs alike but for their episodes' masks (the root preset, the full one): the same seed draws
# the same episodes and starts, so at a reset the full one shows what the other's full view should.
VIEW_ENV = dataclasses.replace(SMOKE.env, n_envs=6, nthread=1, clips=("Atk_SlashRight", "Idle_Ready"),
                               actions=dataclasses.replace(SMOKE.env.actions, velocity_target=True),
                               episode=dataclasses.replace(SMOKE.env.episode, mask_presets=("root",)))
VIEW_FULL = dataclasses.replace(VIEW_ENV, episode=dataclasses.replace(VIEW_ENV.episode, mask_presets=("full",)))


def test_full_view_routes_a_masked_clip_episode_to_its_clip_teacher_seen_whole(tmp_path):
    """distill.full_view: a clip teacher labels its clips' rows under any mask, seeing them through
    the env's full view, and its labels are the student's actions for the PD targets it gives there
    (where the student's mapping reaches them)."""
    from mhc_core.sim.env import MHCEnv

    walk, clip = _teacher(tmp_path / "w.pt", 1, VIEW_ENV), _teacher(tmp_path / "c.pt", 2, VIEW_ENV)
    cfg = DistillConfig(walk_teacher=str(walk), clip_teachers={str(clip): ("Atk_SlashRight", "Idle_Ready")},
                        full_view=True)
    teachers = Teachers(cfg, VIEW_ENV)
    env, twin = MHCEnv(VIEW_ENV, full_view=True), MHCEnv(VIEW_FULL)
    try:
        obs, whole = torch.from_numpy(env.reset()), torch.from_numpy(twin.reset())
        clips = env.clip_segments(np.arange(env.n))[0]
        down = np.array([False, False, False, False, False, True])
        assert env.labels == ["root"] * 6 and env.has_full.all()
        assert teachers.route(down, env.labels, clips).tolist() == [0] * 6  # not "full": the walking teacher's
        route = teachers.route(down, env.labels, clips, viewable=env.has_full)
        assert route.tolist() == [2, 2, 2, 2, 2, 0]  # down: still the walking teacher's
        seen, masks, rows = full_teacher_view(obs, None, route, teachers, env)
        assert rows.tolist() == [True] * 5 + [False]
        assert torch.equal(seen[:5], whole[:5]) and torch.equal(seen[5], obs[5])
        np.testing.assert_array_equal(masks[:5], twin.mask[:5])
        np.testing.assert_array_equal(masks[5], env.mask[5])
        labels = teachers.label(seen, route, env, masks, full_rows=rows).numpy()
        with torch.no_grad():
            a = load_policy(clip)[0].act_mean(whole[:5]).clamp(-1, 1).numpy()
        ref, vel = twin.action_inputs(velocity=True)
        want = twin.action_map.targets(a, ref[:5], twin.mask[:5], vel[:5])
        own_ref, own_vel = env.action_inputs(velocity=True)
        got = env.action_map.targets(labels[:5], own_ref[:5], env.mask[:5], own_vel[:5])
        inside = np.abs(labels[:5]) < 1 - 1e-6
        assert inside.mean() > 0.5
        np.testing.assert_allclose(got[inside], want[inside], atol=1e-4)
        # read as if the teacher had seen the student's own directive rows, the targets are others
        blind = teachers.label(seen, route, env, masks).numpy()
        assert np.abs(blind[:5] - labels[:5]).max() > 1e-2
    finally:
        env.close(), twin.close()
    with pytest.raises(ValueError, match="full_view needs distill.clip_teachers"):
        DistillConfig(walk_teacher="w.pt", full_view=True)


def test_a_distilling_run_with_full_view_labels_masked_clip_episodes_by_the_clip_teacher(tmp_path):
    cfg = _distill_cfg(tmp_path, iterations=1)
    env_cfg = dataclasses.replace(VIEW_ENV, n_envs=8)
    walk, clip = _teacher(tmp_path / "w.pt", 1, env_cfg), str(_teacher(tmp_path / "clip.pt", 4, env_cfg))
    cfg = dataclasses.replace(cfg, env=env_cfg, distill=dataclasses.replace(
        cfg.distill, walk_teacher=str(walk), clip_teachers={clip: env_cfg.clips}, full_view=True))
    trainer = DistillTrainer(cfg, tmp_path / "run")
    assert trainer.env.full_view
    seen = _record_routes(trainer, lambda clips, frames: clips)
    row = trainer.collect()
    routes = np.concatenate([r for _, r in seen])
    assert (routes == 2).mean() > 0.9  # root-masked clip episodes, labelled by the clip teacher
    assert row["full_view_frac"] == pytest.approx((routes == 2).mean())
    trainer.env.close()
    blind = dataclasses.replace(cfg, distill=dataclasses.replace(cfg.distill, full_view=False))
    trainer = DistillTrainer(blind, tmp_path / "blind")
    seen = _record_routes(trainer, lambda clips, frames: clips)
    assert trainer.collect()["full_view_frac"] == 0
    assert all((r == 0).all() for _, r in seen)  # without it, none of them "full": the walking teacher's
    trainer.env.close()


def test_a_teacher_from_another_world_is_a_clear_error(tmp_path):
    other = dataclasses.replace(SMOKE.env, physics=dataclasses.replace(SMOKE.env.physics, substeps=2))
    path = _teacher(tmp_path / "other.pt", 1, env_cfg=other)
    with pytest.raises(CheckpointError, match=r"other.pt: distill.getup_teacher was trained with other env.physics"):
        Teachers(DistillConfig(walk_teacher=str(_teacher(tmp_path / "w.pt", 1)), getup_teacher=str(path)), SMOKE.env)
    with pytest.raises(ValueError, match="getup_teacher needs distill.walk_teacher"):
        DistillConfig(getup_teacher=str(path))


def test_a_teacher_of_another_action_mapping_labels_the_students_action_for_its_pd_targets(tmp_path):
    """A clip teacher with actions.velocity_target labels for a student without it: the label is the
    student's action whose PD targets are the teacher's (clipped to [-1, 1] where none reach them)."""
    from mhc_core.sim.actions import ActionMap
    from mhc_core.sim.env import MHCEnv

    lead_env = dataclasses.replace(SMOKE.env, actions=dataclasses.replace(SMOKE.env.actions, velocity_target=True))
    path = _teacher(tmp_path / "lead.pt", 1, env_cfg=lead_env)
    teachers = Teachers(DistillConfig(walk_teacher=str(path)), SMOKE.env)
    env = MHCEnv(dataclasses.replace(SMOKE.env, n_envs=4, nthread=1))
    try:
        obs = env.reset()
        for _ in range(10):  # into the clip, where its joints move
            obs = env.step(np.zeros((env.n, env.model.nu), np.float32)).obs
        obs = torch.from_numpy(obs)
        route = teachers.route(np.zeros(env.n, bool), env.labels)
        labels = teachers.label(obs, route, env).numpy()
        raw = np.clip(load_policy(path)[0].act_mean(obs).detach().numpy(), -1, 1)
        ref_next, dof_vel = env.action_inputs(velocity=True)
        want = ActionMap(env.model, lead_env.actions).targets(raw, ref_next, env.mask, dof_vel)
        got = env.action_map.targets(labels, ref_next, env.mask)
        inside = np.abs(labels) < 1.0
        assert inside.mean() > 0.9
        assert np.allclose(got[inside], want[inside], atol=1e-5)
        assert np.abs(labels - raw).max() > 1e-3  # the lead is not nothing here
        with pytest.raises(ValueError, match="needs the env"):
            teachers.label(obs, route)
    finally:
        env.close()


def test_translate_reads_the_teachers_down_from_what_the_teacher_saw():
    """Under absolute_when_down, a teacher that saw the full view reads `down` from it
    (teacher_inputs) and the student from its own rows: a humanoid the teacher's view finds up (its
    residual mapping around the directive) but the student's finds down (absolute) is labelled the
    student's absolute action for the teacher's residual PD targets, not the teacher's action as if
    it had read the absolute mapping too."""
    from mhc_core.sim.env import MHCEnv
    from mhc_core.training.distill import translate

    cfg = dataclasses.replace(SMOKE.env, n_envs=3, nthread=1, clips=("Idle_Ready",),
                              actions=dataclasses.replace(SMOKE.env.actions, absolute_when_down=True))
    env = MHCEnv(cfg)
    try:
        env.reset()
        ref, vel = env.action_inputs(velocity=True)
        mapping = env.action_map
        actions = np.random.default_rng(0).uniform(-0.5, 0.5, (env.n, env.model.nu)).astype(np.float32)
        student_down, teacher_down = np.ones(env.n, bool), np.zeros(env.n, bool)
        labels = translate(actions, mapping, mapping, ref, vel, env.mask, env.mask, student_down, clip=False,
                           teacher_inputs=(ref, vel, teacher_down))
        want = mapping.targets(actions, ref, env.mask, vel, teacher_down)
        np.testing.assert_allclose(mapping.targets(labels, ref, env.mask, vel, student_down), want, atol=1e-4)
        # read with the student's down on the teacher's side too, the label is the action itself
        same = translate(actions, mapping, mapping, ref, vel, env.mask, env.mask, student_down, clip=False)
        np.testing.assert_allclose(same, actions, atol=1e-5)
        assert np.abs(labels - actions).max() > 0.1
        assert mapping.residual_dofs(ref, env.mask, teacher_down).any()
    finally:
        env.close()


def test_a_distilling_config_with_the_style_reward_is_refused_at_load(tmp_path):
    path = tmp_path / "both.yaml"
    path.write_text("style: {enabled: true}\ndistill: {walk_teacher: teacher.pt}\n")
    with pytest.raises(config_io.ConfigError, match=r"both.yaml: .*style.enabled and distill.walk_teacher exclude"):
        config_io.load(TrainConfig, path)
    path.write_text("style: {enabled: true}\n")
    assert config_io.load(TrainConfig, path).style.enabled


def test_distilling_brings_the_student_to_its_teacher(tmp_path):
    cfg = _distill_cfg(tmp_path, 12)
    trainer = trainer_for(cfg, tmp_path / "run")
    assert isinstance(trainer, DistillTrainer)
    critic = {k: v.clone() for k, v in trainer.model.critic.state_dict().items()}
    trainer.train(progress=False)
    with open(tmp_path / "run" / "progress.csv") as f:
        loss = [float(r["distill_loss"]) for r in csv.DictReader(f)]
    assert loss[-1] < 0.2 * loss[0], loss
    teacher = load_policy(cfg.distill.walk_teacher)[0]
    obs = torch.from_numpy(trainer.obs)
    with torch.no_grad():
        gap = (trainer.model.act_mean(obs) - teacher.act_mean(obs)).pow(2).sum(-1).mean()
        start = teacher.act_mean(obs).pow(2).sum(-1).mean()  # a fresh student's actions are ~0
    assert gap < 0.2 * start, (gap, start)
    assert all(torch.equal(v, trainer.model.critic.state_dict()[k]) for k, v in critic.items())


def test_distilling_resumes_bit_for_bit(tmp_path):
    DistillTrainer(_distill_cfg(tmp_path, 6), tmp_path / "straight").train(progress=False)
    DistillTrainer(_distill_cfg(tmp_path, 2), tmp_path / "split").train(progress=False)
    DistillTrainer(_distill_cfg(tmp_path, 6), tmp_path / "split", resume=True).train(progress=False)
    a = torch.load(tmp_path / "straight" / "resume.pt", weights_only=False)
    b = torch.load(tmp_path / "split" / "resume.pt", weights_only=False)
    assert a["iteration"] == b["iteration"] == 6
    for k in a["model"]:
        assert torch.equal(a["model"][k], b["model"][k]), k
    assert torch.equal(a["labels"]["obs"], b["labels"]["obs"])
