import numpy as np
import pytest

from mhc_core.directives.builders import REGISTRY, clip, combine, idle, joystick
from mhc_core.directives.directive import DirectiveError
from mhc_core.directives.layout import LAYOUT
from mhc_core.executor import MHCExecutor, Trajectory
from mhc_core.sim.env import EnvConfig
from mhc_core.training.checkpoint import save_policy
from mhc_core.training.networks import ActorCritic, NetworkConfig


@pytest.fixture(scope="module")
def policy_file(tmp_path_factory):
    """An untrained policy: the executor's mechanics do not depend on how well it tracks."""
    cfg = EnvConfig()
    path = tmp_path_factory.mktemp("policy") / "policy.pt"
    torch_model = ActorCritic(cfg.obs_size, 31, NetworkConfig(encoder=(32,), actor=(32,), critic=(32,)))
    save_policy(torch_model, cfg, path)
    return path


@pytest.fixture
def ex(policy_file):
    e = MHCExecutor(policy_file, n=1, seed=3)
    yield e
    e.close()


def test_reset_places_the_humanoid(ex):
    s = ex.reset(position=(1.0, -2.0), heading=0.7)
    assert np.allclose(s.root_pos[:2], [1.0, -2.0]) and s.heading == pytest.approx(0.7)
    assert s.time == 0.0 and not s.fallen
    assert ex.reset(pose="fallen").fallen


def test_execute_advances_time_and_records(ex):
    ex.reset()
    r = ex.execute(joystick(0.5, heading=0.0), 1.0)
    assert r.state.time == pytest.approx(1.0)
    tr = ex.trajectories[0]
    assert len(tr.qpos) == 31 and tr.labels[-1].startswith("joystick")


def test_same_directive_object_continues_new_one_restarts(ex):
    ex.reset()
    d = clip("Atk_SlashRight")
    ex.execute(d, 0.5)
    assert ex.env.t[0] == 15
    ex.execute(d, 0.5)
    assert ex.env.t[0] == 30
    ex.execute(clip("Atk_SlashRight"), 0.1)
    assert ex.env.t[0] == 3


def test_clip_is_anchored_at_the_humanoid(ex):
    s = ex.reset(position=(4.0, 1.0), heading=2.0)
    ex.execute(clip("WalkForward01"), 1 / 30)
    start = ex.env.values[0, 0, LAYOUT.slices["root_xy"]]
    assert np.allclose(start, s.root_pos[:2], atol=1e-4)
    r6 = ex.env.values[0, 0, LAYOUT.slices["root_rot"]]
    assert np.arctan2(r6[1], r6[0]) == pytest.approx(s.heading, abs=1e-3)


def test_clip_finished_event(ex):
    ex.reset()
    short = clip("Atk_SlashRight", start=1.5)
    r = ex.execute(short, short.duration + 0.2)
    assert "clip_finished" in r.events


def test_events_match_the_fallen_flag(ex):
    ex.reset()
    seen_fallen = False
    for _ in range(30):
        r = ex.execute(idle(), 0.1)
        if "fallen" in r.events:
            assert r.state.fallen or seen_fallen is False
            seen_fallen = True
        if r.state.fallen:
            assert seen_fallen, "fell without a 'fallen' event"


def test_seeded_runs_are_identical(policy_file):
    def run():
        e = MHCExecutor(policy_file, n=1, seed=11)
        e.reset(pose="fallen")
        e.execute(combine(clip("Atk_SlashRight"), joystick(0.5, 0.3)), 1.0)
        q = np.array(e.trajectories[0].qpos)
        e.close()
        return q

    assert np.array_equal(run(), run())


def test_batched_execution_is_independent(policy_file):
    e = MHCExecutor(policy_file, n=3, seed=0)
    e.reset_batch(positions=[(0, 0), (5, 0), (0, 5)], headings=[0, 1, 2])
    out = e.execute_batch([joystick(0.5, 0.0), idle(), clip("Atk_SlashRight")], 0.5)
    assert [o.state.time for o in out] == [pytest.approx(0.5)] * 3
    assert np.allclose(out[1].state.root_pos[:2], [5, 0], atol=0.5)
    with pytest.raises(ValueError, match="needs 3 directives"):
        e.execute_batch([idle()], 0.1)
    e.close()


def test_trajectory_saves_plots_and_renders(ex, tmp_path):
    from mhc_core.render import RenderConfig, plot_topdown, render_trajectory

    ex.reset()
    ex.execute(joystick(1.0, heading=0.0), 0.3)
    tr = ex.trajectories[0]
    back = Trajectory.load(tr.save(tmp_path / "t.npz"))
    assert np.array_equal(np.array(back.qpos), np.array(tr.qpos)) and back.labels == tr.labels
    assert plot_topdown([tr], tmp_path / "top.png", goals=[(2, 0)]).stat().st_size > 1000
    video = render_trajectory(ex.env.model, tr, tmp_path / "t.mp4", RenderConfig(width=160, height=120))
    assert video.stat().st_size > 1000


def test_builders_validate_their_input():
    with pytest.raises(DirectiveError, match="'velocity'.*outside"):
        joystick(velocity=40.0)
    with pytest.raises(DirectiveError, match="'heading' must be finite"):
        joystick(heading=float("nan"))
    with pytest.raises(DirectiveError, match="unknown clip 'Atk_Nope'"):
        clip("Atk_Nope")
    with pytest.raises(DirectiveError, match="'upper' must be a directive"):
        combine("slash", joystick())
    assert set(REGISTRY) >= {"clip", "joystick", "idle", "combine"}


def test_run_directive_cli_writes_numbers_and_pictures(policy_file, tmp_path):
    import json

    from click.testing import CliRunner

    from mhc_core.cli import main

    spec = "combine: {upper: {clip: {name: Atk_SlashRight}}, lower: {joystick: {velocity: 0.5, heading: 0.3}}}"
    r = CliRunner().invoke(main, ["run-directive", spec, "--seconds", "0.5", "--out", str(tmp_path),
                                  "--checkpoint", str(policy_file), "--no-video"])
    assert r.exit_code == 0, r.output
    m = json.loads((tmp_path / "metrics.json").read_text())
    assert m["seconds"] == pytest.approx(0.5) and "root_velocity_error_m_s" in m and "heading_error_rad" in m
    assert (tmp_path / "path.png").is_file() and (tmp_path / "trajectory.npz").is_file()
    bad = CliRunner().invoke(main, ["run-directive", "joystick: {speed: 1}", "--out", str(tmp_path),
                                    "--checkpoint", str(policy_file)])
    assert bad.exit_code != 0 and "unknown argument(s) ['speed']" in bad.output


def test_combine_keeps_each_parts_channels():
    from mhc_core.skeleton import LOWER_BODY

    up, lo = clip("Atk_SlashRight"), joystick(0.5, 0.2)
    c = combine(up, lo)
    root = LAYOUT.channel_mask("root")
    assert np.array_equal(c.mask & root, lo.mask & root)  # the root comes from the lower part only
    hand = LAYOUT.body_mask(("right_hand",), ("dof", "local_pos"))
    n = up.length  # combine holds the shorter part's last step to the longer part's length
    assert (c.mask & hand).any() and np.allclose(c.values[:n, hand & c.mask], up.values[:, hand & c.mask])
    legs = LAYOUT.body_mask(LOWER_BODY)
    assert not (c.mask & legs & ~root).any()  # the joystick gives no leg channels
    assert not c.mask[LAYOUT.slices["global_pos"]].any()


def test_combination_with_an_updated_joystick_part_keeps_playing_its_clip(ex):
    ex.reset()
    slash = clip("Atk_SlashRight")
    ex.execute(combine(slash, joystick(0.5, 0.0)), 0.5)
    ex.execute(combine(slash, joystick(0.5, 0.2)), 0.5)  # new heading, same clip object
    assert ex.env.t[0] == 30
    ex.execute(combine(clip("Atk_SlashRight"), joystick(0.5, 0.2)), 0.1)  # a new clip restarts
    assert ex.env.t[0] == 3


def test_clip_finished_fires_when_the_clip_part_of_a_combination_ends(ex):
    ex.reset()
    slash = clip("Atk_SlashRight", start=1.5)
    walk_and_slash = combine(slash, joystick(0.5, 0.0, seconds=10.0))
    assert walk_and_slash.length == joystick(0.5, 0.0, seconds=10.0).length
    assert walk_and_slash.playing_length == slash.length
    assert "clip_finished" not in ex.execute(walk_and_slash, slash.duration - 0.2).events
    assert "clip_finished" in ex.execute(walk_and_slash, 0.4).events
    assert joystick(0.5, 0.0, seconds=2.0).playing_length == 60


def _directive_headings(e, n):
    rot = e.env.values[0, :n, LAYOUT.slices["root_rot"]]
    return np.arctan2(rot[:, 1], rot[:, 0])


def test_the_executor_turns_a_joystick_heading_at_its_turn_rate(policy_file):
    limited, at_once = MHCExecutor(policy_file, n=1, seed=3, turn_rate=2.0), MHCExecutor(policy_file, n=1, seed=3, turn_rate=None)
    for e in (limited, at_once):
        e.reset(heading=0.0)
        e.execute(joystick(0.0, np.pi / 2), 1 / 30)
    h = _directive_headings(limited, 40)
    assert h[0] == pytest.approx(2.0 / 30, abs=1e-4) and (np.diff(h[:23]) > 0).all()
    assert np.allclose(h[24:], np.pi / 2, atol=1e-5)  # pi/2 at 2 rad/s: 0.79 s, 24 steps
    assert np.allclose(_directive_headings(at_once, 40), np.pi / 2, atol=1e-5)
    # on the ground the pelvis's heading is no heading to turn from: the command as it is
    limited.reset(pose="fallen")
    limited.execute(joystick(0.0, np.pi / 2), 1 / 30)
    assert np.allclose(_directive_headings(limited, 40), np.pi / 2, atol=1e-5)
    for e in (limited, at_once):
        e.close()


@pytest.mark.parametrize("mask", ["keypoints", "sparse_keypoints"])
def test_a_clip_masked_without_its_root_is_anchored_like_the_whole_clip(mask):
    """A clip's directive without root channels still starts at the humanoid and faces its way: the
    executor anchors it by the clip's own first pose (its qpos), not by the zeros the mask leaves."""
    from mhc_core.directives.builders import clip
    from mhc_core.directives.episodes import origin
    from mhc_core.directives.layout import LAYOUT

    full, masked = clip("Atk_SlashLeft", start=0.5), clip("Atk_SlashLeft", start=0.5, mask=mask)
    (xy_f, yaw_f), (xy_m, yaw_m) = origin(full), origin(masked)
    np.testing.assert_allclose(xy_m, xy_f, atol=1e-5)
    assert yaw_m == pytest.approx(yaw_f, abs=1e-5) and abs(yaw_f) > 0.1  # the clip does not face +x
    ex = MHCExecutor(n=2, seed=0)
    ex.reset_batch(positions=[(1.0, -2.0)] * 2, headings=[0.7] * 2)
    ex._start(0, full)
    ex._start(1, masked)
    g = LAYOUT.slices["global_pos"]
    given = masked.mask[g]
    np.testing.assert_allclose(ex.env.values[1, :masked.length, g][:, given], ex.env.values[0, :full.length, g][:, given],
                               atol=1e-5)
    ex.close()
