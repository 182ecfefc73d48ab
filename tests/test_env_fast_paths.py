"""The env's vectorised observations, rewards and terminations against slow reference versions
(the straightforward implementations they replaced), over random-action rollouts with masks from
every preset, fallen starts and auto-resets."""
import dataclasses

import mujoco
import numpy as np
import pytest

from mhc_core import rotations as R
from mhc_core.directives.episodes import EpisodeConfig
from mhc_core.directives.layout import LAYOUT, OBS_INDEX
from mhc_core.directives.masks import PRESETS
from mhc_core.motion.features import to_heading_frame
from mhc_core.sim.character import PhysicsConfig, build_model, build_spec
from mhc_core.sim.env import EnvConfig, MHCEnv
from mhc_core.sim.physics import BatchedPhysics
from mhc_core.sim.rewards import CASCADE, tracking_errors, tracking_reward

ATOL = 1e-5
N = 24
# The path check of velocity-only directives is newer than these references (test_env.py tests it).
CFG = EnvConfig(n_envs=N, bank_size=16, nthread=1, seed=7, fallen_init_prob=0.2, max_path_error=None,
                episode=EpisodeConfig(mask_presets=tuple(sorted(PRESETS)), joint_mask_prob=0.5))


# -- reference implementations -------------------------------------------------------------
def ref_read(env):
    """Body poses by a kinematics pass per humanoid, as xyzw quaternions."""
    m, d = env.model, mujoco.MjData(env.model)
    pos, quat = np.empty((env.n, 17, 3)), np.empty((env.n, 17, 4))
    for i in range(env.n):
        d.qpos[:] = env.physics.qpos[i]
        mujoco.mj_kinematics(m, d)
        pos[i], quat[i] = d.xpos[1:], d.xquat[1:]
    return pos, R.from_wxyz(quat)


def _rotate(q, v):
    qq = np.broadcast_to(q.reshape(q.shape[:1] + (1,) * (v.ndim - 2) + (4,)), v.shape[:-1] + (4,))
    return R.quat_rotate(qq, v)


def ref_proprioception(s):
    n = len(s.qpos)
    root_pos, root_rot = s.body_pos[:, 0], s.body_rot[:, 0]
    inv = R.yaw_quat(-R.heading(root_rot))
    rot = R.quat_mul(np.broadcast_to(inv[:, None], s.body_rot.shape), s.body_rot)
    return np.concatenate([
        root_pos[:, 2:3], R.quat_to_6d(rot[:, 0]), _rotate(inv, s.body_pos[:, 1:] - root_pos[:, None]).reshape(n, -1),
        R.quat_to_6d(rot).reshape(n, -1), _rotate(inv, s.body_linvel).reshape(n, -1),
        _rotate(inv, s.body_angvel).reshape(n, -1)], axis=1).astype(np.float32)


def ref_directive_relative(values, mask, root_pos, root_rot):
    sl = LAYOUT.slices
    n, k, _ = values.shape
    yaw = -R.heading(root_rot)
    c, s = np.cos(yaw), np.sin(yaw)

    def rot_xy(v):
        x, y = v[..., 0], v[..., 1]
        shape = (n,) + (1,) * (x.ndim - 1)
        return np.stack([c.reshape(shape) * x - s.reshape(shape) * y, s.reshape(shape) * x + c.reshape(shape) * y], -1)

    out = values.astype(np.float64)
    out[..., sl["root_xy"]] = rot_xy(values[..., sl["root_xy"]] - root_pos[:, None, :2])
    for name in ("root_linvel", "root_angvel"):
        v = values[..., sl[name]]
        out[..., sl[name]] = np.concatenate([rot_xy(v[..., :2]), v[..., 2:]], -1)
    r6 = values[..., sl["root_rot"]].reshape(n, k, 2, 3)
    out[..., sl["root_rot"]] = np.concatenate([rot_xy(r6[..., :2]), r6[..., 2:]], -1).reshape(n, k, 6)
    g = values[..., sl["global_pos"]].reshape(n, k, 17, 3) - root_pos[:, None, None, :]
    out[..., sl["global_pos"]] = np.concatenate([rot_xy(g[..., :2]), g[..., 2:]], -1).reshape(n, k, -1)
    return (out * mask[:, None, :]).astype(np.float32)


def ref_observe(s, rows, mask):
    window = ref_directive_relative(rows, mask, s.body_pos[:, 0], s.body_rot[:, 0])[:, :, OBS_INDEX]
    return np.concatenate([ref_proprioception(s), window.reshape(len(rows), -1),
                           mask[:, OBS_INDEX].astype(np.float32)], axis=1)


def _rot6d_to_matrix(r6):
    a, b = r6[..., :3], r6[..., 3:]
    a = a / np.maximum(np.linalg.norm(a, axis=-1, keepdims=True), 1e-8)
    b = b - np.sum(a * b, -1, keepdims=True) * a
    b = b / np.maximum(np.linalg.norm(b, axis=-1, keepdims=True), 1e-8)
    return np.stack([a, b, R.cross(a, b)], axis=-1)


def _masked_mse(err2, m):
    n = m.sum(axis=1)
    return (err2 * m).sum(axis=1) / np.maximum(n, 1), n > 0


def ref_tracking_errors(s, ref, mask):
    sl = LAYOUT.slices
    n = len(ref)
    root_pos, root_rot = s.body_pos[:, 0], s.body_rot[:, 0]
    rel = np.einsum("nji,njk->nik", R.quat_to_matrix(root_rot), _rot6d_to_matrix(ref[:, sl["root_rot"]].astype(np.float64)))
    angle = np.arccos(np.clip((np.trace(rel, axis1=1, axis2=2) - 1) / 2, -1, 1))
    sim = {"root_z": root_pos[:, 2:3], "root_linvel": s.qvel[:, :3],
           "root_angvel": R.quat_rotate(root_rot, s.qvel[:, 3:6]), "root_xy": root_pos[:, :2], "dof": s.qpos[:, 7:],
           "local_pos": to_heading_frame(root_pos, root_rot, s.body_pos).reshape(n, -1),
           "global_pos": s.body_pos.reshape(n, -1)}
    out = {}
    for term, field, _, _ in CASCADE:
        m = mask[:, sl[field]]
        if field == "root_rot":
            out[term] = (angle ** 2, m.all(axis=1))
            continue
        diff = sim[field] - ref[:, sl[field]]
        if field == "dof":
            diff = R.wrap_angle(diff)
        if field in ("local_pos", "global_pos"):
            out[term] = _masked_mse((diff.reshape(n, -1, 3) ** 2).sum(-1), m.reshape(n, -1, 3).all(-1))
        elif field in ("root_linvel", "root_angvel", "root_xy"):
            out[term] = ((diff ** 2 * m).sum(1), m.any(1))
        else:
            out[term] = _masked_mse(diff ** 2, m)
    return out


def ref_tracking_reward(s, ref, mask):
    errors = ref_tracking_errors(s, ref, mask)
    n = len(ref)
    total, n_given, passing, terms = np.zeros(n), np.zeros(n), np.ones(n, bool), {}
    for term, _, k, threshold in CASCADE:
        err2, given = errors[term]
        r = np.exp(-k * err2)
        terms[term] = np.where(given, r, np.nan)
        total += np.where(given & passing, r, 0.0)
        n_given += given
        passing &= ~given | (r >= threshold)
    return total / np.maximum(n_given, 1), terms


def ref_drifted(env, s, ref, mask):
    sl = LAYOUT.slices
    given = mask[:, sl["global_pos"]].reshape(env.n, 17, 3).all(-1)
    d = np.linalg.norm(s.body_pos - ref[:, sl["global_pos"]].reshape(env.n, 17, 3), axis=-1)
    n_given = given.sum(1)
    body_err = (d * given).sum(1) / np.maximum(n_given, 1)
    root_err = np.linalg.norm(s.body_pos[:, 0, :2] - ref[:, sl["root_xy"]], axis=-1)
    root_given = mask[:, sl["root_xy"]].all(1)
    return np.where(n_given > 0, body_err > env.cfg.max_body_error, root_given & (root_err > env.cfg.max_root_error))


# -- the comparison --------------------------------------------------------------------------
def _window_rows(env, t):
    return env.values[np.arange(env.n)[:, None], t[:, None] + np.asarray(env.cfg.window)]


def _close(a, b, what):
    assert a.shape == b.shape, what
    np.testing.assert_allclose(a, b, rtol=0, atol=ATOL, err_msg=what)


@pytest.mark.parametrize("action_scale", [0.2, 1.0])
def test_rollout_matches_reference_implementations(lib, action_scale):
    env = MHCEnv(CFG, library=lib)
    rng = np.random.default_rng(int(action_scale * 10))
    obs = env.reset()
    _close(obs, ref_observe(env.state, _window_rows(env, env.t), env.mask), "reset obs")
    presets, resets = set(), 0
    for step in range(150):
        presets |= {label.split("+")[0] for label in env.labels}
        ref_next, mask = env.reference(1).copy(), env.mask.copy()
        rows_final = _window_rows(env, np.minimum(env.t + 1, env.length)).copy()
        out = env.step(rng.uniform(-action_scale, action_scale, (N, env.model.nu)))
        s = out.info["pre_reset_state"]
        if step % 25 == 0:  # the readout itself, and what BodyState derives from it
            pos, rot = ref_read(env)
            np.testing.assert_array_equal(env.state.body_pos, pos)
            np.testing.assert_array_equal(env.state.body_rot, rot)
            _close(s.body_mat, R.quat_to_matrix(s.body_rot), "body_mat")
            _close(s.local_pos, to_heading_frame(s.body_pos[:, 0], s.body_rot[:, 0], s.body_pos), "local_pos")
        track, terms = ref_tracking_reward(s, ref_next, mask)
        _close(out.info["track"], track, "track")
        for term in terms:
            _close(out.info["terms"][term], terms[term], term)
        errors = tracking_errors(s, ref_next, mask)
        for term, (err2, given) in ref_tracking_errors(s, ref_next, mask).items():
            _close(errors[term][0], err2, term)
            np.testing.assert_array_equal(errors[term][1], given)
        np.testing.assert_array_equal(_drifted_with(env, s, ref_next, mask), ref_drifted(env, s, ref_next, mask))
        _close(out.final_obs, ref_observe(s, rows_final, mask)[out.done], "final_obs")
        _close(out.obs, ref_observe(env.state, _window_rows(env, env.t), env.mask), "obs")
        resets += int((out.terminated | out.truncated).sum())
    assert resets > 10 and len(presets) >= 6, (resets, presets)  # the rollout covered resets and masks
    env.close()


def _drifted_with(env, s, ref, mask):
    """env.drifted reads the env's current mask, which an auto-reset may have renewed."""
    current = env.mask.copy()
    env.mask[...] = mask
    try:
        return env.drifted(s, ref)
    finally:
        env.mask[...] = current


def test_reward_api_matches_reference_on_a_fresh_state(lib):
    env = MHCEnv(dataclasses.replace(CFG, fallen_init_prob=0.0), library=lib)
    env.reset()
    r, terms = tracking_reward(env.state, env.reference(0), env.mask)
    r_ref, terms_ref = ref_tracking_reward(env.state, env.reference(0), env.mask)
    _close(r, r_ref, "reward")
    assert list(terms) == list(terms_ref)
    env.close()


def test_the_env_benchmark_reports_every_figure_the_issue_names():
    from mhc_core.sim.bench import bench_env
    from mhc_core.sim.env import EnvConfig

    r = bench_env(EnvConfig(n_envs=4, bank_size=4), steps=3, repeats=2)
    for key in ("physics_steps_per_s", "env_steps_per_s", "policy_steps_per_s", "env_over_physics",
                "policy_over_physics", "n_envs", "substeps"):
        assert key in r
    assert r["n_envs"] == 4 and r["repeats"] == 2 and r["substeps"] >= 1
    assert r["physics_steps_per_s"] > 0 and 0 < r["env_over_physics"] and 0 < r["policy_over_physics"]


def test_the_readout_skeleton_poses_bodies_as_the_full_model_does():
    """The readout's kinematics run on the character without geoms or sites: the same body poses,
    bit for bit, over random poses far outside the data's."""
    cfg = PhysicsConfig()
    full = build_model(cfg)
    phys = BatchedPhysics(full, 4, cfg, nthread=1)
    assert phys._skeleton.ngeom == 0 and phys._skeleton.nsite == 0  # the stripped model is in use
    rng = np.random.default_rng(3)
    d = mujoco.MjData(full)
    for _ in range(5):
        qpos = np.tile(full.qpos0, (4, 1))
        qpos[:, :3] += rng.normal(0, 2, (4, 3))
        quat = rng.normal(size=(4, 4))
        qpos[:, 3:7] = quat / np.linalg.norm(quat, axis=1, keepdims=True)
        qpos[:, 7:] += rng.uniform(-3, 3, (4, full.nq - 7))
        phys.set_state(np.arange(4), qpos, np.zeros((4, full.nv)))
        s = phys.read()
        for i in range(4):
            d.qpos[:] = qpos[i]
            mujoco.mj_kinematics(full, d)
            np.testing.assert_array_equal(s.body_pos[i], d.xpos[1:])
            np.testing.assert_array_equal(s.body_rot[i], R.from_wxyz(d.xquat[1:]))
            np.testing.assert_array_equal(s.body_mat[i], d.xmat[1:].reshape(-1, 3, 3))
    phys.close()


def test_a_model_other_than_the_character_is_read_with_itself():
    cfg = PhysicsConfig()
    spec = build_spec(cfg)
    spec.body("pelvis").pos = [0.0, 0.0, 2.0]  # not cfg's character any more
    model = spec.compile()
    phys = BatchedPhysics(model, 2, cfg, nthread=1)
    assert phys._skeleton is model
    phys.close()


def test_placing_a_pose_gives_what_a_full_forward_pass_gives():
    """set_state runs mj_forward without constraints: the state and sensors it keeps are those of
    the full model's pass, bit for bit, also for fallen poses in contact with the floor."""
    from mhc_core.sim.fallen import FallenPool
    from mhc_core.sim.physics import STATE_SPEC

    cfg = PhysicsConfig()
    model = build_model(cfg)
    phys = BatchedPhysics(model, 6, cfg, nthread=1)
    assert not model.opt.disableflags & int(mujoco.mjtDisableBit.mjDSBL_CONSTRAINT)  # the physics' own is untouched
    pool = FallenPool.get(model, cfg)
    rng = np.random.default_rng(5)
    qpos, qvel = pool.qpos[:6].copy(), pool.qvel[:6] + rng.normal(0, 0.5, (6, model.nv))
    phys.set_state(np.arange(6), qpos, qvel)
    d, state = mujoco.MjData(model), np.empty(mujoco.mj_stateSize(model, STATE_SPEC))
    contacts = 0
    for i in range(6):
        d.qpos[:], d.qvel[:], d.ctrl[:] = qpos[i], qvel[i], qpos[i, 7:]
        mujoco.mj_forward(model, d)
        mujoco.mj_getState(model, d, state, STATE_SPEC)
        contacts += d.ncon
        np.testing.assert_array_equal(phys.state[i], state)
        np.testing.assert_array_equal(phys._sensors[i], d.sensordata)
    assert contacts > 0  # the poses lie on the floor
    phys.close()
