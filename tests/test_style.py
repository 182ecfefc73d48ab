import io
import types

import numpy as np
import pytest
import torch

from mhc_core import rotations as R
from mhc_core.motion.kinematics import dof_to_local_rot
from mhc_core.sim.physics import BodyState
from mhc_core.skeleton import JOINT_BODY_IDS
from mhc_core.training import style as S

SMALL = S.StyleConfig(enabled=True, hidden=(32, 16), batch=64, replay_size=500)


def clip_state(f, frames) -> BodyState:
    """A BodyState made straight from clip frames (the identity test shows it equals the sim's)."""
    n = len(frames)
    return BodyState(f.qpos[frames], f.qvel[frames], f.body_pos[frames], f.body_rot[frames],
                     np.zeros((n, 17, 3)), np.zeros((n, 17, 3)), np.zeros((n, 31)))


@pytest.fixture(scope="module", autouse=True)
def one_torch_thread():
    """Small matmuls: one thread is faster, and the timing stays sane on a machine that trains."""
    n = torch.get_num_threads()
    torch.set_num_threads(1)
    yield
    torch.set_num_threads(n)


@pytest.fixture(scope="module")
def sampler(lib):
    return S.ReferenceSampler(lib, 10, np.random.default_rng(0))


def test_sim_features_equal_reference_features_for_the_same_pose(lib, model):
    from mhc_core.sim.character import PhysicsConfig
    from mhc_core.sim.physics import BatchedPhysics

    rng = np.random.default_rng(1)
    physics = BatchedPhysics(model, 32, PhysicsConfig(), nthread=1)
    for c in (lib.index("WalkForward01"), lib.index("Atk_SlashRight"), lib.index("Idle_Ready")):
        f = lib.features[c]
        frames = rng.choice(f.n_frames, 32)
        physics.set_state(np.arange(32), f.qpos[frames], f.qvel[frames])
        s = physics.read()
        sim, ref = S.sim_frame_features(s), S.reference_frame_features(f)[frames]
        assert sim.shape == ref.shape == (32, S.FEATURE_SIZE)
        assert np.abs(sim - ref).max() < 1e-5
        # the joint-rotation block is MuJoCo's own body-relative rotation, not just the same formula twice
        parents = lib.parents[JOINT_BODY_IDS]
        local = R.quat_mul(R.quat_conj(s.body_rot[:, parents]), s.body_rot[:, JOINT_BODY_IDS])
        from_dof = dof_to_local_rot(s.qpos[:, 7:], s.body_rot[:, 0])[:, JOINT_BODY_IDS]
        assert np.abs(R.quat_to_6d(local) - R.quat_to_6d(from_dof)).max() < 1e-6
        # the velocities are in the heading frame: a moving clip has non-zero ones
        if c == lib.index("WalkForward01"):
            assert np.abs(sim[:, S.FEATURE_SLICES["root_linvel"]]).max() > 0.5
    physics.close()


def test_features_do_not_depend_on_heading_or_position(lib):
    m = lib.motion("WalkForward01")
    a = S.reference_frame_features(lib.features_of(m))
    b = S.reference_frame_features(lib.features_of(m.transformed(yaw=2.0, translation=(3.0, -1.0, 0.0))))
    assert np.abs(a - b).max() < 1e-5


def test_part_features_and_shapes(sampler):
    assert S.FEATURE_SIZE == 1 + 6 + 3 + 3 + 13 * 6 + 31 + 7 * 3
    pf = S.PART_FEATURES
    assert np.array_equal(pf["full"], np.arange(S.FEATURE_SIZE))
    assert np.array_equal(pf["root"], np.arange(13))
    assert set(pf["root"]) <= set(pf["lower"])  # the pelvis carries the root channel
    assert not set(pf["upper_right"]) & set(pf["upper_left"])
    assert not set(pf["upper_right"]) & set(pf["root"])
    assert [len(pf[p]) for p in ("upper_right", "upper_left", "root", "lower")] == [31, 22, 13, 69]
    with pytest.raises(KeyError, match="unknown style part"):
        S.part_feature_ids("tail")
    w = sampler.sample(7)
    assert w.shape == (7, 10, S.FEATURE_SIZE) and w.dtype == np.float32
    d = S.StyleDiscriminators(pf, SMALL)
    assert {p: net.body[0].in_features for p, net in d.nets.items()} == {p: 10 * len(i) for p, i in pf.items()}
    r = d.reward(w)
    assert r.shape == (7,) and r.dtype == np.float32 and np.all(r > 0)


def test_reference_windows_are_consecutive_frames_of_one_weighted_clip(lib):
    ids = [lib.index("WalkForward01"), lib.index("Idle_Ready"), lib.index("Atk_SlashRight")]
    feats = [lib.features[i] for i in ids]
    short = feats[1].slice(slice(0, 6))  # shorter than a window: never drawn
    fake = types.SimpleNamespace(features=[feats[0], short, feats[2]], weights=np.array([0.0, 0.5, 0.5]))
    s = S.ReferenceSampler(fake, 10, np.random.default_rng(0))
    starts = s.sample_starts(20_000)
    n0, n1 = feats[0].n_frames, 6
    assert starts.min() >= n0 + n1 and starts.max() <= n0 + n1 + feats[2].n_frames - 10  # clip 2 only, in range
    assert len(np.unique(starts)) == feats[2].n_frames - 9  # every start of it is reachable
    w = s.sample(5)
    clip2 = S.reference_frame_features(feats[2])
    for win in w:
        k = np.flatnonzero((clip2 == win[0]).all(1))[0]
        assert np.array_equal(clip2[k:k + 10], win)


def test_frame_history_rolls_and_resets():
    h = S.FrameHistory(3, 4, 2)
    h.reset(np.arange(3), np.array([[0, 0], [10, 10], [20, 20]]))
    for t in (1, 2):
        h.push(np.array([[t, t], [10 + t, 10 + t], [20 + t, 20 + t]]))
    w = h.windows()
    assert w[1, :, 0].tolist() == [10, 10, 11, 12]  # oldest first, padded with the first frame
    h.reset(np.array([2]), np.array([[99, 99]]))
    w2 = h.windows()
    assert w2[2, :, 0].tolist() == [99] * 4 and w2[0, :, 0].tolist() == [0, 0, 1, 2]
    assert w[2, :, 0].tolist() == [20, 20, 21, 22]  # windows() is a copy


def test_replay_is_a_ring_buffer():
    rep = S.PolicyReplay(5, (2,))
    rng = np.random.default_rng(0)
    rep.add(np.arange(3)[:, None].repeat(2, 1))
    assert len(rep) == 3 and rep.head == 3
    assert set(rep.sample(200, rng)[:, 0]) == {0, 1, 2}  # only filled slots are drawn
    rep.add(np.arange(3, 7)[:, None].repeat(2, 1))
    assert len(rep) == 5 and rep.head == 2
    assert rep.data[:, 0].tolist() == [5, 6, 2, 3, 4]  # 0 and 1, the oldest, were overwritten
    copy = S.PolicyReplay(5, (2,))
    copy.load_state_dict(rep.state_dict())
    assert np.array_equal(copy.data, rep.data) and (copy.head, len(copy)) == (rep.head, len(rep))
    rep.add(np.arange(10, 22)[:, None].repeat(2, 1))  # more than it holds: the newest 5 remain
    assert sorted(rep.data[:, 0].tolist()) == [17, 18, 19, 20, 21] and len(rep) == 5


def test_discriminators_learn_to_tell_reference_from_perturbed(sampler):
    cfg = S.StyleConfig(enabled=True, batch=128, lr=3e-4, replay_size=5000)  # else the defaults
    mean, std = S.reference_stats(sampler.frames)
    d = S.StyleDiscriminators(S.PART_FEATURES, cfg, mean, std, seed=0)
    rng = np.random.default_rng(0)

    def fake(n):  # half random noise at the data's scale, half reference windows with noise added
        noise = mean + std * rng.standard_normal((n // 2, 10, S.FEATURE_SIZE))
        jitter = sampler.sample(n - n // 2) + std * rng.standard_normal((n - n // 2, 10, S.FEATURE_SIZE))
        return np.concatenate([noise, jitter]).astype(np.float32)

    test_ref, test_fake = sampler.sample(512), fake(512)  # held out
    r0_ref, r0_fake = d.reward(test_ref), d.reward(test_fake)
    assert abs(r0_ref.mean() - r0_fake.mean()) < 0.2  # untrained: no preference
    for _ in range(50):  # 2 minibatches each once the replay has data: 99 updates
        stats = d.update(fake(128), sampler)
    r_ref, r_fake = d.reward(test_ref), d.reward(test_fake)
    assert r_ref.mean() > r_fake[:256].mean() + 0.4 and r_ref.mean() > r_fake[256:].mean() + 0.3
    assert (r_ref > np.median(r_fake)).mean() > 0.95
    assert stats["disc_acc_policy"] > 0.9 and stats["disc_acc_reference"] > 0.9
    assert r_fake.min() >= 0 and r_ref.max() <= -np.log(1e-4) + 1e-5  # ASE's clip of 1 - D at 1e-4


def test_gradient_penalty_is_on_reference_inputs_and_positive(sampler):
    d = S.StyleDiscriminators(S.PART_FEATURES, SMALL, *S.reference_stats(sampler.frames))
    ref, pol_a, pol_b = sampler.sample(64), sampler.sample(64) * 1.3, sampler.sample(64) * 0.7
    gp = d.loss_terms(pol_a, ref)["grad_penalty"]
    assert gp.item() > 0
    assert d.loss_terms(pol_b, ref)["grad_penalty"].item() == pytest.approx(gp.item(), rel=1e-6)  # policy-blind
    assert d.loss_terms(pol_a, pol_b)["grad_penalty"].item() != pytest.approx(gp.item(), rel=1e-3)
    # and it is a differentiable training term: its gradient reaches the weights
    gp.backward()
    assert all(net.body[0].weight.grad.abs().sum() > 0 for net in d.nets.values())


def _run(style, lib, steps, t0):
    f = lib.features[lib.index("WalkForward01")]
    rewards = []
    for t in range(t0, t0 + steps):
        frames = (np.arange(6) * 17 + t) % f.n_frames
        done = np.zeros(6, bool)
        done[t % 6] = t % 4 == 0
        rewards.append(style.step(clip_state(f, frames), done, clip_state(f, (frames + 50) % f.n_frames)))
    return np.stack(rewards), style.update()


def test_state_round_trip_gives_identical_updates(lib):
    a = S.StyleReward(SMALL, lib, 6, seed=0)
    a.reset(clip_state(lib.features[0], np.arange(6)))
    for i in range(3):
        _run(a, lib, 20, 20 * i)
    _run(a, lib, 5, 60)
    a._pending.append(a.history.windows())  # mid-iteration state too
    buf = io.BytesIO()
    torch.save(a.state_dict(), buf)
    b = S.StyleReward(SMALL, lib, 6, seed=123)
    buf.seek(0)
    b.load_state_dict(torch.load(buf, weights_only=False))
    for i in range(2):
        ra, sa = _run(a, lib, 20, 65 + 20 * i)
        rb, sb = _run(b, lib, 20, 65 + 20 * i)
        assert np.array_equal(ra, rb) and sa == sb and sa["disc_loss"] > 0
    for (k, va), vb in zip(a.disc.state_dict().items(), b.disc.state_dict().values()):
        assert torch.equal(va, vb), k
    assert np.array_equal(a.disc.replay.data, b.disc.replay.data)


def test_step_uses_pre_reset_frames_or_holds_the_reward(lib):
    f = lib.features[lib.index("WalkForward01")]
    st = S.StyleReward(SMALL, lib, 4, seed=0)
    st.reset(clip_state(f, np.arange(4)))
    r1 = st.step(clip_state(f, np.arange(4) + 1), np.zeros(4, bool))
    done = np.array([False, True, False, False])
    r2 = st.step(clip_state(f, np.arange(4) + 100), done)  # no pre-reset state: env 1 holds its reward
    assert r2[1] == r1[1] and r2[0] != r1[0]
    assert np.array_equal(st.history.buf[1], np.repeat(S.sim_frame_features(clip_state(f, [101])), 10, 0))
    assert [len(p) for p in st._pending] == [4, 3]
    st.step(clip_state(f, np.arange(4) + 200), done, pre_reset_state=clip_state(f, np.arange(4) + 2))
    assert len(st._pending[-1]) == 4
    assert np.array_equal(st.history.buf[0, -1], S.sim_frame_features(clip_state(f, [2]))[0])
    assert np.array_equal(st.history.buf[1, 0], S.sim_frame_features(clip_state(f, [201]))[0])
    stats = st.update()
    assert st._pending == [] and len(st.disc.replay) == 11 and stats["disc_grad_penalty"] > 0


def test_disabled_config_is_a_no_op(lib):
    torch_rng, np_rng = torch.get_rng_state(), np.random.get_state()[1].copy()
    st = S.StyleReward(S.StyleConfig(), lib, 5)
    st.reset(clip_state(lib.features[0], np.arange(5)))
    r = st.step(clip_state(lib.features[0], np.arange(5)), np.ones(5, bool))
    assert r.shape == (5,) and r.dtype == np.float32 and not r.any()
    assert st.update() == {} and st.state_dict() == {"enabled": False}
    assert not hasattr(st, "disc") and not hasattr(st, "sampler")
    st.load_state_dict({"enabled": False})
    assert torch.equal(torch_rng, torch.get_rng_state()) and np.array_equal(np_rng, np.random.get_state()[1])
    # enabling it does not move the caller's torch RNG either (the policy's initialisation stays the same)
    on = S.StyleReward(SMALL, lib, 5)
    assert torch.equal(torch_rng, torch.get_rng_state())
    with pytest.raises(ValueError, match="enabled"):
        st.load_state_dict(on.state_dict())
