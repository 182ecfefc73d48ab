"""Directive builders for VR, video keypoints, text-to-motion and the gamepad (mhc_core.directives.modalities)."""
import json
import math
import re
import sys
from pathlib import Path

import numpy as np
import pytest

from mhc_core.directives import LAYOUT, DirectiveError
from mhc_core.directives.episodes import place
from mhc_core.directives.masks import preset
from mhc_core.directives.modalities import (COCO17, H36M17, JOINT_ORDERS, MHC17, SMPL22, directive_heading,
                                            gamepad_to_joystick, joystick_from_gamepad, keypoints, kinematic_motion,
                                            load_vr_stream, synthesize_humanml3d, synthesize_keypoints,
                                            synthesize_vr_stream, vr, vr_stream)
from mhc_core.directives.modalities import _common as C
from mhc_core.skeleton import BODY_INDEX, BODY_NAMES

WALK = "WalkForward01"
DOCS = Path(__file__).resolve().parents[1] / "docs" / "directives.md"
UNMAPPED = {"h36m17": {"sword", "shield"}, "coco17": {"torso", "sword", "shield"}, "mhc17": set(),
            "smpl22": {"sword", "shield"}}


def bodies_of(d):
    """The bodies whose three global_pos dims are in the mask (and no partial ones)."""
    m = d.mask[LAYOUT.slices["global_pos"]].reshape(17, 3)
    assert np.all(m.all(1) | ~m.any(1))
    return {BODY_NAMES[i] for i in np.flatnonzero(m.all(1))}


def gpos(d):
    return d.field("global_pos").reshape(d.length, 17, 3)


def errors(d, ref):
    """Per-body max distance (m) between a directive's global positions and reference (T, 17, 3)."""
    g = gpos(d)
    e = np.linalg.norm(g - ref[:len(g)], axis=-1).max(0)
    return {b: float(e[BODY_INDEX[b]]) for b in bodies_of(d)}


def canonical(body_pos):
    yaw, pivot = C.planar_frame(body_pos, BODY_NAMES)
    return C.ground(C.apply_planar(body_pos, yaw, pivot), BODY_NAMES)


@pytest.fixture(scope="module")
def walk(lib):
    return lib.features[lib.index(WALK)]


# -- tables -----------------------------------------------------------------------------------
@pytest.mark.parametrize("order", [H36M17, COCO17, MHC17, SMPL22], ids=lambda o: o.name)
def test_mapping_tables_are_complete_and_sided(order):
    assert len(set(order.joints)) == len(order.joints) == (22 if order is SMPL22 else 17)
    assert set(order.bodies) <= set(BODY_NAMES)
    assert set(BODY_NAMES) - set(order.bodies) == UNMAPPED[order.name]
    for body, ids in order.bodies.items():
        assert ids and all(0 <= j < len(order.joints) for j in ids)
        for side, other in (("left", "right"), ("right", "left")):
            if body.startswith(side):  # a left body never takes a right joint
                assert all(not order.joints[j].startswith(other) for j in ids), (body, ids)
    used = {order.joints[j] for ids in order.bodies.values() for j in ids}
    assert set(order.synth) == set(order.joints) - used  # the generator covers the rest
    assert set(order.approximate) <= set(order.bodies)


def test_docs_mapping_table_matches_the_code():
    rows = {}
    for line in DOCS.read_text().splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 4 and cells[0] in BODY_NAMES:
            rows[cells[0]] = cells[1:]
    assert set(rows) == set(BODY_NAMES)

    def cell(order, body):
        if body not in order.bodies:
            return "—"
        names = [order.joints[j] for j in order.bodies[body]]
        text = names[0] if len(names) == 1 else f"mean({', '.join(names)})"
        return text + (" ≈" if body in order.approximate else "")

    for body, cells in rows.items():
        assert cells == [cell(H36M17, body), cell(COCO17, body), cell(SMPL22, body)], body
    for order in (H36M17, COCO17, SMPL22):  # the documented index lists
        listed = ", ".join(f"{i} {j}" for i, j in enumerate(order.joints))
        assert listed in re.sub(r"\s+", " ", DOCS.read_text()), order.name


def test_constants_match_the_skeleton_and_data(lib):
    o = lib.offsets
    thigh, shin = (np.linalg.norm(o[BODY_INDEX[b]]) for b in ("left_shin", "left_foot"))
    assert abs(thigh + shin - C.LEG_LENGTH) < 1e-3
    lowest = [f.body_pos[:, [BODY_INDEX["left_foot"], BODY_INDEX["right_foot"]], 2].min() for f in lib.features]
    assert abs(np.median(lowest) - C.ANKLE_HEIGHT) < 0.005
    for R in C.UP_AXES.values():
        assert np.allclose(R @ R.T, np.eye(3)) and np.isclose(np.linalg.det(R), 1.0)


# -- keypoints --------------------------------------------------------------------------------
@pytest.mark.parametrize("order,units,up", [("h36m17", "m", "z"), ("coco17", "mm", "y"), ("mhc17", "m", "-y")])
def test_keypoints_round_trip_in_the_world_frame(walk, order, units, up):
    k = synthesize_keypoints(WALK, order=order, occlude=("left_hand",), units=units, up_axis=up)
    d = keypoints(*k, units=units, up_axis=up, frame="world")
    assert d.fps == 30.0 and d.length == walk.n_frames and d.frame == "world"
    assert bodies_of(d) == set(JOINT_ORDERS[order].bodies) - {"left_hand"}  # occluded half the clip
    assert not d.mask[~LAYOUT.field_mask("global_pos")].any()
    err = errors(d, walk.body_pos)
    for body, e in err.items():
        assert e < (0.04 if body in JOINT_ORDERS[order].approximate else 0.01), (body, e)


def test_keypoints_humanoid_frame_starts_where_the_executor_anchors_it(walk):
    d = keypoints(*synthesize_keypoints(WALK, occlude=()))
    assert d.frame == "humanoid"
    g = gpos(d)
    assert np.allclose(g[0, BODY_INDEX["pelvis"], :2], 0.0, atol=1e-6)
    feet = g[:, [BODY_INDEX["left_foot"], BODY_INDEX["right_foot"]], 2]
    assert abs(feet.min() - C.ANKLE_HEIGHT) < 1e-6
    # rigid: pairwise distances as in the clip
    ref = walk.body_pos
    assert np.allclose(np.linalg.norm(g[:, 0] - g[:, 13], axis=-1), np.linalg.norm(ref[:, 0] - ref[:, 13], axis=-1),
                       atol=1e-4)
    # the executor's anchoring (executor._start): yaw from the masked (zero) root_rot is 0
    r = d.values[0, LAYOUT.slices["root_rot"]]
    yaw_clip = math.atan2(r[1], r[0])
    yaw_now, at = 1.2, np.array([3.0, -2.0])
    placed = gpos(place(d, yaw_now - yaw_clip, at))
    assert np.allclose(placed[0, BODY_INDEX["pelvis"], :2], at, atol=1e-5)
    across = placed[:15, BODY_INDEX["left_thigh"]] - placed[:15, BODY_INDEX["right_thigh"]]
    across += placed[:15, BODY_INDEX["left_upper_arm"]] - placed[:15, BODY_INDEX["right_upper_arm"]]
    a = across.mean(0)
    assert abs(math.remainder(math.atan2(-a[0], a[1]) - yaw_now, 2 * math.pi)) < 1e-3


def test_occlusion_masks_or_fills_per_body(walk):
    T = walk.n_frames
    # hidden 10% of the frames in one stretch (0.9 s): kept, filled linearly between the gap's ends
    k = synthesize_keypoints(WALK, occlude=("left_hand", "right_foot"), occluded_fraction=0.1)
    d = keypoints(*k, frame="world")
    assert {"left_hand", "right_foot"} <= bodies_of(d)
    hidden = np.flatnonzero(~k.visible[:, H36M17.bodies["left_hand"][0]])
    a, b = hidden[0] - 1, hidden[-1] + 1
    g = gpos(d)[:, BODY_INDEX["left_hand"]]
    w = ((hidden - a) / (b - a))[:, None]
    assert np.allclose(g[hidden], (1 - w) * g[a] + w * g[b], atol=1e-5)
    assert np.abs(g[:a + 1] - walk.body_pos[:a + 1, BODY_INDEX["left_hand"]]).max() < 1e-5
    # the same stretch is masked once it is longer than max_gap, or the fraction over max_occluded
    assert "left_hand" not in bodies_of(keypoints(*k, frame="world", max_gap=0.5))
    assert "left_hand" not in bodies_of(keypoints(*k, frame="world", max_occluded=0.05))
    # scattered dropout under the threshold: everything kept, close to the truth
    k = synthesize_keypoints(WALK, occlude=(), dropout=0.05, seed=3)
    assert (~k.visible).sum() > 0.04 * k.visible.size
    d = keypoints(*k, frame="world")
    assert bodies_of(d) == set(H36M17.bodies)
    assert max(errors(d, walk.body_pos).values()) < 0.05
    # a body of two joints (COCO's pelvis) is visible only where both are
    k = synthesize_keypoints(WALK, order="coco17", occlude=("right_thigh",), occluded_fraction=0.5)
    assert not {"pelvis", "right_thigh"} & bodies_of(keypoints(*k, frame="world"))
    with pytest.raises(DirectiveError, match="every h36m17 body is occluded"):
        keypoints(*synthesize_keypoints(WALK, occlude=tuple(H36M17.bodies), occluded_fraction=1.0))
    assert T == len(k.positions)


def test_keypoints_unit_and_axis_errors(walk):
    k = synthesize_keypoints(WALK, occlude=())
    with pytest.raises(DirectiveError, match=r"'positions'.*millimetres.*units='mm'"):
        keypoints(k.positions * 1000.0, k.visible)
    with pytest.raises(DirectiveError, match=r"'positions'.*units='m'"):
        keypoints(k.positions, k.visible, units="mm")
    with pytest.raises(DirectiveError, match=r"'positions' spans .* m per frame"):
        keypoints(k.positions * 5.0, k.visible)
    with pytest.raises(DirectiveError, match=r"argument 'units' must be one of"):
        keypoints(k.positions, k.visible, units="cm")
    with pytest.raises(DirectiveError, match=r"argument 'up_axis' must be one of"):
        keypoints(k.positions, k.visible, up_axis="x")
    with pytest.raises(DirectiveError, match=r"argument 'joint_order' must be one of"):
        keypoints(k.positions, k.visible, joint_order="openpose25")
    # the conventions themselves: y up; a camera's y down and x to the person's right when facing it
    ky = synthesize_keypoints(WALK, occlude=(), up_axis="y")
    kc = synthesize_keypoints(WALK, occlude=(), up_axis="-y")
    head, foot = H36M17.index("thorax"), H36M17.index("left_ankle")
    assert ky.positions[0, head, 1] > ky.positions[0, foot, 1] + 0.8
    assert kc.positions[0, head, 1] < kc.positions[0, foot, 1] - 0.8
    lhip, rhip = H36M17.index("left_hip"), H36M17.index("right_hip")
    assert kc.positions[0, lhip, 0] < kc.positions[0, rhip, 0] - 0.1  # facing the camera's +z: left is -x
    # y-up data read as y-up matches z-up data; read as z-up it does not
    dz, dy = keypoints(*k, frame="world"), keypoints(*ky, up_axis="y", frame="world")
    assert np.allclose(dz.values, dy.values, atol=1e-5)
    assert not np.allclose(dz.values, keypoints(*ky, frame="world").values, atol=0.1)


def test_keypoints_nan_shape_and_rate_errors(walk):
    k = synthesize_keypoints(WALK, occlude=("left_hand",))
    pos = k.positions.copy()
    pos[7, H36M17.index("right_knee"), 1] = np.nan
    with pytest.raises(DirectiveError, match=r"'positions' has NaN.*frame 7, right_knee.*visible\[t, j\] = False"):
        keypoints(pos, k.visible)
    with pytest.raises(DirectiveError, match=r"'positions' has NaN.*frame \d+, left_wrist"):
        keypoints(k.positions, None)  # the occluded wrist is NaN and nobody said so
    with pytest.raises(DirectiveError, match=r"'positions' must have shape \(T, 17, 3\)"):
        keypoints(k.positions[:, :16], None)
    with pytest.raises(DirectiveError, match=r"'positions' must have shape \(T, 17, 3\)"):
        keypoints(k.positions[..., :2], None)
    with pytest.raises(DirectiveError, match=r"'visible' must have shape \(T, J\)"):
        keypoints(k.positions, k.visible[:-1])
    with pytest.raises(DirectiveError, match=r"'visible' must be boolean.*confidence > 0.5"):
        keypoints(k.positions, k.visible * 0.9)
    for bad in (0, -30, float("nan"), "fast"):
        with pytest.raises(DirectiveError, match="argument 'fps'"):
            keypoints(*k[:3], fps=bad)
    # a 60 fps source comes out at 30 Hz with every other sample
    k60 = synthesize_keypoints(WALK, occlude=(), fps=60.0)
    d = keypoints(*k60, frame="world")
    T60 = len(k60.positions)
    assert d.length == math.floor((T60 - 1) / 2) + 1 and d.fps == 30.0
    src = k60.positions[::2][:, H36M17.bodies["right_hand"][0]]
    assert np.allclose(gpos(d)[:, BODY_INDEX["right_hand"]], src, atol=1e-5)


# -- VR ---------------------------------------------------------------------------------------
def test_vr_stream_round_trip(tmp_path, walk):
    path = synthesize_vr_stream(WALK, tmp_path / "walk.jsonl", rate=72.0, jitter=0.3, seed=1)
    lines = path.read_text().splitlines()
    rec = json.loads(lines[1])
    assert set(rec) == {"t", "head", "left_hand", "right_hand"} and len(rec["head"]) == 7
    t_last = json.loads(lines[-1])["t"]
    stream = load_vr_stream(path)
    assert stream.fps == 30.0 and len(stream.head) == math.floor(t_last * 30 + 1e-9) + 1
    assert np.allclose(np.linalg.norm(stream.left_hand[:, 3:], axis=-1), 1.0)
    d = vr(*stream)
    assert vr_stream(path).label == "vr(walk.jsonl)" and np.array_equal(vr_stream(path).values, d.values)
    assert d.frame == "world" and d.fps == 30.0 and np.array_equal(d.mask, preset("vr"))
    assert bodies_of(d) == {"head", "left_hand", "right_hand"}
    assert max(errors(d, walk.body_pos).values()) < 0.01  # the head offset is taken off again


def test_vr_validation_errors(walk):
    T = 40
    q = np.tile([0.0, 0.0, 0.0, 1.0], (T, 1))
    head = np.concatenate([walk.body_pos[:T, BODY_INDEX["head"]] + [0, 0, 0.17], q], 1)
    lh = np.concatenate([walk.body_pos[:T, BODY_INDEX["left_hand"]], q], 1)
    rh = np.concatenate([walk.body_pos[:T, BODY_INDEX["right_hand"]], q], 1)
    assert vr(head, lh, rh, fps=60).length == 20
    with pytest.raises(DirectiveError, match=r"'left_hand' must have shape \(T, 7\)"):
        vr(head, lh[:, :6], rh)
    with pytest.raises(DirectiveError, match="same number of frames"):
        vr(head, lh[:-1], rh)
    bad = rh.copy()
    bad[5, 1] = np.nan
    with pytest.raises(DirectiveError, match=r"'right_hand' has NaN.*frame 5"):
        vr(head, lh, bad)
    bad = lh.copy()
    bad[9, 3:] = [0.0, 0.0, 0.0, 0.0]
    with pytest.raises(DirectiveError, match=r"'left_hand' at frame 9: the orientation quaternion.*norm 0"):
        vr(head, bad, rh)
    mm = [a * np.r_[[1000.0] * 3, [1.0] * 4] for a in (head, lh, rh)]
    with pytest.raises(DirectiveError, match="'head'.*millimetres"):
        vr(*mm)
    yup = [np.concatenate([a[:, [1, 2, 0]], a[:, 3:]], 1) for a in (head, lh, rh)]  # (y, z, x): z becomes y
    with pytest.raises(DirectiveError, match="looks y-up.*up_axis='y'"):
        vr(*yup)
    assert np.allclose(vr(*yup, up_axis="y").values, vr(head, lh, rh).values, atol=1e-6)
    far = rh.copy()
    far[:, :3] += [3.0, 0.0, 0.0]
    with pytest.raises(DirectiveError, match="'right_hand': median distance to the head"):
        vr(head, lh, far)
    with pytest.raises(DirectiveError, match="argument 'fps'"):
        vr(head, lh, rh, fps=0)
    with pytest.raises(DirectiveError, match="argument 'head_offset'"):
        vr(head, lh, rh, head_offset="tall")


def test_vr_stream_file_errors(tmp_path):
    good = {"t": 0.0, "head": [0, 0, 1.6, 0, 0, 0, 1], "left_hand": [0.2, 0.2, 1, 0, 0, 0, 1],
            "right_hand": [0.2, -0.2, 1, 0, 0, 0, 1]}

    def write(*recs):
        p = tmp_path / "s.jsonl"
        p.write_text("\n".join(r if isinstance(r, str) else json.dumps(r) for r in recs) + "\n")
        return p

    later = {**good, "t": 0.1}
    with pytest.raises(DirectiveError, match=r"s\.jsonl:2: not JSON"):
        load_vr_stream(write(good, "{oops"))
    with pytest.raises(DirectiveError, match=r"s\.jsonl:2: timestamps must increase"):
        load_vr_stream(write(later, good))
    with pytest.raises(DirectiveError, match=r"s\.jsonl:2: missing key\(s\) \['right_hand'\]"):
        load_vr_stream(write(good, {k: v for k, v in later.items() if k != "right_hand"}))
    with pytest.raises(DirectiveError, match=r"s\.jsonl:2: 'head' must be 7 finite numbers"):
        load_vr_stream(write(good, {**later, "head": [0, 0, 1.6]}))
    with pytest.raises(DirectiveError, match=r"s\.jsonl:2: a gap of 2\.000 s"):
        load_vr_stream(write(good, {**good, "t": 2.0}))
    with pytest.raises(DirectiveError, match=r"s\.jsonl.*'left_hand' at line 2.*quaternion"):
        load_vr_stream(write(good, {**later, "left_hand": [0.2, 0.2, 1, 0, 0, 0, 2]}))
    with pytest.raises(DirectiveError, match="no such file"):
        load_vr_stream(tmp_path / "missing.jsonl")
    s = load_vr_stream(write(good, later))  # 0.1 s at 30 Hz: 4 frames, positions linear
    assert len(s.head) == 4 and np.allclose(s.head[:, 2], 1.6)
    example = next(line for line in DOCS.read_text().splitlines() if line.startswith('{"t": 0.0000'))
    s = load_vr_stream(write(example, {**json.loads(example), "t": 1 / 15}))  # the documented format
    assert len(s.head) == 3 and np.allclose(s.head[0, :3], [0.02, -0.01, 1.62])


# -- text-to-motion ---------------------------------------------------------------------------
def test_kinematic_motion_round_trip(tmp_path, walk):
    path = synthesize_humanml3d(WALK, tmp_path / "walk.npy")
    raw = np.load(path)
    assert raw.shape[1:] == (22, 3) and raw.dtype == np.float32
    assert abs(raw[..., 1].min()) < 1e-6  # y up, on the floor
    # HumanML3D's convention, independent of our conversion matrices: y up, facing +z, left = +x
    assert raw[0, SMPL22.index("head"), 1] > raw[0, SMPL22.index("left_ankle"), 1] + 1.0
    assert raw[-1, 0, 2] > raw[0, 0, 2] + 1.0  # walks forward (this stance faces 45 degrees off its path)
    assert raw[0, SMPL22.index("left_hip"), 0] > raw[0, SMPL22.index("right_hip"), 0] + 0.1
    d = kinematic_motion(path)
    assert d.fps == 30.0 and d.length == math.floor((len(raw) - 1) * 1.5) + 1
    assert bodies_of(d) == set(SMPL22.bodies) and d.frame == "humanoid"
    assert "synthetic stand-in" in d.label
    ref = canonical(walk.body_pos)
    g = gpos(d)
    ids = [BODY_INDEX[b] for b in SMPL22.bodies]
    e = np.linalg.norm(g - ref[:len(g)], axis=-1)[:, ids]
    assert e[::3].max() < 0.01  # frames at the 20 fps samples
    assert e.max() < 0.02  # and between them (Catmull-Rom)
    # a source 10% too big is scaled back to our leg length ('auto'), not with scale=1
    np.save(tmp_path / "big.npy", raw * 1.1)
    assert np.abs(gpos(kinematic_motion(tmp_path / "big.npy")) - g).max() < 0.01
    assert np.abs(gpos(kinematic_motion(tmp_path / "big.npy", scale=1.0)) - g).max() > 0.05
    # T2M-GPT's (1, T, 22, 3) and MDM's pickled dict
    np.save(tmp_path / "t2m.npy", raw[None])
    assert np.allclose(kinematic_motion(tmp_path / "t2m.npy").values, d.values)
    pad = np.concatenate([raw, np.zeros((10, 22, 3), np.float32)])
    mdm = {"motion": np.stack([pad, pad]).transpose(0, 2, 3, 1), "text": ["a", "b"], "lengths": np.array([len(raw), 5])}
    np.save(tmp_path / "results.npy", mdm)
    with pytest.raises(DirectiveError, match=r"results\.npy: holds a pickled object.*allow_pickle=True"):
        kinematic_motion(tmp_path / "results.npy")
    assert np.allclose(kinematic_motion(tmp_path / "results.npy", allow_pickle=True).values, d.values, atol=1e-6)


def test_kinematic_motion_errors(tmp_path, lib):
    raw = np.load(synthesize_humanml3d("RunForward", tmp_path / "run.npy"))

    def save(name, a):
        np.save(tmp_path / name, a)
        return tmp_path / name

    with pytest.raises(DirectiveError, match=r"nope\.npy: argument 'file': no such file"):
        kinematic_motion(tmp_path / "nope.npy")
    with pytest.raises(DirectiveError, match=r"feat\.npy: expected .*\(T, 22, 3\), got \(50, 263\).*recover_from_ric"):
        kinematic_motion(save("feat.npy", np.zeros((50, 263))))
    with pytest.raises(DirectiveError, match=r"mdm\.npy: .*MDM's \(22, 3, T\) layout"):
        kinematic_motion(save("mdm.npy", raw.transpose(1, 2, 0)))
    with pytest.raises(DirectiveError, match=r"j24\.npy: expected .*got \(\d+, 24, 3\)"):
        kinematic_motion(save("j24.npy", np.zeros((30, 24, 3))))
    with pytest.raises(DirectiveError, match=r"one\.npy: needs at least 2 frames"):
        kinematic_motion(save("one.npy", raw[:1]))
    bad = raw.copy()
    bad[12, 20, 0] = np.inf
    with pytest.raises(DirectiveError, match=r"inf\.npy: argument 'file' has NaN or infinite values at frame 12, "
                                             r"left_wrist"):
        kinematic_motion(save("inf.npy", bad))
    with pytest.raises(DirectiveError, match=r"mm\.npy: .*millimetres.*units='mm'"):
        kinematic_motion(save("mm.npy", raw * 1000))
    assert kinematic_motion(tmp_path / "mm.npy", units="mm").length > 0
    with pytest.raises(DirectiveError, match=r"run\.npy: at fps=200 the pelvis moves at .* is the frame rate right"):
        kinematic_motion(tmp_path / "run.npy", fps=200)
    with pytest.raises(DirectiveError, match=r"run\.npy: argument 'fps'"):
        kinematic_motion(tmp_path / "run.npy", fps=-20)
    with pytest.raises(DirectiveError, match=r"run\.npy: argument 'up_axis'"):
        kinematic_motion(tmp_path / "run.npy", up_axis="up")
    np.savez(tmp_path / "arch.npz", raw)
    with pytest.raises(DirectiveError, match=r"arch\.npz: an \.npz archive"):
        kinematic_motion(tmp_path / "arch.npz")


def test_resampling_linear_and_cubic():
    x = np.arange(21.0)[:, None] * 0.3  # a ramp at 20 fps: both methods are exact
    for cubic in (False, True):
        y = C.resample(x, 20.0, 30.0, cubic=cubic)
        assert len(y) == 31 and np.allclose(y[:, 0], np.arange(31) * 0.2)
    t = np.arange(41) / 20.0
    s = np.sin(2 * np.pi * t)[:, None]
    truth = np.sin(2 * np.pi * np.arange(61) / 30.0)
    lin = np.abs(C.resample(s, 20.0)[:, 0] - truth).max()
    cub = np.abs(C.resample(s, 20.0, cubic=True)[:, 0] - truth).max()
    assert cub < lin / 3 and cub < 0.01
    assert len(C.resample(np.zeros((1, 3)), 20.0)) == 1


# -- gamepad ----------------------------------------------------------------------------------
def test_gamepad_mapping():
    from mhc_core.directives.builders import STAND_HEIGHT

    sl = LAYOUT.slices
    rest = [0.0, 0.0, 0.0, 0.0, -1.0, -1.0]
    d = gamepad_to_joystick(rest, heading=0.7)
    assert np.allclose(d.values[0, sl["root_linvel"]], 0.0) and abs(directive_heading(d) - 0.7) < 1e-6
    assert np.isclose(d.values[0, sl["root_z"]][0], STAND_HEIGHT)
    d = gamepad_to_joystick([0.0, -1.0, 0.0, 0.0, -1.0, -1.0], max_speed=2.0)  # left stick up
    assert np.allclose(d.values[0, sl["root_linvel"]], [2.0, 0.0, 0.0], atol=1e-6)
    d = gamepad_to_joystick([-0.5, 0.0, 1.0, 0.0, -1.0, 1.0], max_speed=2.0)  # half left, look right, crouch
    v = d.values[0, sl["root_linvel"]]
    assert np.allclose(v[:2] / np.linalg.norm(v[:2]), [0.0, 1.0], atol=1e-6)
    assert np.isclose(np.linalg.norm(v), 2.0 * (0.5 - 0.15) / 0.85, atol=1e-5)
    assert abs(directive_heading(d) + math.pi / 2) < 1e-6
    assert np.isclose(d.values[0, sl["root_z"]][0], 0.55)
    d = gamepad_to_joystick([0.1, 0.05, 0.0, 0.0, -1.0, -1.0])  # inside the dead zone
    assert np.allclose(d.values[0, sl["root_linvel"]], 0.0)
    with pytest.raises(DirectiveError, match="argument 'axes'"):
        gamepad_to_joystick([0.0, 0.0])
    with pytest.raises(DirectiveError, match="argument 'axes'"):
        gamepad_to_joystick([0.0, 3.0, 0.0, 0.0, -1.0, -1.0])
    with pytest.raises(DirectiveError, match="argument 'max_speed'"):
        gamepad_to_joystick(rest, max_speed=9.0)


def test_gamepad_without_pygame_says_how_to_install(monkeypatch):
    monkeypatch.setitem(sys.modules, "pygame", None)  # import pygame -> ImportError
    with pytest.raises(ImportError, match=r"pip install 'mhc\[gamepad\]'"):
        joystick_from_gamepad()
