"""`plan_actions`: a task plans with some of the collected actions, sharing the data (and their
fingerprint) of every action. The DAC-MDP is built from those actions' tuples only, the lifted
policy and its FSM exports choose among them, and the plan's FSM translates the choice to the
task's action index (what `action == swing` compares with). On the TEST STAND-IN executor and
the c1/c2-style toy task of tests/test_planning_swing.py."""
import numpy as np
import pytest

import planning.cli as plan_cli
from fsm import io as fsm_io
from fsm.runner import Runner
from planning.collect import collect, relabel
from planning.dacmdp import build_mdp
from planning.dataset import TransitionDataset
from planning.fsm_bridge import POLICY_BUILDER, POLICY_FUNCTION, PlannedAction, plan_catalog
from planning.policy import LiftedPolicy, lift_policy
from planning.solve import solve
from planning.task import fingerprint
from planning.to_fsm import cluster_fsm, policy_fsm
from test_fsm_standins import CATALOG, REGISTRY
from test_planning_standins import PointMassBatch, make_standin
from test_planning_swing import GOAL_FIRST, SWING_NOW, TOY, errors, toy

WALKS = "[walk, turn_left, turn_right]"


def planned(gamma, plan_actions, outcomes=SWING_NOW):
    """The toy task with `plan_actions` declared (line 12, after the actions)."""
    return toy(gamma, outcomes, **{"goals:\n": f"plan_actions: {plan_actions}\ngoals:\n"})


def plan_errors(plan_actions):
    text = TOY.replace("GAMMA", "0.9").replace("OUTCOMES", SWING_NOW)
    return errors(text.replace("goals:\n", f"plan_actions: {plan_actions}\ngoals:\n", 1))


@pytest.fixture(scope="module")
def relabelled():
    task = toy(0.9)
    data = collect(task, PointMassBatch(n=8, speed_noise=0.05), REGISTRY, progress=False)
    return relabel(task, data.dataset)


# ----------------------------------------------------------------------------- the task file

def test_plan_actions_default_to_all_and_keep_the_order_of_actions():
    assert toy(0.9).plan_actions == ["walk", "turn_left", "turn_right", "swing"]
    task = planned(0.9, "[swing, turn_right]")
    assert task.plan_actions == ["turn_right", "swing"]
    assert task.action_names == ["walk", "turn_left", "turn_right", "swing"]  # all collected
    assert task.action_env("swing")["swing"] == 3.0  # rewards see the task's indices


def test_plan_actions_leave_the_data_fingerprint_unchanged():
    prints = {fingerprint(t.collection_settings("standin"))
              for t in (toy(0.9), planned(0.9, WALKS), planned(0.9, "[swing]"))}
    assert len(prints) == 1


@pytest.mark.parametrize("plan_actions, expected", [
    ("[walk, swimg]", [(12, 22, "plan_actions[1]",
                        "unknown action 'swimg' (did you mean 'swing'?)")]),
    ("[walk, swing, walk]", [(12, 29, "plan_actions[2]",
                              "'walk' is listed twice (first as plan_actions[0])")]),
    ("[]", [(12, 15, "plan_actions", "[] should be non-empty")]),
    ("[walk, 3]", [(12, 22, "plan_actions[1]", "expected string, got 3")]),
    ("walk", [(12, 15, "plan_actions", "expected a list, got 'walk'")]),
])
def test_plan_actions_errors_have_file_line_and_column(plan_actions, expected):
    assert plan_errors(plan_actions) == expected


def test_every_plan_actions_problem_is_reported_at_once():
    found = plan_errors("[wlak, walk, wlak, jump]")
    assert found == [
        (12, 16, "plan_actions[0]", "unknown action 'wlak' (did you mean 'walk'?)"),
        (12, 28, "plan_actions[2]", "unknown action 'wlak' (did you mean 'walk'?)"),
        (12, 34, "plan_actions[3]", "unknown action 'jump'"),
    ], found


# ----------------------------------------------------------------------------- the model

def test_with_actions_keeps_those_tuples_reindexed(relabelled):
    sub = relabelled.with_actions(["turn_right", "walk"])
    keep = np.isin(relabelled.a, [0, 2])
    assert sub.action_names == ["turn_right", "walk"] and len(sub) == keep.sum()
    np.testing.assert_array_equal(sub.a, np.where(relabelled.a[keep] == 2, 0, 1))
    np.testing.assert_array_equal(sub.s2, relabelled.s2[keep])
    assert set(sub.raw) == set(relabelled.raw)
    np.testing.assert_array_equal(sub.raw["goal"], relabelled.raw["goal"][keep])
    assert relabelled.with_actions(relabelled.action_names) is relabelled
    with pytest.raises(ValueError, match="unknown action 'jump'"):
        relabelled.with_actions(["walk", "jump"])


def test_the_dacmdp_policy_and_exports_use_only_the_plan_actions(relabelled):
    task = planned(0.9, WALKS)
    data = relabelled.with_actions(task.plan_actions)
    mdp = build_mdp(data, task.dacmdp)
    assert mdp.action_names == task.plan_actions and mdp.n_actions == 3
    # Core states: the next states of the planned actions' tuples only (plus the terminal).
    swung = relabelled.a == task.action_index("swing")
    core = np.unique(relabelled.s2[~swung] + np.float32(0.0), axis=0)
    np.testing.assert_array_equal(mdp.core_states, core)
    assert mdp.n_states == len(core) + 1 < len(np.unique(relabelled.s2, axis=0)) + 1
    assert np.all(mdp.next_state[:, :, :] <= mdp.terminal)
    solution = solve(mdp, gamma=task.gamma)
    policy = lift_policy(mdp, solution)
    states = np.random.default_rng(0).uniform(-2, 4, size=(200, 2))
    assert policy.q_values(states).shape == (200, 3)
    assert set(policy.act(states)) <= {0, 1, 2}
    # At gamma 0.9 the full toy swings at once (1) or a decision later (0.9); without the
    # swing only the goal pays: 2 * 0.9^12 = 0.56 for the ~13 decisions walking there.
    assert 0.4 < policy.q_values(np.array([3.0, 0.0])).max() < 0.7
    for fsm in (policy_fsm(policy), cluster_fsm(policy)):
        assert fsm["actions"] == task.plan_actions
    assert {s["action"] for s in cluster_fsm(policy)["states"].values() if "action" in s} \
        <= set(task.plan_actions)


def test_the_builder_translates_the_policy_choice_to_the_task_index(relabelled):
    task = planned(0.9, "[turn_right, swing]", GOAL_FIRST.split("\n")[0])  # only `reached`
    mdp = build_mdp(relabelled.with_actions(task.plan_actions), task.dacmdp)
    policy = lift_policy(mdp, solve(mdp, gamma=task.gamma))
    assert policy.action_name(np.array([3.0, 0.0])) == "swing"  # policy index 1
    catalog = plan_catalog(REGISTRY, policy, task)
    builder: PlannedAction = catalog.registry[POLICY_BUILDER]
    directive = builder(pos=np.array([0.0, 0.0, 0.9]), heading=0.0, goal=np.array([3.0, 0.0]))
    assert directive.kind == "combine" and builder.counts == {"swing": 1}
    env = {"pos": np.array([0.0, 0.0, 0.9]), "heading": 0.0}
    assert catalog.functions[POLICY_FUNCTION].impl(env, np.array([3.0, 0.0])) == 3.0
    every = build_mdp(relabelled, task.dacmdp)  # a policy over all four actions
    with pytest.raises(ValueError, match="are not the task's plan actions"):
        PlannedAction(lift_policy(every, solve(every, gamma=0.9)), task, REGISTRY)


# ----------------------------------------------------------------------------- mhc plan

def run(task, out, **kwargs):
    return plan_cli.run_plan(task, out, make_standin(), REGISTRY, "standin", progress=False,
                             log=lambda message: None, episode_plots=False, **kwargs)


@pytest.fixture(scope="module")
def shared_data(tmp_path_factory):
    folder = tmp_path_factory.mktemp("all_actions")
    summary = run(toy(0.9), folder)
    assert summary["outcomes"]["swung_at_once"] == 3  # with every action: swings at once
    return folder / "data.npz", summary


def test_mhc_plan_without_the_swing_reuses_the_data_and_never_swings(shared_data,
                                                                      tmp_path):
    data, full = shared_data
    task = planned(0.9, WALKS)
    summary = run(task, tmp_path, data_path=data)
    assert summary["data"]["reused"] and summary["data"]["fingerprint"] == \
        full["data"]["fingerprint"]
    assert summary["planner"]["actions"] == ["walk", "turn_left", "turn_right"]
    assert summary["planner"]["collected_actions"] == task.action_names
    assert summary["planner"]["tuples"] < full["planner"]["tuples"]
    # (The stand-in's plan zigzags toward the goal, too slowly to get there in 12 s.)
    assert summary["outcomes"]["swung_at_once"] == summary["outcomes"]["swung_later"] == 0
    for episode in summary["episodes"]:
        assert set(episode["decisions"]) <= set(task.plan_actions)
        distance = episode["goal_distance"]["goal"]
        assert distance["final"] < distance["start"] - 1.0
    assert LiftedPolicy.load(tmp_path / "policy.npz").action_names == task.plan_actions
    text = (tmp_path / "plan.fsm.yaml").read_text()
    assert "picks one of walk (0), turn_left (1), turn_right (2) from" in text


def test_the_recorded_action_holds_the_task_index(shared_data, tmp_path):
    data, _ = shared_data
    task = planned(0.9, "[swing, turn_right]")  # policy indices 0, 1: task indices 2, 3
    summary = run(task, tmp_path, data_path=data)
    assert summary["data"]["reused"]
    assert summary["outcomes"]["swung_at_once"] == 3  # the guard `action == 3` saw the swing
    for episode in summary["episodes"]:
        assert episode["decisions"] == {"swing": 1}
    catalog = plan_catalog(REGISTRY, LiftedPolicy.load(tmp_path / "policy.npz"), task)
    machine = fsm_io.load((tmp_path / "plan.fsm.yaml").read_text(), catalog=catalog)
    executor = PointMassBatch(n=1)
    record = Runner(machine, executor, catalog).run_episode(5)
    assert record.final_state == "swung_at_once"
    assert executor.units[0].directives[0].kind == "combine"


def test_a_policy_file_over_other_actions_is_refused(shared_data, tmp_path):
    data, _ = shared_data
    task = planned(0.999, WALKS, GOAL_FIRST)
    run(task, tmp_path, data_path=data)
    policy = LiftedPolicy.load(tmp_path / "policy.npz")
    assert isinstance(plan_catalog(REGISTRY, policy, task).registry[POLICY_BUILDER],
                      PlannedAction)
    with pytest.raises(ValueError, match="are not the task's plan actions"):
        plan_catalog(REGISTRY, policy, toy(0.999, GOAL_FIRST))


def test_datasets_without_an_action_keep_their_names():
    data = TransitionDataset(s=np.zeros((3, 1)), a=[0, 0, 2], r=np.zeros(3),
                             s2=np.ones((3, 1)), done=np.zeros(3, bool),
                             action_names=["a", "b", "c"], feature_names=["x"])
    sub = data.with_actions(["b", "c"])
    assert sub.action_names == ["b", "c"] and sub.a.tolist() == [1] and len(sub) == 1
    empty = data.with_actions(["b"])
    assert len(empty) == 0 and empty.action_names == ["b"]
