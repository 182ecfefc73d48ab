"""Data collection on the batched stand-in, the collection file, and goal relabelling."""
import math

import numpy as np
import pytest

from fsm.expr import angle_wrap
from planning.collect import (ENV_FIELDS, MOTION_FEATURES, collect, goal_offsets,
                              load_collection, relabel, save_collection,
                              settings_differences, with_fingerprint)
from planning.dataset import TransitionDataset
from planning.npz_io import PlannerFileError, save_npz
from planning.task import load_task
from test_fsm_standins import CATALOG, REGISTRY
from test_planning_standins import PointMassBatch

TASK = """\
decision_period: 0.5
gamma: 0.9
actions:
  walk: {joystick: {velocity: 1.0, heading: "heading"}}
  turn_left: {joystick: {velocity: 0.5, heading: "heading + pi / 4"}}
  stand: {joystick: {velocity: 0.0, heading: "heading"}}
goals:
  goal: {region: [[-4, 4], [-3, 3]], eval: [2.0, 1.0]}
features:
  gx: "local_x(goal)"
  gy: "local_y(goal)"
  speed: speed
reward: "-distance_to(goal)"
termination: "distance_to(goal) < 0.5 or fallen"
collection:
  n_humanoids: 3
  episodes: 2
  steps: 6
  seed: 1
  start: {position: [1.0, 2.0], heading: "uniform(-pi, pi)"}
relabel: {goals: 4, seed: 5}
evaluation:
  outcomes: {reached: {when: "distance_to(goal) < 0.5", success: true}}
"""


def task_from(text=TASK):
    return load_task(text, "collect.plan.yaml", CATALOG)


@pytest.fixture(scope="module")
def task():
    return task_from()


@pytest.fixture(scope="module")
def collected(task):
    return collect(task, PointMassBatch(n=3), REGISTRY, progress=False)


def test_collect_records_every_decision_with_raw_states(task, collected):
    data, raw = collected.dataset, collected.dataset.raw
    assert len(data) == 3 * 2 * 6 and data.feature_names == MOTION_FEATURES
    assert data.action_names == task.action_names
    for name in ENV_FIELDS + ("qpos", "qvel"):
        assert raw[name].shape[0] == raw[name + "2"].shape[0] == len(data)
    np.testing.assert_allclose(raw["time2"] - raw["time"], 0.5)
    first = raw["step"] == 0
    np.testing.assert_allclose(raw["root_pos"][first][:, :2], [[1.0, 2.0]] * first.sum())
    assert np.all(raw["time"][first] == 0.0)
    assert len(np.unique(raw["heading"][first].round(6))) == first.sum()  # random starts
    # Consecutive decisions of one humanoid chain up: s2 of step t is s of step t + 1.
    for t in range(5):
        now, after = (raw["step"] == t + 1), (raw["step"] == t)
        np.testing.assert_allclose(raw["root_pos"][now], raw["root_pos2"][after])
    np.testing.assert_allclose(data.s[:, 2], raw["heading"])
    np.testing.assert_allclose(raw["qpos2"][:, 3], raw["heading2"])


def test_action_arguments_are_evaluated_at_decision_time(collected):
    data, raw = collected.dataset, collected.dataset.raw
    assert set(data.a) == {0, 1, 2}
    turn, walk, stand = data.a == 1, data.a == 0, data.a == 2
    np.testing.assert_allclose(angle_wrap_all(raw["heading2"][turn] - raw["heading"][turn]),
                               math.pi / 4, atol=1e-9)
    moved = raw["root_pos2"][:, :2] - raw["root_pos"][:, :2]
    heading = raw["heading"]
    np.testing.assert_allclose(moved[walk], 0.5 * np.column_stack(
        [np.cos(heading[walk]), np.sin(heading[walk])]), atol=1e-9)
    np.testing.assert_allclose(moved[stand], 0.0, atol=1e-12)
    np.testing.assert_allclose(data.s2[walk, 3], 1.0, atol=1e-6)  # speed after walking


def angle_wrap_all(values):
    return np.array([angle_wrap(v) for v in values])


def test_collection_is_seeded(task, collected):
    again = collect(task, PointMassBatch(n=3), REGISTRY, progress=False).dataset
    np.testing.assert_array_equal(again.a, collected.dataset.a)
    np.testing.assert_array_equal(again.raw["root_pos2"], collected.dataset.raw["root_pos2"])
    other = collect(task.with_overrides(seed=2), PointMassBatch(n=3), REGISTRY,
                    progress=False).dataset
    assert not np.array_equal(other.a, collected.dataset.a)


def test_collect_refuses_a_mismatched_executor(task):
    with pytest.raises(ValueError, match="runs 2 humanoids"):
        collect(task, PointMassBatch(n=2), REGISTRY, progress=False)
    odd = task_from(TASK.replace("decision_period: 0.5", "decision_period: 0.45"))
    with pytest.raises(ValueError, match="not a whole number"):
        collect(odd, PointMassBatch(n=3), REGISTRY, progress=False)


def test_collection_file_round_trip_and_errors(tmp_path, task, collected):
    stamped = with_fingerprint(collected, task, "standin")
    path = tmp_path / "data.npz"
    save_collection(path, stamped)
    loaded = load_collection(path)
    assert loaded.meta["fingerprint"] == stamped.meta["fingerprint"]
    assert loaded.meta["settings"]["collection"]["n_humanoids"] == 3
    for name, value in collected.dataset.raw.items():
        np.testing.assert_array_equal(loaded.dataset.raw[name], value)
    np.testing.assert_array_equal(loaded.dataset.s2, collected.dataset.s2)
    with pytest.raises(PlannerFileError, match="'kind' is 'plan_collection'"):
        TransitionDataset.load(path)
    arrays = collected.dataset.to_arrays()
    del arrays["raw__heading2"]
    save_npz(tmp_path / "partial.npz", "plan_collection", 1, {**arrays, "meta": "{}"})
    with pytest.raises(PlannerFileError, match="missing raw field 'heading2'"):
        load_collection(tmp_path / "partial.npz")


def test_settings_differences_name_the_changed_keys(task):
    a = task.collection_settings("x")
    b = task.with_overrides(episodes=9).collection_settings("y")
    assert settings_differences(a, b) == ["collection.episodes", "executor"]


# ----------------------------------------------------------------------------- relabelling

def local(goal, pos, heading):
    d = np.asarray(goal)[..., :2] - pos[:, :2]
    c, s = np.cos(heading), np.sin(heading)
    return np.column_stack([d[:, 0] * c + d[:, 1] * s, -d[:, 0] * s + d[:, 1] * c])


def test_world_goals_relabel_features_before_and_after_and_reward_of_the_next_state(
        collected):
    task = task_from(TASK.replace("eval: [2.0, 1.0]}", "eval: [2.0, 1.0], frame: world}"))
    data, raw = collected.dataset, collected.dataset.raw
    goals = [[3.0, 4.0], [-1.0, 0.5]]
    out = relabel(task, data, goals=goals)
    n = len(data)
    assert len(out) == 2 * n and out.feature_names == ["gx", "gy", "speed"]
    for j, goal in enumerate(goals):
        part = slice(j * n, (j + 1) * n)
        np.testing.assert_allclose(out.s[part, :2], local(goal, raw["root_pos"], raw["heading"]),
                                   atol=1e-5)
        np.testing.assert_allclose(out.s2[part, :2],
                                   local(goal, raw["root_pos2"], raw["heading2"]), atol=1e-5)
        distance_after = np.linalg.norm(raw["root_pos2"][:, :2] - goal, axis=1)
        np.testing.assert_allclose(out.r[part], -distance_after)
        np.testing.assert_array_equal(out.done[part], distance_after < 0.5)
        np.testing.assert_array_equal(out.raw["goal"][part], np.tile(goal, (n, 1)))
        np.testing.assert_array_equal(out.raw["relabel_copy"][part], j)
        np.testing.assert_array_equal(out.a[part], data.a)
    speed = np.hypot(raw["root_vel"][:, 0], raw["root_vel"][:, 1])
    np.testing.assert_allclose(out.s[:, 2], np.tile(speed, 2), atol=1e-6)  # goal-free: cached
    speed2 = np.hypot(raw["root_vel2"][:, 0], raw["root_vel2"][:, 1])
    np.testing.assert_allclose(out.s2[:, 2], np.tile(speed2, 2), atol=1e-6)


def test_humanoid_frame_goals_cover_the_region_relative_to_each_decision(task, collected):
    data, raw = collected.dataset, collected.dataset.raw
    out = relabel(task, data)
    n = len(data)
    assert len(out) == task.relabel_copies * n
    offsets = np.concatenate(goal_offsets(task, n))
    np.testing.assert_array_equal(out.raw["goal_offset"], offsets)
    # The offset is the goal in the heading frame at the decision: exactly the features.
    np.testing.assert_allclose(out.s[:, :2], offsets, atol=1e-5)
    assert offsets[:, 0].min() >= -4 and offsets[:, 0].max() <= 4
    assert offsets[:, 1].min() >= -3 and offsets[:, 1].max() <= 3
    assert len(np.unique(offsets[:, 0])) == len(offsets)  # one draw per tuple
    pos, heading = np.tile(raw["root_pos"], (4, 1)), np.tile(raw["heading"], 4)
    np.testing.assert_allclose(local(out.raw["goal"], pos, heading), offsets, atol=1e-9)
    distance_after = np.linalg.norm(np.tile(raw["root_pos2"][:, :2], (4, 1))
                                    - out.raw["goal"], axis=1)
    np.testing.assert_allclose(out.r, -distance_after)
    again = relabel(task, data)
    np.testing.assert_array_equal(again.s, out.s)  # seeded by relabel.seed


def test_termination_keeps_falls_and_a_task_without_goals_has_one_copy(collected):
    data = collected.dataset
    fell = data.subset(slice(None))
    fell.raw = {**data.raw, "fallen2": data.raw["fallen2"].copy()}
    fell.raw["fallen2"][::5] = True
    task = task_from(TASK.replace("eval: [2.0, 1.0]}", "eval: [2.0, 1.0], frame: world}"))
    out = relabel(task, fell, goals=[[50.0, 50.0]])  # never reached: only falls end
    np.testing.assert_array_equal(out.done, fell.raw["fallen2"])
    text = TASK.split("goals:")[0] + """features:
  speed: speed
reward: speed
termination: fallen
collection: {n_humanoids: 3, episodes: 1, steps: 2}
evaluation:
  outcomes: {fell: {when: fallen}}
"""
    plain = relabel(task_from(text), data)
    assert len(plain) == len(data) and plain.raw["goal"].shape == (len(data), 0)
    np.testing.assert_allclose(plain.r, plain.s2[:, 0], atol=1e-6)
