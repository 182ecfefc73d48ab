import dataclasses

import numpy as np
import pytest

from mhc_core.directives.directive import Directive, from_features
from mhc_core.directives.layout import LAYOUT
from mhc_core.directives.masks import preset
from mhc_core.sim.env import EnvConfig, MHCEnv
from mhc_core.sim.rewards import CASCADE, tracking_reward

SMALL = EnvConfig(n_envs=4, bank_size=4, fallen_init_prob=0.0, nthread=1)
# The one standing frame (of ~700 frames with the pelvis above 0.8 m) whose pose, held rigidly by
# ASE's PD gains, stays balanced for 5 s; every other falls, so the policy must balance.
BALANCED = ("Counter_Atk01", 45)


@pytest.fixture(scope="module")
def env(lib):
    e = MHCEnv(SMALL, library=lib)
    yield e
    e.close()


def hold_directive(lib, clip, frame, steps):
    f = lib.features[lib.index(clip)].slice(slice(frame, frame + 1))
    d = from_features(f, label=f"{clip}@{frame}")
    return Directive(np.repeat(d.values, steps, 0), d.mask, 30, d.label, np.repeat(d.qpos, steps, 0),
                     np.zeros((steps, 37)))


def test_reset_and_step_shapes(env):
    obs = env.reset()
    assert obs.shape == (4, SMALL.obs_size) and obs.dtype == np.float32 and np.isfinite(obs).all()
    out = env.step(np.zeros((4, 31)))
    assert out.obs.shape == obs.shape and out.reward.shape == (4,)
    assert out.terminated.dtype == bool and out.truncated.shape == (4,)


def test_pd_held_standing_pose_stays_up_for_5s(lib):
    env = MHCEnv(dataclasses.replace(SMALL, n_envs=1, auto_reset=False), library=lib)
    d = hold_directive(lib, *BALANCED, 151)
    env.set_directive(0, d)
    env.place([0], d.qpos[:1], d.qvel[:1])
    for _ in range(150):
        out = env.step(np.zeros((1, 31)))
        assert not out.terminated[0]
    assert env.state.body_pos[0, 0, 2] > 0.75
    env.close()


def test_a_pose_folded_over_with_the_head_below_the_pelvis_is_down(lib):
    """The pose the shipped checkpoint's get-ups ended in: pelvis at standing height, propped on the
    sword and shield (which may touch the ground), the head 0.2 m below the pelvis."""
    from mhc_core.sim.poses import FALL_HEIGHT, PELVIS_FALLEN, fallen_poses
    from mhc_core.skeleton import BODY_INDEX

    standing = lib.features[lib.index("Idle_Ready")].body_pos[0].copy()
    assert not fallen_poses(standing)
    folded = standing.copy()
    folded[BODY_INDEX["head"], 2] = standing[0, 2] - 0.2
    # no height rule applies: only the head's place relative to the pelvis says it is down
    assert all(folded[BODY_INDEX[b], 2] >= h for b, h in FALL_HEIGHT.items()) and folded[0, 2] > PELVIS_FALLEN
    assert fallen_poses(folded)
    assert fallen_poses(np.stack([standing, folded])).tolist() == [False, True]


def test_no_clip_that_does_not_fall_has_its_head_below_the_fall_rule(lib):
    from mhc_core.sim.poses import HEAD_OVER_PELVIS
    from mhc_core.skeleton import BODY_INDEX

    for name, f in zip(lib.names, lib.features):
        if "Fall_" in name:
            continue
        over = f.body_pos[:, BODY_INDEX["head"], 2] - f.body_pos[:, 0, 2]
        assert over.min() >= HEAD_OVER_PELVIS + 0.1, (name, float(over.min()))


def test_termination_fires_on_a_fall(lib):
    env = MHCEnv(dataclasses.replace(SMALL, n_envs=1, auto_reset=False, fallen_init_prob=0.1, terminate_on_drift=False),
                 library=lib)
    d = hold_directive(lib, "Idle_Ready", 0, 301)
    env.set_directive(0, d)
    # The pool's flattest pose: the pool is simulated on each machine, and some of its poses roll
    # about under the PD targets (a random one fired 7 steps late on an AVX2 EPYC)
    pool = env.fallen_pool
    i = int(np.argmin(pool.qpos[:, 2]))
    env.place([0], pool.qpos[i][None], pool.qvel[i][None])
    fired = [env.step(np.zeros((1, 31))).terminated[0] for _ in range(30)]
    assert any(fired) and fired.index(True) == env.cfg.max_fallen_steps
    env.close()


def test_reward_is_maximal_at_the_directive_and_drops_with_divergence(env, lib):
    env.reset()
    f = lib.features[lib.index("WalkForward01")]
    d = from_features(f)
    for i in range(4):
        env.set_directive(i, d)
    q = np.repeat(d.qpos[:1], 4, 0).copy()
    q[1, 7:] += 0.2
    q[2, 7:] += 0.5
    q[3, 0] += 0.5
    env.place(np.arange(4), q, np.repeat(d.qvel[:1], 4, 0))
    r, _ = tracking_reward(env.state, env.reference(0), env.mask)
    assert r[0] == pytest.approx(1.0, abs=1e-6)
    assert r[0] > r[1] > r[2] and r[3] < r[0]


@pytest.mark.parametrize("channel", ["root", "theta", "local", "global"])
def test_each_channel_mask_removes_exactly_its_terms(env, lib, channel):
    from mhc_core.directives.layout import CHANNELS

    env.reset()
    d = from_features(lib.features[lib.index("RunForward")])
    mask = ~LAYOUT.channel_mask(channel)
    for i in range(4):
        env.set_directive(i, d.with_mask(mask))
    q = np.repeat(d.qpos[:1], 4, 0).copy()
    q[:, 7:] += np.linspace(0, 0.3, 4)[:, None]
    env.place(np.arange(4), q, np.repeat(d.qvel[:1], 4, 0))
    _, terms = tracking_reward(env.state, env.reference(0), env.mask)
    dropped = {t for t, field, _, _ in CASCADE if field in CHANNELS[channel]}
    for term, values in terms.items():
        assert np.isnan(values).all() == (term in dropped), term


def test_masked_channel_cannot_leak(env, lib):
    """Garbage in a masked channel changes nothing: not the reward, not the observation."""
    env.reset()
    d = from_features(lib.features[lib.index("RunForward")])
    noisy = d.values.copy()
    noisy[:, LAYOUT.slices["global_pos"]] += 5.0
    mask = preset("proprio")
    a, b = d.with_mask(mask), Directive(noisy, d.mask, 30, "", d.qpos, d.qvel).with_mask(mask)
    env.set_directive(0, a)
    env.set_directive(1, b)
    env.place(np.arange(2), np.repeat(d.qpos[:1], 2, 0), np.repeat(d.qvel[:1], 2, 0))
    r, _ = tracking_reward(env.state, env.reference(0), env.mask)
    obs = env.observe()
    assert r[0] == r[1] and np.array_equal(obs[0], obs[1])


def test_the_facing_terms_scale_is_configuration(env, lib):
    """rewards.facing_k sets the facing term's k alone: exp(-k angle^2) at k = 0.5 is the fourth
    root of k = 2's, and every other term's k stays CASCADE's."""
    from mhc_core.sim.rewards import CASCADE, RewardConfig, term_scales

    k = term_scales(RewardConfig(facing_k=0.5))
    assert k.tolist() == [0.5 if term == "facing" else kk for term, _, kk, _ in CASCADE]
    env.reset()
    d = from_features(lib.features[lib.index("Idle_Ready")])
    env.set_directive(0, d)
    q = d.qpos[:1].copy()
    q[0, 3:7] = [np.cos(0.3), np.sin(0.3), 0.0, 0.0]  # a root orientation ~1 rad off the clip's
    env.place(np.array([0]), q, d.qvel[:1])
    _, default = tracking_reward(env.state, env.reference(0), env.mask)
    _, soft = tracking_reward(env.state, env.reference(0), env.mask, k)
    assert 0.0 < default["facing"][0] < soft["facing"][0] < 1.0
    assert soft["facing"][0] == pytest.approx(default["facing"][0] ** 0.25)


def test_ungated_reward_counts_every_given_term_past_a_failed_one(env, lib):
    """rewards.gated False: with the facing term failing its threshold (root turned ~1 rad), the
    cascade pays the height and facing terms alone, the ungated reward the mean of every given term."""
    env.reset()
    d = from_features(lib.features[lib.index("Idle_Ready")])
    env.set_directive(0, d)
    q = d.qpos[:1].copy()
    q[0, 3:7] = [np.cos(0.5), 0.0, 0.0, np.sin(0.5)]  # turned 1 rad about z: only the facing is off
    env.place(np.array([0]), q, d.qvel[:1])
    gated, terms = tracking_reward(env.state, env.reference(0), env.mask)
    ungated, same = tracking_reward(env.state, env.reference(0), env.mask, gated=False)
    values = np.array([terms[t][0] for t, *_ in CASCADE])
    assert values[1] < 0.85 and np.isfinite(values).all()
    assert gated[0] == pytest.approx(values[:2].sum() / len(values))
    assert ungated[0] == pytest.approx(values.mean()) and ungated[0] > gated[0]
    assert all(np.array_equal(terms[t], same[t], equal_nan=True) for t in terms)


def _lying_on_the_back(standing: np.ndarray) -> np.ndarray:
    """A standing pose's body positions turned 90 degrees about x, laid at 0.1 m."""
    p = standing - standing[0]
    p = p @ np.array([[1, 0, 0], [0, 0, -1], [0, 1, 0]]).T  # y -> z: the body's up axis now points along -y
    p[:, 2] += 0.1 - p[:, 2].min()
    return p


def test_upright_is_one_for_clip_frames_and_low_on_the_ground(lib):
    """The get-up term: ~1 for any standing clip frame, low folded over or lying, and 1 whatever
    the pose when the directive's pelvis lies down (a fall clip's frame)."""
    from mhc_core.sim.poses import fallen_poses
    from mhc_core.sim.rewards import directive_lies_down, upright
    from mhc_core.skeleton import BODY_INDEX

    none = directive_lies_down(np.zeros((1, LAYOUT.size)), np.zeros((1, LAYOUT.size), bool))
    standing = lib.features[lib.index("Idle_Ready")].body_pos[0].copy()
    folded = standing.copy()
    folded[BODY_INDEX["head"], 2] = standing[0, 2] - 0.2
    lying = _lying_on_the_back(standing)
    assert fallen_poses(folded) and fallen_poses(lying)
    u_stand, u_folded, u_lying = (float(upright(p[None], none)[0]) for p in (standing, folded, lying))
    assert u_stand == 1.0 and u_folded < 0.4 and u_lying < 0.4
    ref, mask = np.zeros((1, LAYOUT.size)), preset("root")[None]
    ref[0, LAYOUT.slices["root_z"]] = 0.2
    assert upright(lying[None], directive_lies_down(ref, mask))[0] == 1.0


@pytest.mark.parametrize("mask_name, pelvis_z, lies", [("root", 0.2, True), ("root", 0.9, False),
                                                        ("keypoints", 0.2, True), ("keypoints", 0.9, False),
                                                        ("proprio_fk", 0.2, True)])
def test_a_directive_lies_down_by_its_given_pelvis_height(mask_name, pelvis_z, lies):
    """Root height where given, else the pelvis's global position: masked values are zero, and
    read as heights they made every keypoint directive lie down (its falls never ended an episode)."""
    from mhc_core.sim.rewards import directive_lies_down

    mask = preset(mask_name)[None]
    ref = np.zeros((1, LAYOUT.size))
    ref[0, LAYOUT.slices["root_z"]] = pelvis_z if mask[0, LAYOUT.slices["root_z"]].all() else 0.0
    ref[0, LAYOUT.slices["global_pos"].start + 2] = pelvis_z if mask[0, LAYOUT.slices["global_pos"]].all() else 0.0
    assert directive_lies_down(ref * mask, mask)[0] == lies
    assert not directive_lies_down(np.zeros((1, LAYOUT.size)), np.zeros((1, LAYOUT.size), bool))[0]


def test_the_upright_weight_adds_its_term_to_the_reward(lib):
    from mhc_core.sim.rewards import RewardConfig, directive_lies_down, upright

    def first_step(w):
        e = MHCEnv(dataclasses.replace(SMALL, n_envs=2, rewards=RewardConfig(w_upright=w)), library=lib)
        e.reset()
        out = e.step(np.zeros((2, 31)))
        u = upright(out.info["pre_reset_state"].body_pos, directive_lies_down(e.reference(0), e.mask))
        e.close()
        return out, u

    off, _ = first_step(0.0)
    on, u = first_step(0.3)
    assert "upright" not in off.info["terms"]
    np.testing.assert_allclose(on.info["terms"]["upright"], u)
    np.testing.assert_allclose(on.reward, off.reward + 0.3 * u, atol=1e-6)


def test_down_under_a_standing_directive_scores_no_tracking_when_so_configured(lib):
    """track_when_down: False zeroes the tracking reward of a humanoid down while its directive
    stands, and of no other: one standing, one lying under the same standing directive, one lying
    under a fall clip's lying frame."""
    from mhc_core.sim.rewards import RewardConfig

    stand = hold_directive(lib, *BALANCED, 40)
    fall = lib.features[lib.index("Fall_Backward")]
    lying = int(np.argmin(fall.root_pos[:, 2]))
    lie = hold_directive(lib, "Fall_Backward", lying, 40)

    def first_step(track_when_down):
        e = MHCEnv(dataclasses.replace(SMALL, n_envs=3, auto_reset=False,
                                       rewards=RewardConfig(track_when_down=track_when_down)), library=lib)
        e.reset()
        for i, d in enumerate((stand, stand, lie)):
            e.set_directive(i, d)
        e.place(np.arange(3), np.stack([stand.qpos[0], lie.qpos[0], lie.qpos[0]]), np.zeros((3, 37)))
        out = e.step(np.zeros((3, 31)))
        e.close()
        return out

    on, off = first_step(True), first_step(False)
    assert on.info["fallen"].tolist() == [False, True, True]
    assert on.info["track"][1] > 0.0 and off.info["track"][1] == 0.0
    np.testing.assert_array_equal(off.info["track"][[0, 2]], on.info["track"][[0, 2]])
    assert off.info["track"][2] > 0.0


def test_a_fallen_start_counts_as_up_again_once_the_pelvis_is_up_in_a_pose_not_down(lib):
    env = MHCEnv(dataclasses.replace(SMALL, n_envs=2, fallen_init_prob=1.0, terminate_on_drift=False), library=lib)
    env.reset()
    assert env.fallen_start.all() and not env.got_up.any()
    stand = hold_directive(lib, *BALANCED, 300)
    env.set_directive(0, stand)
    assert not env.rising.any()  # on the ground
    env.place([0], stand.qpos[:1], np.zeros((1, 37)))  # as if it had got up
    assert env.down.all()
    assert env.rising.tolist() == [True, False]  # off the ground, not counted up yet
    env.step(np.zeros((2, 31)))
    assert env.got_up.tolist() == [True, False]
    assert env.down.tolist() == [False, True]
    assert not env.rising.any()
    env.fallen_steps[0] = 1  # down again after getting up: on the ground now
    assert env.down.all()
    state = env.get_state()
    assert state["got_up"].tolist() == [True, False] and state["fallen_start"].all()
    env.close()


def test_a_fallen_start_may_get_the_standing_joystick_facing_its_pelvis(lib):
    from mhc_core import rotations as R
    from mhc_core.sim.env import FALLEN_STAND_LABEL, STANDING

    env = MHCEnv(dataclasses.replace(SMALL, fallen_init_prob=1.0, fallen_stand_prob=1.0), library=lib)
    env.reset()
    assert env.labels == [FALLEN_STAND_LABEL] * env.n and env.fallen_start.all()
    assert (env.mask == STANDING.mask).all()
    ref = env.reference(0)
    qpos = env.physics.qpos
    np.testing.assert_allclose(ref[:, LAYOUT.slices["root_xy"]], qpos[:, :2], atol=1e-5)
    np.testing.assert_allclose(ref[:, LAYOUT.slices["root_z"]][:, 0], STANDING.values[0, LAYOUT.slices["root_z"]][0])
    yaw = R.yaw_of_6d(ref[:, LAYOUT.slices["root_rot"]])
    np.testing.assert_allclose(np.cos(yaw - R.heading(R.from_wxyz(qpos[:, 3:7]))), 1.0, atol=1e-5)
    assert np.abs(ref[:, LAYOUT.slices["root_linvel"]]).max() == 0.0
    env.close()
    plain = MHCEnv(dataclasses.replace(SMALL, fallen_init_prob=1.0), library=lib)
    plain.reset()
    assert FALLEN_STAND_LABEL not in plain.labels
    plain.close()


def test_rising_frames_are_the_fall_clips_way_back_up(lib):
    from mhc_core.motion.library import load_library
    from mhc_core.sim.fallen import RISING_PELVIS, rising_frames

    pool = rising_frames(lib)
    lo, hi = RISING_PELVIS
    assert len(pool.qpos) > 50 and ((pool.qpos[:, 2] >= lo) & (pool.qpos[:, 2] <= hi)).all()
    # each is a frame after its clip's lowest pelvis: rising, not falling
    for name in ("Fall_Backward", "Fall_Left"):
        f = lib.features[lib.index(name)]
        lowest = int(np.argmin(f.root_pos[:, 2]))
        hits = [int(np.flatnonzero((f.qpos == q).all(1))[0]) for q in pool.qpos if (f.qpos == q).all(1).any()]
        assert hits and min(hits) > lowest
    with pytest.raises(ValueError, match="Fall_"):
        rising_frames(load_library(("Idle_Ready", "WalkForward01")))


def test_a_rising_start_turns_its_velocity_with_its_pose(lib):
    from mhc_core.sim.fallen import rising_frames

    pool = rising_frames(lib)
    i = int(np.argmax(np.linalg.norm(pool.qvel[:, :2], axis=1)))
    one = type(pool)(pool.qpos[i:i + 1], pool.qvel[i:i + 1])
    q, v = one.sample(np.random.default_rng(3), (2.0, -1.0))
    assert q[:2].tolist() == [2.0, -1.0] and q[2] == pool.qpos[i, 2]
    # a yaw turn: the horizontal speed and the vertical velocity kept, the direction turned with the pelvis
    assert np.linalg.norm(v[:2]) == pytest.approx(np.linalg.norm(pool.qvel[i, :2]))
    assert v[2] == pytest.approx(pool.qvel[i, 2]) and not np.allclose(v[:2], pool.qvel[i, :2])
    np.testing.assert_array_equal(v[3:], pool.qvel[i, 3:])


def test_rising_start_prob_sets_the_share_of_fallen_starts_on_the_way_up(lib):
    from mhc_core.sim.fallen import RISING_PELVIS

    def pelvis_heights(prob):
        e = MHCEnv(dataclasses.replace(SMALL, n_envs=64, fallen_init_prob=1.0, rising_start_prob=prob), library=lib)
        e.reset()
        z = e.physics.qpos[:, 2].copy()
        e.close()
        return z

    rising = pelvis_heights(1.0)
    assert ((rising >= RISING_PELVIS[0]) & (rising <= RISING_PELVIS[1])).all()
    dropped = pelvis_heights(0.0)
    assert (dropped < 0.6).all() and not np.allclose(np.sort(dropped), np.sort(rising))


def test_same_seed_same_rollout(lib):
    def run():
        e = MHCEnv(dataclasses.replace(SMALL, fallen_init_prob=0.5), library=lib)
        rng = np.random.default_rng(1)
        obs = [e.reset()]
        for _ in range(40):
            obs.append(e.step(rng.uniform(-0.3, 0.3, (4, 31))).obs)
        e.close()
        return np.stack(obs)

    assert np.array_equal(run(), run())


def test_state_round_trip_continues_identically(lib):
    e = MHCEnv(SMALL, library=lib)
    e.reset()
    rng = np.random.default_rng(2)
    for _ in range(20):
        e.step(rng.uniform(-0.3, 0.3, (4, 31)))
    saved = e.get_state()
    acts = rng.uniform(-0.3, 0.3, (30, 4, 31))
    first = [e.step(a).obs for a in acts]
    e.set_state(saved)
    second = [e.step(a).obs for a in acts]
    assert np.array_equal(np.stack(first), np.stack(second))
    e.close()


def test_blowup_is_detected_reset_and_reported(lib):
    e = MHCEnv(dataclasses.replace(SMALL, n_envs=2), library=lib)
    e.reset()
    e.physics.state[0, 1 + 38] = 1e6  # a diverged velocity
    out = e.step(np.zeros((2, 31)))
    assert out.terminated[0] and not out.terminated[1] and e.blowups == 1
    assert np.isfinite(out.obs).all()
    e.close()


def _moved(d: Directive, dx: float) -> Directive:
    """The same directive with every position shifted dx metres along x."""
    values = d.values.copy()
    values[:, LAYOUT.slices["root_xy"].start] += dx
    gp = values[:, LAYOUT.slices["global_pos"]].reshape(len(values), -1, 3)
    gp[..., 0] += dx
    values[:, LAYOUT.slices["global_pos"]] = gp.reshape(len(values), -1)
    return dataclasses.replace(d, values=values)


@pytest.mark.parametrize("mask_name, dx, drifts", [("full", 0.2, False), ("full", 0.8, True),
                                                    ("root_local_key", 0.8, False), ("root", 5.0, False)])
def test_drift_termination_needs_given_positions_far_away(lib, mask_name, dx, drifts):
    env = MHCEnv(dataclasses.replace(SMALL, n_envs=1, auto_reset=False), library=lib)
    d = hold_directive(lib, *BALANCED, 31)
    env.place([0], d.qpos[:1], d.qvel[:1])  # the humanoid stands where d is; the directive is dx away
    env.set_directive(0, _moved(d, dx).with_mask(preset(mask_name)))
    out = env.step(np.zeros((1, 31)))
    assert bool(out.terminated[0]) == drifts
    env.close()


def test_root_xy_alone_drifts_beyond_max_root_error(lib):
    env = MHCEnv(dataclasses.replace(SMALL, n_envs=1, auto_reset=False), library=lib)
    d = hold_directive(lib, *BALANCED, 31)
    env.place([0], d.qpos[:1], d.qvel[:1])
    mask = preset("root") | LAYOUT.field_mask("root_xy")
    env.set_directive(0, _moved(d, 0.8).with_mask(mask))
    assert not env.step(np.zeros((1, 31))).terminated[0]
    env.set_directive(0, _moved(d, 1.5).with_mask(mask))
    assert env.step(np.zeros((1, 31))).terminated[0]
    env.close()


@pytest.mark.parametrize("speed, max_path_error, ends", [(1.0, 1.0, True), (0.0, 1.0, False), (1.0, None, False)])
def test_a_velocity_only_directive_drifts_when_its_path_is_left_behind(lib, speed, max_path_error, ends):
    """A joystick-like directive (root velocities, no positions) moves its path on at `speed`; the
    episode ends on the step the pelvis is first more than max_path_error from it."""
    env = MHCEnv(dataclasses.replace(SMALL, n_envs=1, auto_reset=False, terminate_on_fall=False,
                                     max_path_error=max_path_error), library=lib)
    d = hold_directive(lib, *BALANCED, 60)
    env.place([0], d.qpos[:1], d.qvel[:1])
    values = d.values.copy()
    values[:, LAYOUT.slices["root_linvel"]] = [speed, 0.0, 0.0]
    # root channels without positions, plus the joint angles that hold the balanced pose: it stays put
    mask = preset("root") | LAYOUT.field_mask("dof")
    env.set_directive(0, dataclasses.replace(d, values=values).with_mask(mask))
    start = env.state.body_pos[0, 0, :2].copy()
    for k in range(1, 60):
        terminated = env.step(np.zeros((1, 31))).terminated[0]
        assert env.path_xy[0] == pytest.approx(start + [speed * k / 30, 0.0])  # the integrated velocity
        far = np.linalg.norm(env.state.body_pos[0, 0, :2] - env.path_xy[0]) > 1.0
        assert terminated == (far and max_path_error is not None)
        if terminated:
            break
    assert terminated == ends
    if ends:
        assert 30 <= k <= 36  # 1 m behind after ~1 s at 1 m/s
    env.close()


def test_a_fallen_starts_path_waits_during_its_grace(lib):
    env = MHCEnv(dataclasses.replace(SMALL, n_envs=1, auto_reset=False, terminate_on_fall=False, max_path_error=1.0),
                 library=lib)
    d = hold_directive(lib, *BALANCED, 60)
    env.place([0], d.qpos[:1], d.qvel[:1])
    values = d.values.copy()
    values[:, LAYOUT.slices["root_linvel"]] = [1.0, 0.0, 0.0]
    env.set_directive(0, dataclasses.replace(d, values=values).with_mask(preset("root") | LAYOUT.field_mask("dof")))
    env.grace[0] = 40  # as a fallen start's
    for _ in range(40):
        assert not env.step(np.zeros((1, 31))).terminated[0]
        assert np.allclose(env.path_xy[0], env.state.body_pos[0, 0, :2])
    env.step(np.zeros((1, 31)))  # grace over: the path moves on from there
    assert env.path_xy[0][0] == pytest.approx(env.state.body_pos[0, 0, 0] + 0.0, abs=0.1)
    env.close()


def _placed_in_full(env, table, i):
    """Humanoid i's whole directive as a reset that wrote every row would have written it."""
    from mhc_core.directives.directive import place_values

    rows = place_values(np.empty_like(table[0]), table[env._slot[i]], env._placement[i], env.mask[i])
    return np.concatenate([rows, np.repeat(rows[-1:], env.values.shape[1] - len(rows), 0)])


def test_lazily_placed_rows_are_those_of_a_full_write(lib):
    """A drawn episode's rows are placed as the window reaches them, from the bank entry it drew;
    an entry the bank renews first gets its episodes' remaining rows placed from the old values."""
    env = MHCEnv(EnvConfig(n_envs=6, bank_size=4, nthread=1, seed=5, fallen_init_prob=0.0), library=lib)
    env.reset()
    table = env.bank.table.copy()
    lazy = np.flatnonzero(env._slot >= 0)
    assert len(lazy) == env.n  # no joystick episodes here: every one is placed lazily
    expected = {i: _placed_in_full(env, table, i) for i in lazy}
    for _ in range(20):
        out = env.step(np.zeros((env.n, env.model.nu), np.float32))
        assert not out.done.any()
    for i in lazy:
        written = env._written[i]
        assert written == env.t[i] + max(env.cfg.window) + 2
        np.testing.assert_array_equal(env.values[i, :written], expected[i][:written])
    victim = env._slot[0]
    env._release_slot(victim)  # what bank.refresh calls before it renews the entry
    env.bank._fill(victim, 12345)
    assert not np.array_equal(env.bank.table[victim], table[victim])
    released = lazy[env._slot[lazy] < 0]
    assert 0 in released
    for i in released:
        np.testing.assert_array_equal(env.values[i], expected[i])  # every row, from the old entry
    env.close()


def test_an_episode_ended_by_drifting_says_so_with_its_clip(lib):
    """The auto-reset info names the cause (drift rule) and the clip the episode was on."""
    env = MHCEnv(dataclasses.replace(SMALL, n_envs=1, terminate_on_fall=False), library=lib)
    env.reset()
    d = hold_directive(lib, *BALANCED, 31)
    env.place([0], d.qpos[:1], d.qvel[:1])
    env.set_directive(0, _moved(d, 0.8).with_mask(preset("full")))
    out = env.step(np.zeros((1, 31)))
    assert out.terminated[0] and out.info["episode_drifted"].tolist() == [True]
    assert out.info["episode_clip"] == [d.label] and out.info["episode_since_jump"].tolist() == [1]
    env.close()


def test_an_ending_episode_names_the_segment_holding_its_last_step(env):
    saved = env.segments[0], env.t[0]
    env.segments[0] = (("A", 0, 5), ("B", 10, -1))
    for t, expected in [(9, ("A", 9, 14)), (10, ("B", 0, -1)), (12, ("B", 2, -1))]:
        env.t[0] = t
        clips, since = env.clip_segments(np.array([0]))
        assert (clips[0], int(since[0]), int(env.clip_frames(np.array([0]))[0])) == expected
    env.segments[0], env.t[0] = saved


def test_bank_entries_record_their_segments_and_resets_take_them(lib):
    cfg = dataclasses.replace(SMALL, episode=dataclasses.replace(SMALL.episode, segment_frames=(20, 40), length=120,
                                                               mplus_prob=0.0))
    env = MHCEnv(cfg, library=lib)
    env.reset()
    for entry in env.bank.segments:
        labels, firsts, frames = zip(*entry)
        assert all(0 <= f < lib.clips[lib.index(label)].n_frames for label, f in zip(labels, frames))
        assert firsts[0] == 0 and list(firsts) == sorted(firsts) and firsts[-1] < 120 and len(entry) >= 3
        assert all(label in lib.names for label in labels)
    assert all(seg in env.bank.segments for seg in env.segments)
    env.close()


def test_clip_frames_name_the_clip_frame_each_directive_step_comes_from(lib):
    """The root height (unchanged by an episode's rotation and placement) at each humanoid's
    directive step is its clip's at the frame clip_frames names; a state saved before frames were
    kept loads with them unknown."""
    episode = dataclasses.replace(SMALL.episode, length=120, mplus_prob=0.0, mask_presets=("full",),
                                  joint_mask_prob=0.0, segment_frames=(30, 60))
    cfg = dataclasses.replace(SMALL, n_envs=4, bank_size=8, clips=("Atk_SlashLeft", "Fall_Backward"), episode=episode,
                              terminate_on_fall=False, terminate_on_drift=False)
    env = MHCEnv(cfg)
    env.reset()
    z = LAYOUT.slices["root_z"].start
    for step in range(40):
        clips, _ = env.clip_segments(np.arange(env.n))
        frames = env.clip_frames(np.arange(env.n))
        for i in range(env.n):
            f = env.lib.features[env.lib.index(clips[i])]
            assert frames[i] >= 0
            assert env.values[i, env.t[i], z] == pytest.approx(f.root_pos[frames[i], 2], abs=1e-5)
        env.step(np.zeros((env.n, 31), np.float32))
    st = env.get_state()
    st["segments"] = [tuple(seg[:2] for seg in segs) for segs in st["segments"]]
    env.set_state(st)
    assert (env.clip_frames(np.arange(env.n)) == -1).all()
    env.close()


def test_one_segment_episodes_end_with_their_clip(lib):
    """Under one_segment an episode is one clip's segment: truncated where the clip ends, which the
    bank's table holds past its end; any_start_min_frames lets it start at any frame."""
    episode = dataclasses.replace(SMALL.episode, length=120, one_segment=True, any_start_min_frames=10,
                                  mplus_prob=0.0, mask_presets=("full",), joint_mask_prob=0.0)
    cfg = dataclasses.replace(SMALL, n_envs=4, bank_size=8, clips=("Atk_SlashLeft",), episode=episode,
                              terminate_on_fall=False, terminate_on_drift=False)
    env = MHCEnv(cfg)
    bank = env.bank
    frames = env.lib.clips[0].n_frames
    assert all(len(seg) == 1 for seg in bank.segments)
    assert all(10 <= n <= frames for n in bank.lengths) and len(set(bank.lengths.tolist())) > 1
    for slot, n in enumerate(bank.lengths):
        assert np.array_equal(bank.table[slot, n:], np.repeat(bank.table[slot, n - 1:n], 120 - n, 0))
    env.reset()
    lengths = env.length.copy()
    assert set(lengths.tolist()) <= set(bank.lengths.tolist())
    ends = {}
    for _ in range(frames):
        out = env.step(np.zeros((4, 31), np.float32))
        for k, i in enumerate(np.flatnonzero(out.done)):
            ends.setdefault(i, (bool(out.truncated[i]), int(out.info["episode_length"][k]), out.info["episode_clip"][k]))
    assert sorted(ends) == [0, 1, 2, 3]
    for i, (truncated, length, clip) in ends.items():
        assert truncated and length == lengths[i] and clip == env.lib.names[0]
    env.close()


@pytest.mark.parametrize("preset_name", ["root", "proprio", "keypoints", "joystick_upper", "full"])
def test_a_narrowed_observation_is_the_one_the_narrower_directive_gives(preset_name):
    """observations.narrowed: the student's full-directive observation seen through another mask
    equals what the env observes under the same directive with that mask."""
    from mhc_core.directives.builders import clip
    from mhc_core.directives.masks import preset
    from mhc_core.executor import MHCExecutor
    from mhc_core.sim.observations import narrowed

    ex = MHCExecutor(n=2, seed=0)
    ex.reset_batch(poses=["Atk_SlashLeft@20"] * 2, positions=[(1.0, -2.0)] * 2, headings=[0.7] * 2)
    full, narrow = clip("Atk_SlashLeft", start=0.5), clip("Atk_SlashLeft", start=0.5, mask=preset_name)
    for i, d in enumerate((full, narrow)):
        ex._start(i, d)
    obs = ex.env.observe()
    assert not np.array_equal(obs[0], obs[1]) or preset_name == "full"
    seen = narrowed(obs[:1], preset(preset_name)[None])
    np.testing.assert_allclose(seen[0], obs[1], atol=1e-5)  # the keypoints anchored in float64: rounding
    np.testing.assert_array_equal(obs[:1], ex.env.observe()[:1])  # a copy: the student's rows unchanged
    ex.close()
