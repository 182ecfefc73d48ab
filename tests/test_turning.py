import dataclasses

import numpy as np
import pytest

from mhc_core import rotations as R
from mhc_core.directives.builders import clip, combine, idle, joystick
from mhc_core.directives.directive import DirectiveError
from mhc_core.directives.layout import LAYOUT
from mhc_core.directives.turning import commanded_heading, limit_turn

SL = LAYOUT.slices


def _headings(d):
    rot = d.values[:, SL["root_rot"]]
    return np.arctan2(rot[:, 1], rot[:, 0])


def test_a_joystick_heading_is_reached_at_the_rate_and_held():
    d = joystick(1.0, 2.5, seconds=3)
    limited = limit_turn(d, heading_now=-0.5, rate=3.0)  # 3 rad to turn: 30 steps of 0.1 rad
    h = np.unwrap(_headings(limited))
    steps = np.diff(np.concatenate([[-0.5], h]))
    assert np.allclose(steps[:30], 0.1, atol=1e-5) and np.allclose(steps[30:], 0, atol=1e-5)
    assert np.allclose(R.wrap_angle(h[30:] - 2.5), 0, atol=1e-5)
    # the other way round the short way: from 3.0 to -2.5 is +0.78 rad, not -5.5
    back = np.unwrap(_headings(limit_turn(joystick(0.0, -2.5, seconds=1), 3.0, rate=3.0)))
    assert back[0] == pytest.approx(3.1, abs=1e-5) and back[-1] == pytest.approx(3.0 + 2 * np.pi - 5.5, abs=1e-5)
    # the velocity turns with the heading: forward along each step's heading, at the same speed
    v = limited.values[:, SL["root_linvel"]]
    assert np.allclose(np.arctan2(v[:, 1], v[:, 0]), _headings(limited), atol=1e-5)
    assert np.allclose(np.linalg.norm(v[:, :2], axis=1), 1.0, atol=1e-6)
    assert limited.label == d.label and np.array_equal(limited.mask, d.mask)


def test_a_strafe_keeps_its_direction_relative_to_the_heading():
    d = joystick(0.8, 1.0, direction=1.0 + np.pi / 2, seconds=2)
    limited = limit_turn(d, heading_now=0.0, rate=2.0)
    v = limited.values[:, SL["root_linvel"]]
    rel = R.wrap_angle(np.arctan2(v[:, 1], v[:, 0]) - _headings(limited))
    assert np.allclose(rel, np.pi / 2, atol=1e-5)


def test_what_has_no_commanded_heading_comes_back_unchanged():
    walk = clip("WalkForward01")
    assert commanded_heading(walk) is None and limit_turn(walk, 2.0) is walk
    assert commanded_heading(idle(2)) is None  # no root orientation given
    near = joystick(0.5, 0.3, seconds=1)
    assert limit_turn(near, 0.3) is near  # already facing it
    for axis in ([0.0, 1.0, 0.0], [1.0, 0.0, 0.0]):  # pitched or rolled: not a heading alone
        values = near.values.copy()
        values[:, SL["root_rot"]] = R.quat_to_6d(R.axis_angle_to_quat(np.array(axis), 0.2))
        tilted = dataclasses.replace(near, values=values)
        assert commanded_heading(tilted) is None and limit_turn(tilted, 2.0) is tilted


def test_a_combination_turns_its_joystick_part_from_the_step_it_plays_on():
    d = combine(clip("Atk_SlashRight"), joystick(0.6, np.pi / 2, seconds=3))
    assert commanded_heading(d) == pytest.approx(np.pi / 2)
    limited = limit_turn(d, 0.0, rate=3.0, from_step=10)
    assert np.array_equal(limited.values[:10], d.values[:10])
    assert _headings(limited)[10] == pytest.approx(0.1) and limited.parts == d.parts
    upper = ~LAYOUT.channel_mask("root")
    assert np.array_equal(limited.values[:, upper], d.values[:, upper])  # only the root channels change


def test_a_bad_rate_is_a_clear_error():
    with pytest.raises(DirectiveError, match="'rate'"):
        limit_turn(joystick(1.0, 1.0), 0.0, rate=float("nan"))
