"""Actions -> PD targets: the residual mapping and its velocity target."""
import numpy as np
import pytest

from mhc_core.directives.builders import clip
from mhc_core.directives.layout import LAYOUT
from mhc_core.directives.masks import preset
from mhc_core.sim.actions import ActionConfig, ActionMap, directive_dof_velocity
from mhc_core.sim.character import build_model

DOF = LAYOUT.slices["dof"]


@pytest.fixture(scope="module")
def model():
    return build_model()


def test_the_velocity_target_leads_by_kv_over_kp_on_given_dofs_alone(model):
    """q* + kv/kp * qdot* on the DoFs the directive gives (kv/kp = 0.1 s for every joint of this
    character), ASE's offset elsewhere; without velocity_target, qdot* changes nothing."""
    plain, lead = ActionMap(model, ActionConfig()), ActionMap(model, ActionConfig(velocity_target=True))
    assert np.allclose(lead.lead, 0.1)
    ref = np.zeros((2, LAYOUT.size), np.float32)
    ref[:, DOF] = 0.2
    mask = np.stack([preset("full"), preset("root")])
    vel = np.full((2, DOF.stop - DOF.start), 3.0, np.float32)
    a = np.zeros((2, model.nu), np.float32)
    assert np.allclose(plain.targets(a, ref, mask, vel)[0], 0.2)
    assert np.allclose(lead.targets(a, ref, mask, vel)[0], 0.2 + 0.1 * 3.0)
    assert np.array_equal(lead.targets(a, ref, mask, vel)[1], plain.targets(a, ref, mask)[1])  # root only
    with pytest.raises(ValueError, match="dof_velocity"):
        lead.targets(a, ref, mask)


def test_actions_for_inverts_targets_and_says_how_far_out_of_reach_unclipped(model):
    """Targets a mapping reaches come back as the actions that gave them; a lead of 0.1 s x 8 rad/s
    is 1.6 units of the 0.5 rad residual, clipped to 1 unless asked not to."""
    plain, lead = ActionMap(model, ActionConfig()), ActionMap(model, ActionConfig(velocity_target=True))
    ref = np.zeros((1, LAYOUT.size), np.float32)
    mask = preset("full")[None]
    vel = np.full((1, DOF.stop - DOF.start), 8.0, np.float32)
    a = np.linspace(-0.9, 0.9, model.nu, dtype=np.float32)[None]
    assert np.allclose(plain.actions_for(plain.targets(a, ref, mask), ref, mask), a, atol=1e-5)
    zero_lead = plain.targets(np.zeros_like(a), ref, mask)  # the plain mapping's targets at a = 0
    assert np.allclose(lead.actions_for(zero_lead, ref, mask, vel, clip=False), -1.6, atol=1e-5)
    assert np.allclose(lead.actions_for(zero_lead, ref, mask, vel), -1.0)


def test_the_directive_velocity_is_a_wrapped_central_difference():
    before, after = np.zeros((1, LAYOUT.size)), np.zeros((1, LAYOUT.size))
    before[0, DOF.start], after[0, DOF.start] = 0.1, 0.4
    before[0, DOF.start + 1], after[0, DOF.start + 1] = np.pi - 0.05, -np.pi + 0.05  # across the edge
    v = directive_dof_velocity(before, after, dt=0.5)
    assert v[0, 0] == pytest.approx(0.3) and v[0, 1] == pytest.approx(0.1) and v[0, 2] == 0.0


def test_velocity_target_needs_the_residual_mapping():
    with pytest.raises(ValueError, match="velocity_target"):
        ActionConfig(mode="absolute", velocity_target=True)


def test_held_root_pd_follows_a_slash_closer_with_the_velocity_target():
    """bench/held_root.py: with the root held on Atk_SlashLeft and zero actions, damping toward zero
    velocity leaves the sword over 1 m off in several frames; toward the clip's velocity, in none."""
    from bench.held_root import held_root_errors

    zero, lead = held_root_errors("Atk_SlashLeft"), held_root_errors("Atk_SlashLeft", velocity_target=True)
    assert zero["frames"] == lead["frames"] == len(clip("Atk_SlashLeft").qpos) - 1
    assert zero["failed_frames"] >= 3 and lead["failed_frames"] == 0
    assert lead["mean_body_mm"] < 0.6 * zero["mean_body_mm"]


def test_the_velocity_cap_clips_the_lead_and_must_be_positive(model):
    capped = ActionMap(model, ActionConfig(velocity_target=True, velocity_cap=10.0))
    ref = np.zeros((1, LAYOUT.size), np.float32)
    vel = np.full((1, DOF.stop - DOF.start), 40.0, np.float32)  # an Euler-branch flip's reading
    vel[0, 0] = -4.0
    t = capped.targets(np.zeros((1, model.nu), np.float32), ref, preset("full")[None], vel)[0]
    assert t[0] == pytest.approx(-0.4) and np.allclose(t[1:], 1.0)
    for bad in (0.0, -1.0, float("nan")):
        with pytest.raises(ValueError, match="velocity_cap"):
            ActionConfig(velocity_target=True, velocity_cap=bad)


def test_absolute_when_down_reads_a_humanoid_downs_actions_in_ases_mapping(model):
    """actions.absolute_when_down: a row down under a directive that is up gets the absolute mapping
    on every DoF, given or not; a row up, down under a directive lying down itself, or down under a
    directive whose own body positions make a pose down (a slash's hand at the ground) keeps the
    residual around the directive's angles; actions_for inverts either."""
    cfg = ActionConfig(residual_scale=1.0, velocity_target=True, absolute_when_down=True)
    m = ActionMap(model, cfg)
    residual = ActionMap(model, ActionConfig(residual_scale=1.0, velocity_target=True))
    absolute = ActionMap(model, ActionConfig(mode="absolute"))
    rng = np.random.default_rng(0)
    ref = np.repeat(clip("Idle_Ready").values[:1], 5, axis=0)  # a standing pose's body positions
    ref[:, DOF] = rng.uniform(-0.5, 0.5, (5, DOF.stop - DOF.start))
    ref[3, LAYOUT.slices["root_z"]] = 0.2  # a directive on the ground itself (a fall clip's)
    ref[4] = clip("Atk_SlashDown").values[30]  # pelvis 0.55 m, a hand within 0.15 m of the ground
    mask = np.stack([preset("full"), preset("full"), preset("root"), preset("full"), preset("full")])
    vel = rng.uniform(-2, 2, (5, DOF.stop - DOF.start)).astype(np.float32)
    a = rng.uniform(-1, 1, (5, model.nu)).astype(np.float32)
    down = np.array([True, False, True, True, True])
    t = m.targets(a, ref, mask, vel, down)
    want = residual.targets(a, ref, mask, vel)
    np.testing.assert_allclose(t[0], absolute.targets(a, ref, mask, vel)[0], atol=1e-6)
    np.testing.assert_allclose(t[1:], want[1:], atol=1e-6)  # up; nothing given; lying; a pose down
    assert np.abs(t[0] - want[0]).max() > 0.1
    np.testing.assert_allclose(m.actions_for(t, ref, mask, vel, down=down), a, atol=1e-5)
    with pytest.raises(ValueError, match="which humanoids are down"):
        m.targets(a, ref, mask, vel)
    with pytest.raises(ValueError, match="absolute_when_down needs actions.mode 'residual'"):
        ActionConfig(mode="absolute", absolute_when_down=True)
    for bad in (-0.1, 1.5, float("nan")):
        with pytest.raises(ValueError, match="rise_gap must be a height"):
            ActionConfig(absolute_when_down=True, rise_gap=bad)


def test_a_directive_pose_is_down_by_the_bodies_its_mask_gives():
    """poses.directive_pose_down reads the body heights the mask gives: Atk_SlashDown's frames 29-31
    are down in full and not down through its root channels alone; a standing clip's never."""
    from mhc_core.sim.poses import directive_pose_down

    slash, idle = clip("Atk_SlashDown").values, clip("Idle_Ready").values
    full = np.broadcast_to(preset("full"), slash.shape)
    assert np.flatnonzero(directive_pose_down(slash, full)).tolist() == [29, 30, 31]
    assert not directive_pose_down(slash, np.broadcast_to(preset("root"), slash.shape)).any()
    assert not directive_pose_down(idle, np.broadcast_to(preset("full"), idle.shape)).any()


def test_the_env_passes_which_humanoids_are_down_to_the_mapping():
    """MHCEnv.step reads its actions at the state they are taken in: a humanoid placed down gets
    the absolute mapping under absolute_when_down."""
    import dataclasses

    from mhc_core import config as config_io
    from mhc_core.paths import REPO_ROOT
    from mhc_core.sim.env import MHCEnv
    from mhc_core.sim.fallen import FallenPool
    from mhc_core.training.config import TrainConfig

    smoke = config_io.load(TrainConfig, REPO_ROOT / "configs" / "smoke.yaml").env
    env = MHCEnv(dataclasses.replace(smoke, n_envs=2, actions=dataclasses.replace(smoke.actions, absolute_when_down=True)))
    env.reset()
    q, v = FallenPool.get(env.model, env.cfg.physics).sample(np.random.default_rng(0), (0.0, 0.0))
    env.place(np.array([0]), q[None], v[None])
    assert env.is_fallen(env.state).tolist() == [True, False]
    seen = []
    targets = env.action_map.targets
    env.action_map.targets = lambda *args: seen.append(args[-1]) or targets(*args)
    env.step(np.zeros((2, env.model.nu), np.float32))
    assert seen[0].tolist() == [True, False]
    env.close()


def test_rise_gap_leaves_a_humanoid_down_near_its_directives_height_residual():
    """actions.rise_gap: the mapping reads a humanoid down as down only while its pelvis lies more
    than the gap below its directive's pelvis height (a slash brushing the ground at the clip's own
    height stays residual); a directive without a height leaves it down at any depth."""
    import dataclasses

    from mhc_core import config as config_io
    from mhc_core.paths import REPO_ROOT
    from mhc_core.sim.env import MHCEnv
    from mhc_core.sim.fallen import FallenPool
    from mhc_core.training.config import TrainConfig

    smoke = config_io.load(TrainConfig, REPO_ROOT / "configs" / "smoke.yaml").env
    actions = dataclasses.replace(smoke.actions, absolute_when_down=True, rise_gap=0.05)
    env = MHCEnv(dataclasses.replace(smoke, n_envs=3, actions=actions))
    env.reset()
    q, v = FallenPool.get(env.model, env.cfg.physics).sample(np.random.default_rng(0), (0.0, 0.0))
    env.place(np.arange(3), np.repeat(q[None], 3, 0), np.repeat(v[None], 3, 0))
    pelvis = env.state.body_pos[:, 0, 2]
    ref = np.zeros((3, LAYOUT.size), np.float32)
    z = LAYOUT.slices["root_z"].start
    ref[:, z] = pelvis + np.array([0.3, 0.02, 0.0])
    env.mask[:] = preset("root")
    env.mask[2, z] = False
    env.mask[2, LAYOUT.slices["global_pos"]] = False  # no pelvis height given at all
    assert env.is_fallen(env.state).all()
    assert env.down_for_actions(ref).tolist() == [True, False, True]
    env.close()
