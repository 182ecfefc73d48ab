"""Suite construction: shapes, masks, starts, references, determinism."""
import numpy as np
import pytest

from mhc_core.directives.layout import LAYOUT
from mhc_core.directives.masks import preset
from mhc_core.evaluation import suites as S
from mhc_core.skeleton import BODY_INDEX, LOWER_BODY, UPPER_BODY


def _check_case(c: S.Case):
    L = c.length
    assert c.ref_pos.shape == (L, 17, 3) and c.ref_root_vel.shape == (L, 3) and c.ref_qpos.shape == (L, 38)
    assert c.directive.qpos.shape == (L, 38) and c.directive.values.shape == (L, LAYOUT.size)
    assert np.isfinite(c.ref_pos).all() and len(c.joints) >= 1
    # the directive carries exactly the masked part of the reference
    g = c.directive.field("global_pos").reshape(L, 17, 3)
    given = c.directive.mask[LAYOUT.slices["global_pos"]].reshape(17, 3).all(1)
    assert np.allclose(g[:, given], c.ref_pos[:, given], atol=1e-5)
    assert (g[:, ~given] == 0).all()


@pytest.mark.parametrize("suite", S.SUITES)
def test_every_suite_builds_valid_cases(lib, suite):
    cases = S.build(suite, lib, episodes=3, seed=0)
    per_condition = {"complete-channels": len(S.CHANNEL_MASKS), "complete-joints": len(S.JOINT_FRACTIONS)}
    assert len(cases) == 3 * per_condition.get(suite, 1)
    assert len({c.name for c in cases}) == len(cases)
    for c in cases:
        _check_case(c)
        assert c.fail_threshold == (0.25 if suite == "catchup" else 0.10)


def test_imitation_is_every_clip_from_its_first_frame_fully_specified(lib):
    cases = S.build("imitation", lib)
    assert [c.name for c in cases] == lib.names and len(cases) == 87
    for c, f in zip(cases, lib.features):
        assert c.length == f.n_frames and c.init is None
        assert c.directive.mask.all() and np.allclose(c.ref_pos, f.body_pos)
        assert len(c.joints) == 17


def test_complete_channels_masks(lib):
    cases = S.build("complete-channels", lib, episodes=2)
    assert [c.group for c in cases] == [m for m in S.CHANNEL_MASKS for _ in range(2)]
    for c in cases:
        assert np.array_equal(c.directive.mask, preset(c.group))
        assert np.allclose(c.ref_pos, lib.features[lib.index(c.info["clip"])].body_pos)  # unmasked reference


def test_complete_joints_drops_the_right_share_of_keypoints(lib):
    cases = S.build("complete-joints", lib, episodes=5, seed=1)
    for c in cases:
        visible = c.directive.mask[LAYOUT.slices["global_pos"]].reshape(17, 3).all(1)
        assert visible.sum() == 17 - round(c.info["fraction"] * 17) == len(c.joints)
        assert not c.directive.mask[LAYOUT.slices["local_pos"]].any() and not c.directive.has("dof")
    # different clips get different dropped joints
    masks = {c.directive.mask.tobytes() for c in cases if c.info["fraction"] == 0.5}
    assert len(masks) > 1


def test_combine_is_upper_of_one_lower_of_another(lib):
    for c in S.build("combine", lib, episodes=4, seed=0):
        up, lo = lib.features[lib.index(c.info["upper"])], lib.features[lib.index(c.info["lower"])]
        assert c.info["upper"] != c.info["lower"]
        n = c.length
        assert n == min(up.n_frames, lo.n_frames)
        assert np.allclose(c.ref_pos[:, 0], lo.body_pos[:n, 0], atol=1e-6)  # root of the lower clip
        lower = [BODY_INDEX[b] for b in LOWER_BODY]
        assert np.allclose(c.ref_pos[:, lower], lo.body_pos[:n, lower], atol=1e-5)
        # upper body: the upper clip's joint angles
        dof_up = c.directive.field("dof")
        from mhc_core.skeleton import dof_ids
        ids = dof_ids([b for b in UPPER_BODY if b != "pelvis"])
        assert np.allclose(dof_up[:, ids], up.dof[:n, ids], atol=1e-5)


def test_catchup_starts_out_of_sync_or_fallen_with_two_segments(lib):
    cases = S.build("catchup", lib, episodes=40, seed=0)
    fallen = [c for c in cases if c.group == "fallen"]
    assert 4 <= len(fallen) <= 24  # ~30% of 40
    for c in cases:
        q, v = c.init
        assert q.shape == (38,) and v.shape == (37,)
        assert np.allclose(q[:2], c.directive.qpos[0, :2])  # at the directive's start, not in its pose
        assert np.abs(q[7:] - c.directive.qpos[0, 7:]).max() > 1e-3
        assert c.directive.label.count("+") == 1 and 2 <= c.length <= 2 * S.CATCHUP_SEGMENT[1]
    assert all(c.init[0][2] < 0.6 for c in fallen)


def test_heldout_is_retimed_and_reproducible(lib):
    a = S.build("heldout", lib, episodes=12, seed=0)
    b = S.build("heldout", lib, episodes=12, seed=0)
    c = S.build("heldout", lib, episodes=12, seed=1)
    assert [x.name for x in a] == [x.name for x in b]
    for x, y in zip(a, b):
        assert np.array_equal(x.ref_pos, y.ref_pos) and np.array_equal(x.directive.values, y.directive.values)
    assert [x.name for x in a] != [x.name for x in c]
    groups = {x.group for x in a}
    assert groups == {"single", "paired"}
    for x in a:
        s = x.info["speed"]
        assert 0.1 <= abs(s - 1) <= 0.2
        clip = lib.clip(x.info["clip"])
        if x.group == "single":  # a retimed clip has about duration / speed frames
            assert abs(x.length - clip.duration * 30 / s) <= 2


def test_suites_are_seeded_and_independent(lib):
    for suite in ("catchup", "combine", "complete-joints"):
        a, b = S.build(suite, lib, 6, seed=5), S.build(suite, lib, 6, seed=5)
        assert [c.name for c in a] == [c.name for c in b]
        assert all(np.array_equal(x.directive.mask, y.directive.mask) for x, y in zip(a, b))
        if a[0].init is not None:
            assert all(np.array_equal(x.init[0], y.init[0]) for x, y in zip(a, b))
    assert [c.name for c in S.build("combine", lib, 6, seed=5)] != [c.name for c in S.build("combine", lib, 6, seed=6)]


def test_bad_arguments(lib):
    with pytest.raises(KeyError, match="unknown suite"):
        S.build("nope", lib)
    with pytest.raises(ValueError, match="at least 1"):
        S.build("imitation", lib, episodes=0)
