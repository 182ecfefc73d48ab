import numpy as np
import pytest

from mhc_core.directives import LAYOUT, Directive, DirectiveError
from mhc_core.directives.directive import from_features
from mhc_core.directives.episodes import ClipDirectives, EpisodeConfig, sample_episode_directive
from mhc_core.directives.masks import PRESETS, drop_joints, preset


def test_layout_has_the_four_channels():
    assert LAYOUT.size == 15 + 78 + 31 + 31 + 51 + 51
    full = preset("full")
    assert full.all()
    proprio = preset("proprio")
    assert proprio[LAYOUT.slices["dof"]].all() and not proprio[LAYOUT.slices["global_pos"]].any()
    assert not preset("root")[LAYOUT.slices["root_xy"]].any()  # the joystick gives no absolute position
    assert preset("keypoints").sum() == 51
    assert preset("vr").sum() == 9  # head and both hands


def test_joint_level_masking_drops_a_fraction_of_bodies(rng):
    m = drop_joints(preset("keypoints"), 0.5, rng)
    assert m.sum() == 51 - 3 * round(0.5 * 17)
    kept = m[LAYOUT.slices["global_pos"]].reshape(17, 3)
    assert np.all(kept.all(1) | ~kept.any(1))  # a body is dropped whole
    with pytest.raises(ValueError, match="fraction"):
        drop_joints(preset("full"), 1.5, rng)


def test_directive_validation_errors(lib):
    d = from_features(lib.features[0], label="x")
    with pytest.raises(DirectiveError, match=r"shape \(L, 257\)"):
        Directive(d.values[:, :100], d.mask)
    with pytest.raises(DirectiveError, match=r"mask must have shape"):
        Directive(d.values, d.mask[:10])
    with pytest.raises(DirectiveError, match="boolean"):
        Directive(d.values, d.mask.astype(float))
    bad = d.values.copy()
    bad[5, LAYOUT.slices["global_pos"].start + 3 * 2 + 1] = np.nan
    with pytest.raises(DirectiveError, match=r"step 5, field global_pos\[head\]\.y"):
        Directive(bad, d.mask)
    # NaN under the mask is ignored and zeroed
    ok = Directive(bad, preset("proprio"))
    assert np.isfinite(ok.values).all() and not ok.values[:, LAYOUT.slices["global_pos"]].any()
    with pytest.raises(KeyError, match="unknown mask preset"):
        preset("everything")


def test_episode_directives_follow_section_4_1(lib, rng):
    src = ClipDirectives(lib)
    cfg = EpisodeConfig()
    seen = set()
    for _ in range(10):
        d = sample_episode_directive(src, rng, cfg)
        assert d.length == 300 and d.qpos.shape == (300, 38)
        assert any(np.array_equal(d.mask & PRESETS[p], d.mask) for p in PRESETS)
        seen.add(d.label)
        root = d.qpos[:, :2]
        assert np.linalg.norm(np.diff(root, axis=0), axis=1).max() < 0.3  # segments are placed end to start
    assert len(seen) > 3


def test_episode_sampling_is_seeded(lib):
    src = ClipDirectives(lib)
    a = sample_episode_directive(src, np.random.default_rng(5), EpisodeConfig())
    b = sample_episode_directive(src, np.random.default_rng(5), EpisodeConfig())
    assert np.array_equal(a.values, b.values) and np.array_equal(a.mask, b.mask)


def test_joystick_upper_preset_is_what_combine_of_a_clip_and_a_joystick_gives():
    from mhc_core.directives.builders import clip, combine, joystick
    from mhc_core.directives.masks import preset

    d = combine(clip("Atk_SlashRight"), joystick(1.0, 0.5))
    assert (d.mask == preset("joystick_upper")).all()


def test_sword_arm_clip_gives_the_sword_arm_alone_and_combines_to_joystick_sword_arm():
    from mhc_core.directives.builders import clip, combine, joystick
    from mhc_core.directives.layout import LAYOUT
    from mhc_core.directives.masks import preset
    from mhc_core.skeleton import BODY_GROUPS, BODY_NAMES

    arm = clip("Standoff_Swing", mask="sword_arm")
    for body in BODY_NAMES:
        given = (arm.mask & LAYOUT.body_mask((body,))).any()
        assert given == (body in BODY_GROUPS["upper_right"]), body
    assert not (arm.mask & LAYOUT.channel_mask("root")).any()
    d = combine(arm, joystick(0.6, 3.0, height=0.55, direction=0.1))
    assert (d.mask == preset("joystick_sword_arm")).all()
    assert (d.mask & ~preset("joystick_upper")).sum() == 0  # a part of what the whole upper body gives


def test_bank_draw_is_place_then_with_mask_without_the_directive_objects(lib):
    from mhc_core.directives.episodes import ClipDirectives, DirectiveBank, EpisodeConfig, place, sample_mask
    from mhc_core.directives.layout import LAYOUT

    cfg = EpisodeConfig()
    bank = DirectiveBank(ClipDirectives(lib), cfg, np.random.default_rng(0), size=4)
    for seed in range(6):
        start = bank.draw(np.random.default_rng(seed), cfg)
        rng = np.random.default_rng(seed)  # the same draws, the slow way
        d = bank.items[int(rng.integers(len(bank.items)))]
        yaw = rng.uniform(-np.pi, np.pi)
        mask, label = sample_mask(rng, cfg)
        ref = place(d, yaw, d.values[0, LAYOUT.slices["root_xy"]]).with_mask(mask, label=label)
        assert np.array_equal(start.values, ref.values) and start.values.dtype == ref.values.dtype
        assert np.array_equal(start.mask, ref.mask) and start.label == ref.label
        # numpy's vectorised sin/cos may differ in the last bit from its one-element path
        assert np.allclose(start.qpos0, ref.qpos[0], rtol=0, atol=1e-12)
        assert np.allclose(start.qvel0, ref.qvel[0], rtol=0, atol=1e-12)


def test_clip_weight_scale_multiplies_the_named_clips_weights(lib, tmp_path):
    from mhc_core import config as config_io
    from mhc_core.directives.episodes import scaled_weights
    from mhc_core.motion.library import UnknownClipError
    from mhc_core.training.config import TrainConfig

    i = lib.index("RunForward")
    w = scaled_weights(lib, {"RunForward": 3.0})
    assert w.sum() == pytest.approx(1.0)
    others = np.arange(len(lib.names)) != i
    # the named clip's weight relative to every other clip's triples; the others keep their ratios
    assert w[i] / w[others].sum() == pytest.approx(3 * lib.weights[i] / lib.weights[others].sum())
    assert np.allclose(w[others] / w[others].sum(), lib.weights[others] / lib.weights[others].sum())
    assert np.array_equal(scaled_weights(lib, None), lib.weights / lib.weights.sum())
    with pytest.raises(UnknownClipError, match="env.clip_weight_scale: unknown clip 'RunFast'"):
        scaled_weights(lib, {"RunFast": 2.0})
    with pytest.raises(ValueError, match="RunForward.*>= 0"):
        scaled_weights(lib, {"RunForward": -1.0})
    # sampling follows the scaled weights: a clip scaled to 0 is never drawn
    src = ClipDirectives(lib, {name: 0.0 for name in lib.names if "Run" not in name})
    labels = {src.segment(np.random.default_rng(s), EpisodeConfig(mplus_prob=0.0), 30).label for s in range(20)}
    assert labels and all("Run" in label for label in labels)
    # as configuration: a YAML mapping, type-checked with the file and line
    good = tmp_path / "good.yaml"
    good.write_text("env:\n  clip_weight_scale: {RunForward: 3}\n")
    assert config_io.load(TrainConfig, good).env.clip_weight_scale == {"RunForward": 3.0}
    bad = tmp_path / "bad.yaml"
    bad.write_text("env:\n  n_envs: 4\n  clip_weight_scale: {RunForward: fast}\n")
    with pytest.raises(config_io.ConfigError, match=r"bad.yaml.*env.clip_weight_scale.*expected a number"):
        config_io.load(TrainConfig, bad)


def test_segments_start_anywhere_leaving_min_frames_when_asked():
    from mhc_core.directives.episodes import segment_span

    rng = np.random.default_rng(0)
    fit = [segment_span(rng, 100, 150) for _ in range(50)]
    assert set(fit) == {(0, 100)}  # the clip is no longer than the segment: all of it
    spans = [segment_span(rng, 100, 150, any_start_min_frames=30) for _ in range(400)]
    starts = {a for a, _ in spans}
    assert min(starts) == 0 and max(starts) == 70 and all(b == 100 for _, b in spans)
    spans = [segment_span(rng, 100, 20, any_start_min_frames=30) for _ in range(400)]
    assert max(a for a, _ in spans) == 70 and all(b - a == 20 for a, b in spans)
    assert {segment_span(rng, 10, 150, any_start_min_frames=30) for _ in range(20)} == {(0, 10)}


def test_segments_start_from_a_frame_when_asked():
    from mhc_core.directives.episodes import EpisodeConfig, segment_span

    rng = np.random.default_rng(0)
    starts = {segment_span(rng, 181, 240, any_start_min_frames=86, any_start_from=70)[0] for _ in range(400)}
    assert min(starts) == 70 and max(starts) == 95
    # a clip too short for both starts where it still leaves the frames
    assert {segment_span(rng, 100, 240, any_start_min_frames=50, any_start_from=70) for _ in range(20)} == {(50, 100)}
    with pytest.raises(ValueError, match="any_start_min_frames"):
        EpisodeConfig(any_start_from=70)
    with pytest.raises(ValueError, match="any_start_from"):
        EpisodeConfig(any_start_from=-1, any_start_min_frames=10)


def test_one_segment_prob_makes_that_share_of_episodes_one_segment(lib):
    from mhc_core.directives.episodes import sample_segments

    src = ClipDirectives(lib)

    def one_segment_share(cfg, n=200):
        return np.mean([len(sample_segments(src, np.random.default_rng(s), cfg)) == 1 for s in range(n)])

    assert one_segment_share(EpisodeConfig(mplus_prob=0.0)) < 0.05  # 300 steps of 120-240-frame segments
    assert 0.2 < one_segment_share(EpisodeConfig(mplus_prob=0.0, one_segment_prob=0.3)) < 0.4
    assert one_segment_share(EpisodeConfig(mplus_prob=0.0, one_segment_prob=1.0), 20) == 1.0
    with pytest.raises(ValueError, match="one_segment_prob must be in"):
        EpisodeConfig(one_segment_prob=1.5)


def test_a_directive_knows_the_clip_frame_it_starts_at_where_it_has_one():
    from mhc_core.directives.builders import clip, joystick

    assert clip("Atk_SlashLeft").first_frame == 0
    assert clip("Atk_SlashLeft", start=5 / 30).first_frame == 5
    assert clip("Atk_SlashLeft", start=5 / 30).slice(3, 10).first_frame == 8
    assert clip("Atk_SlashLeft", speed=0.5).first_frame == -1  # resampled: no clip frame per step
    assert joystick(0.5).first_frame == -1 and joystick(0.5).slice(2, 9).first_frame == -1
