import numpy as np
import pytest

from planning.dataset import (FORMAT_VERSION, Relabelling, TransitionDataset, concatenate,
                              relabel_goals)
from planning.npz_io import PlannerFileError, json_field, save_npz
from planning.toy_worlds import gridworld


def small_dataset(n=20, seed=0):
    rng = np.random.default_rng(seed)
    return TransitionDataset(
        s=rng.random((n, 3)), a=rng.integers(2, size=n), r=rng.normal(size=n),
        s2=rng.random((n, 3)), done=rng.random(n) < 0.2, action_names=["walk", "turn"],
        feature_names=["x", "y", "h"],
        raw={"qpos": rng.random((n, 7)), "qpos2": rng.random((n, 7)),
             "heading": rng.random(n), "heading2": rng.random(n), "clip": np.arange(n)})


def assert_same(d1, d2):
    for name in ("s", "a", "r", "s2", "done"):
        np.testing.assert_array_equal(getattr(d1, name), getattr(d2, name))
    assert d1.action_names == d2.action_names and d1.feature_names == d2.feature_names
    assert set(d1.raw) == set(d2.raw)
    for name in d1.raw:
        np.testing.assert_array_equal(d1.raw[name], d2.raw[name])


def test_dtypes_and_validation():
    d = small_dataset()
    assert d.s.dtype == np.float32 and d.s2.dtype == np.float32 and d.done.dtype == bool
    with pytest.raises(ValueError, match="action indices"):
        TransitionDataset(d.s, d.a + 5, d.r, d.s2, d.done, d.action_names, d.feature_names)
    with pytest.raises(ValueError, match="NaN"):
        TransitionDataset(np.full_like(d.s, np.nan), d.a, d.r, d.s2, d.done, d.action_names,
                          d.feature_names)
    with pytest.raises(ValueError, match="raw field 'q'"):
        TransitionDataset(d.s, d.a, d.r, d.s2, d.done, d.action_names, d.feature_names,
                          raw={"q": np.zeros(3)})


def test_save_load_round_trip(tmp_path):
    d = small_dataset()
    path = tmp_path / "data.npz"
    d.save(path)
    assert_same(d, TransitionDataset.load(path))


def test_save_keeps_the_exact_file_name(tmp_path):
    small_dataset().save(tmp_path / "data.transitions")
    assert (tmp_path / "data.transitions").is_file()
    assert not (tmp_path / "data.transitions.npz").exists()


def test_unknown_version_names_file_and_field(tmp_path):
    path = tmp_path / "future.npz"
    save_npz(path, "transition_dataset", FORMAT_VERSION + 1, {"s": np.zeros((1, 1))})
    with pytest.raises(PlannerFileError, match=r"future\.npz.*'format_version' is 2"):
        TransitionDataset.load(path)


def test_missing_field_names_file_and_field(tmp_path):
    d = small_dataset()
    path = tmp_path / "partial.npz"
    save_npz(path, "transition_dataset", FORMAT_VERSION,
             {"s": d.s, "a": d.a, "r": d.r, "done": d.done,
              "action_names": json_field(d.action_names),
              "feature_names": json_field(d.feature_names)})
    with pytest.raises(PlannerFileError, match=r"partial\.npz: missing field 's2'"):
        TransitionDataset.load(path)


def test_file_without_version_is_rejected(tmp_path):
    path = tmp_path / "plain.npz"
    np.savez(path, s=np.zeros((2, 2)))
    with pytest.raises(PlannerFileError, match=r"plain\.npz: missing field 'kind'"):
        TransitionDataset.load(path)


@pytest.mark.parametrize("damage", ["truncate", "garbage", "empty", "npy"])
def test_corrupt_file_gives_clear_error(tmp_path, damage):
    path = tmp_path / "broken.npz"
    small_dataset(n=500).save(path)
    blob = path.read_bytes()
    path.write_bytes({"truncate": blob[: len(blob) // 2], "garbage": b"not a zip file" * 10,
                      "empty": b"", "npy": b""}[damage])
    if damage == "npy":  # a single array, not an archive
        with open(path, "wb") as f:
            np.save(f, np.zeros(3))
    with pytest.raises(PlannerFileError, match=r"broken\.npz: not a readable \.npz"):
        TransitionDataset.load(path)


def test_inconsistent_shapes_in_file(tmp_path):
    d = small_dataset()
    path = tmp_path / "bad.npz"
    save_npz(path, "transition_dataset", FORMAT_VERSION,
             {"s": d.s, "a": d.a[:-1], "r": d.r, "s2": d.s2, "done": d.done,
              "action_names": json_field(d.action_names),
              "feature_names": json_field(d.feature_names)})
    with pytest.raises(PlannerFileError, match=r"bad\.npz: inconsistent"):
        TransitionDataset.load(path)


def test_concatenate():
    d1, d2 = small_dataset(10, seed=1), small_dataset(15, seed=2)
    both = concatenate([d1, d2])
    assert len(both) == 25
    np.testing.assert_array_equal(both.raw["qpos2"][10:], d2.raw["qpos2"])
    assert_same(both.subset(slice(0, 10)), d1)
    other = TransitionDataset(d2.s, d2.a, d2.r, d2.s2, d2.done, ["run", "turn"],
                              d2.feature_names)
    with pytest.raises(ValueError, match="action_names"):
        concatenate([d1, other])


def test_raw_state_views_pair_fields():
    d = small_dataset()
    before, after = d.raw_states(after=False), d.raw_states(after=True)
    assert set(before) == set(after) == {"qpos", "heading", "clip"}
    np.testing.assert_array_equal(after["qpos"], d.raw["qpos2"])
    np.testing.assert_array_equal(before["clip"], after["clip"])  # unpaired: seen by both


def test_relabel_recomputes_everything_from_raw_states():
    data = gridworld(size=5, n=300, goal=(4, 4))
    goal = np.array([0.0, 0.0])
    relabelled = data.relabel(
        feature_fn=lambda st: st["root_pos"] - goal,
        reward_fn=lambda b, a, act: -np.linalg.norm(a["root_pos"] - goal, axis=1),
        done_fn=lambda b, a, act: np.all(a["root_pos"] == goal, axis=1),
        feature_names=["dx", "dy"])
    np.testing.assert_array_equal(relabelled.s2, data.raw["root_pos2"] - goal)
    np.testing.assert_allclose(relabelled.r, -np.linalg.norm(data.raw["root_pos2"], axis=1))
    np.testing.assert_array_equal(relabelled.done, np.all(data.s2 == 0, axis=1))
    assert relabelled.feature_names == ["dx", "dy"]
    np.testing.assert_array_equal(relabelled.a, data.a)


def test_relabel_goals_multiplies_the_data():
    data = gridworld(size=5, n=200, goal=(4, 4))
    goals = [np.array([0.0, 0.0]), np.array([2.0, 3.0]), np.array([4.0, 0.0])]

    def make(goal):
        return Relabelling(
            feature_fn=lambda st: np.hstack([st["root_pos"],
                                             np.tile(goal, (len(st["root_pos"]), 1))]),
            reward_fn=lambda b, a, act: np.all(a["root_pos"] == goal, axis=1).astype(float),
            done_fn=lambda b, a, act: np.all(a["root_pos"] == goal, axis=1),
            feature_names=["x", "y", "gx", "gy"])

    out = relabel_goals(data, goals, make)
    assert len(out) == 3 * len(data)
    for i, goal in enumerate(goals):
        part = out.subset(slice(i * len(data), (i + 1) * len(data)))
        np.testing.assert_array_equal(part.raw["goal"], np.tile(goal, (len(data), 1)))
        np.testing.assert_array_equal(part.s[:, 2:], np.tile(goal, (len(data), 1)))
        np.testing.assert_array_equal(part.done, np.all(data.raw["root_pos2"] == goal, axis=1))
        assert part.r.sum() == part.done.sum()
