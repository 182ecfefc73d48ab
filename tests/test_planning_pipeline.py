"""`mhc plan` end to end on the TEST STAND-IN executor (tests/test_planning_standins.py):
collection, data reuse, DAC-MDP, the compiled FSM, evaluation, summary and plots; the demos'
zero-shot negated reward and discount factor."""
import dataclasses
import json
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

import planning.cli as plan_cli
from fsm import io as fsm_io
from fsm.compiler import Catalog
from fsm.diagnostics import FSMValidationError
from fsm.runner import Runner
from planning.collect import collect, relabel
from planning.dacmdp import build_mdp
from planning.fsm_bridge import (PlannedAction, builder_arguments, decision_tick,
                                 plan_machine, registry_from_plan, registry_with_policy)
from planning.policy import LiftedPolicy, lift_policy
from planning.solve import solve
from planning.task import load_task_file
from test_fsm_standins import CATALOG, REGISTRY
from test_planning_standins import PointMassBatch, make_standin

TASKS = Path(__file__).resolve().parent.parent / "tasks"
PNG = b"\x89PNG\r\n\x1a\n"


def small(name, humanoids=6, episodes=2, steps=20, copies=64, eval_episodes=3):
    """A demo task with less data and fewer evaluation episodes (the stand-in is simple).

    With so few transitions the relabelled goals must be many: at 16 copies b2's plan (0.02
    a metre farther per decision) was at the mercy of the distance cost of sparse neighbours
    and one of its episodes stood still (planning without the swing, 1/6 fewer tuples)."""
    task = load_task_file(TASKS / f"{name}.plan.yaml", CATALOG)
    collection = dataclasses.replace(task.collection, n_humanoids=humanoids,
                                     episodes=episodes, steps=steps)
    return dataclasses.replace(task, collection=collection, relabel_copies=copies,
                               evaluation=dataclasses.replace(task.evaluation,
                                                              episodes=eval_episodes))


def run(task, out_dir, episode_plots=False, **kwargs):
    return plan_cli.run_plan(task, out_dir, make_standin(), REGISTRY, "standin",
                             progress=False, log=lambda message: None,
                             episode_plots=episode_plots, **kwargs)


@pytest.fixture(scope="module")
def reach(tmp_path_factory):
    out = tmp_path_factory.mktemp("b1")
    task = small("b1_reach_goal")
    return task, out, run(task, out, episode_plots=True)


def test_plan_writes_policy_fsm_episodes_summary_and_plots(reach):
    task, out, summary = reach
    for name in ("task.plan.yaml", "data.npz", "policy.npz", "plan.fsm.yaml", "summary.json",
                 "episodes/summary.json", "episodes/episode_000/trajectory.json"):
        assert (out / name).is_file(), name
    for name in ("paths.png", "value.png", "episodes/episode_002/path.png"):
        assert (out / name).read_bytes()[:8] == PNG, name
    assert json.loads((out / "summary.json").read_text()) == summary
    assert summary["n_episodes"] == len(summary["episodes"]) == 3
    assert summary["success_rate"] == 1.0  # the stand-in walks straight to a 3.6 m goal
    assert summary["outcomes"] == {"reached": 3, "fell": 0, "timeout": 0}
    for episode in summary["episodes"]:
        distance = episode["goal_distance"]["goal"]
        assert distance["start"] == pytest.approx(np.hypot(3, 2), abs=1e-3)
        assert distance["final"] < 0.5
        # one decision per started decision period, each counted once
        assert sum(episode["decisions"].values()) == int(np.ceil(episode["end_time"] / 0.5))
    planner = summary["planner"]
    assert planner["motion_transitions"] == 6 * 2 * 20
    # b1 plans without the swing: the relabellings of the other actions' transitions.
    data = plan_cli.load_collection(out / "data.npz").dataset
    assert planner["actions"] == task.plan_actions == task.action_names[:-1]
    assert planner["tuples"] == task.relabel_copies * int(
        np.sum(data.a != task.action_index("swing")))
    assert planner["converged"]
    assert summary["data"]["reused"] is False and summary["data"]["executor"] == "standin"
    policy = LiftedPolicy.load(out / "policy.npz")
    assert policy.feature_names == task.feature_names and policy.gamma == task.gamma


def test_the_written_fsm_loads_round_trips_and_runs_from_the_plan_folder(reach):
    task, out, _ = reach
    text = (out / "plan.fsm.yaml").read_text()
    registry = registry_from_plan(REGISTRY, out, CATALOG)
    catalog = Catalog(registry=registry)
    machine = fsm_io.load(text, "plan.fsm.yaml", catalog=catalog)
    assert machine == plan_machine(task, "policy.npz")
    assert fsm_io.load(text) == machine  # also without a registry (directives unchecked)
    assert fsm_io.dump(machine) == text
    decide = machine.states["decide"]
    assert decide.directive.builder == "policy"
    assert decide.directive.args == {"pos": "at_pos", "heading": "at_heading",
                                     "speed": "at_speed", "goal": "goal"}
    assert [t.to for t in decide.transitions] == ["reached", "fell", "decide"]
    assert machine.states["reached"].success and not machine.states["fell"].success
    record = Runner(machine, PointMassBatch(n=1), catalog).run_episode(7)
    assert record.success


def test_each_decision_is_held_for_the_decision_period(reach):
    task, out, _ = reach
    policy = LiftedPolicy.load(out / "policy.npz")
    registry = registry_with_policy(REGISTRY, policy, task)
    executor = PointMassBatch(n=1)
    record = Runner(plan_machine(task), executor, Catalog(registry=registry)).run_episode(3)
    given = executor.units[0].directives  # what every 0.1 s tick received
    runs = [1]
    for previous, current in zip(given, given[1:]):
        if current is previous:
            runs[-1] += 1
        else:
            runs.append(1)
    assert all(r == 5 for r in runs[:-1]) and 1 <= runs[-1] <= 5  # 0.5 s = 5 ticks
    assert len(runs) == sum(registry["policy"].counts.values())
    assert record.success
    # The builder's choice is the lifted policy's action at the snapshot's features.
    features, action = registry["policy"].last
    assert action == task.action_names[policy.act(features)]


def test_policy_builder_declares_its_arguments_and_checks_the_policy(reach):
    task, out, _ = reach
    policy = LiftedPolicy.load(out / "policy.npz")
    builder = PlannedAction(policy, task, REGISTRY)
    assert builder_arguments(task) == ["pos", "heading", "speed", "goal"]
    machine = plan_machine(task)
    del machine.states["decide"].directive.args["goal"]
    with pytest.raises(FSMValidationError, match="policy\\(\\) needs argument 'goal'"):
        fsm_io.load(fsm_io.dump(machine), catalog=Catalog(registry={**REGISTRY,
                                                                     "policy": builder}))
    other = dataclasses.replace(policy, feature_names=["a", "b", "c"])
    with pytest.raises(ValueError, match="features"):
        PlannedAction(other, task, REGISTRY)
    with pytest.raises(ValueError, match="already has a 'policy'"):
        registry_with_policy({**REGISTRY, "policy": builder}, policy, task)
    assert decision_tick(0.5, 1 / 30) == 0.1 and decision_tick(0.4, 1 / 30) == 0.1
    assert decision_tick(1 / 6, 1 / 30) == pytest.approx(1 / 30)  # 5 steps: no divisor <= 3
    with pytest.raises(ValueError, match="whole number"):
        decision_tick(0.45, 1 / 30)


def test_zero_shot_negated_reward_reuses_the_data_and_keeps_away(reach, tmp_path):
    _, out, reach_summary = reach
    avoid = small("b2_avoid_goal")
    summary = run(avoid, tmp_path, data_path=out / "data.npz")
    assert summary["data"]["reused"] and summary["data"]["file"] == str(out / "data.npz")
    assert summary["data"]["fingerprint"] == reach_summary["data"]["fingerprint"]
    assert not (tmp_path / "data.npz").exists()
    assert summary["success_rate"] == 1.0 and summary["outcomes"]["kept_away"] == 3
    for episode in summary["episodes"]:
        distance = episode["goal_distance"]["goal"]
        assert distance["min"] > 0.5 and distance["final"] > distance["start"] + 2.0
    reach_policy = LiftedPolicy.load(out / "policy.npz")
    avoid_policy = LiftedPolicy.load(tmp_path / "policy.npz")
    np.testing.assert_array_equal(reach_policy.tuple_s, avoid_policy.tuple_s)  # same tuples
    np.testing.assert_array_equal(reach_policy.tuple_r, -avoid_policy.tuple_r)  # negated
    ahead = np.array([[d, 0.0, 1.0] for d in (1.5, 2.5, 3.5, 4.5)])
    assert all(reach_policy.action_names[a] in ("walk", "run") for a in reach_policy.act(ahead))
    assert not any(avoid_policy.action_names[a] in ("walk", "run")
                   for a in avoid_policy.act(ahead))


def test_data_from_other_settings_is_refused_or_collected_again(reach, tmp_path):
    task, out, _ = reach
    other = task.with_overrides(episodes=1)
    with pytest.raises(plan_cli.PlanError, match="differing: collection.episodes"):
        plan_cli._data(other, tmp_path, make_standin(), REGISTRY, "standin",
                       out / "data.npz", False, lambda m: None)
    (tmp_path / "data.npz").write_bytes((out / "data.npz").read_bytes())
    messages = []
    collected, path, reused = plan_cli._data(other, tmp_path, make_standin(), REGISTRY,
                                             "standin", None, False, messages.append)
    assert not reused and path == tmp_path / "data.npz" and len(collected.dataset) == 6 * 20
    assert "collecting again" in messages[0]
    _, _, reused = plan_cli._data(other, tmp_path, make_standin(), REGISTRY, "standin", None,
                                  False, messages.append)
    assert reused


def test_discount_demo_gives_different_policies_from_the_same_data():
    low, high = (small(n, humanoids=8, steps=30, copies=48)
                 for n in ("b3_discount_low", "b3_discount_high"))
    data = collect(low, PointMassBatch(n=8, speed_noise=0.05), REGISTRY, progress=False)
    relabelled = relabel(low, data.dataset)
    some = data.dataset.subset(slice(0, 50))
    np.testing.assert_array_equal(relabel(high, some).s, relabel(low, some).s)
    mdp = build_mdp(relabelled, low.dacmdp)
    solutions = {t.gamma: solve(mdp, gamma=t.gamma) for t in (low, high)}
    assert np.mean(solutions[0.5].policy != solutions[0.99].policy) > 0.3
    near_first, far_first = (lift_policy(mdp, solutions[g]) for g in (0.5, 0.99))
    left, right = low.action_names.index("turn_left"), low.action_names.index("turn_right")
    votes_low = votes_high = 0
    for side in (1, -1):  # near on one side, far on the other
        for near, far, far_x in [(1.5, 5, 0), (1.2, 6, 1), (2.0, 5, -1)]:
            phi = np.array([0.3, side * near, far_x, -side * far, 0.0])
            to_near, to_far = (left, right) if side == 1 else (right, left)
            q_low, q_high = near_first.q_values(phi), far_first.q_values(phi)
            votes_low += q_low[to_near] > q_low[to_far]
            votes_high += q_high[to_far] > q_high[to_near]
    assert votes_low >= 5 and votes_high >= 5


# ----------------------------------------------------------------------------- the command

def small_task_file(tmp_path):
    text = (TASKS / "b1_reach_goal.plan.yaml").read_text()
    for old, new in (("n_humanoids: 16", "n_humanoids: 4"), ("steps: 40", "steps: 15"),
                     ("goals: 32", "goals: 12")):
        assert old in text
        text = text.replace(old, new)
    path = tmp_path / "tiny.plan.yaml"
    path.write_text(text)
    return path


def test_mhc_plan_command(tmp_path, monkeypatch):
    monkeypatch.setattr(plan_cli, "backend", lambda checkpoint: (make_standin(), REGISTRY,
                                                                  "standin"))
    from mhc_core.cli import main
    task_file, out = small_task_file(tmp_path), tmp_path / "out"
    result = CliRunner().invoke(main, ["plan", str(task_file), "--out", str(out),
                                       "--episodes", "1", "--eval-episodes", "2", "--seed",
                                       "4", "--no-progress"])
    assert result.exit_code == 0, result.output
    summary = json.loads((out / "summary.json").read_text())
    assert summary["n_episodes"] == 2 and summary["planner"]["motion_transitions"] == 60
    assert "collected 60 transitions" in result.output and "successful" in result.output
    settings = plan_cli.load_collection(out / "data.npz").meta["settings"]
    assert settings["collection"]["seed"] == 4 and settings["collection"]["episodes"] == 1
    again = CliRunner().invoke(main, ["plan", str(task_file), "--out", str(out), "--episodes",
                                      "1", "--eval-episodes", "1", "--seed", "4",
                                      "--no-progress"])
    assert again.exit_code == 0 and "reusing" in again.output


def test_mhc_plan_reports_task_errors_with_their_place(tmp_path):
    from mhc_core.cli import main
    bad = tmp_path / "bad.plan.yaml"
    bad.write_text(small_task_file(tmp_path).read_text().replace("gamma: 0.95", "gamma: 2"))
    result = CliRunner().invoke(main, ["plan", str(bad), "--out", str(tmp_path / "o")])
    assert result.exit_code == 1
    assert f"{bad}:6:8: gamma: 2 is greater than or equal to the maximum of 1" in result.output
    assert not (tmp_path / "o").exists()


def test_mhc_plan_without_a_checkpoint_says_so(tmp_path):
    with pytest.raises(plan_cli.PlanError, match="no controller checkpoint"):
        plan_cli.mhc_backend(tmp_path / "missing.pt")
