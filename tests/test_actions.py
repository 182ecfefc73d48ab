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
