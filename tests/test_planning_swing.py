"""The action taken in rewards, terminations and outcomes (`action == swing`), and the
discount-factor swing demos' logic (c1/c2: a swing that pays 1 at once and ends the episode
against a larger reward at a goal) on the TEST STAND-IN executor (tests/test_planning_standins.py)
and its builder stubs: gamma 0.9 swings at once, gamma 0.999 walks to the goal first, from one
collected data set."""
import json

import numpy as np
import pytest

import planning.cli as plan_cli
from fsm import io as fsm_io
from fsm.diagnostics import FSMValidationError
from fsm.expr import humanoid_env
from fsm.runner import Runner
from mhc_core.executor_api import HumanoidState
from planning.collect import collect, relabel
from planning.dacmdp import build_mdp
from planning.fsm_bridge import (POLICY_FUNCTION, builder_arguments, catalog_from_plan,
                                 plan_catalog, plan_machine)
from planning.policy import LiftedPolicy, lift_policy
from planning.solve import solve
from planning.task import TaskValidationError, action_misuses, load_task, with_action_indices
from test_fsm_standins import CATALOG, REGISTRY
from test_planning_standins import PointMassBatch, make_standin

# A c1/c2-style task for the stand-in: it walks exactly at the joystick's speed, so slowly
# (0.4 m/s: 0.2 m a decision) that the goal 3 m ahead is ~13 decisions away: worth
# 2 * 0.9^12 = 0.56 < 1 (the swing) at gamma 0.9, 2 * 0.999^12 = 1.98 > 1 at gamma 0.999.
TOY = """\
name: toy_swing
decision_period: 0.5
gamma: GAMMA
actions:
  walk: {joystick: {velocity: 0.4, heading: "heading"}}
  turn_left: {joystick: {velocity: 0.2, heading: "heading + pi / 8"}}
  turn_right: {joystick: {velocity: 0.2, heading: "heading - pi / 8"}}
  swing:
    combine:
      upper: {clip: {name: Standoff_Swing}}
      lower: {joystick: {velocity: 0.0, heading: "heading"}}
goals:
  goal: {region: [[-0.5, 4.0], [-1.5, 1.5]], eval: [3.0, 0.0]}
features:
  goal_x: "local_x(goal)"
  goal_y: "local_y(goal)"
reward: "1.0 if action == swing else (2.0 if distance_to(goal) < 0.3 else 0.0)"
termination: "action == swing or distance_to(goal) < 0.3 or fallen"
dacmdp: {k: 3, C: 0.1, k_pi: 5}
collection:
  n_humanoids: 8
  episodes: 3
  steps: 30
  seed: 0
  start: {position: [0.0, 0.0], heading: "uniform(-0.5, 0.5)"}
relabel: {goals: 24, seed: 0}
evaluation:
  episodes: 3
  seed: 100
  timeout: 12.0
  start: {position: [0.0, 0.0], heading: "uniform(-0.1, 0.1)"}
  outcomes:
OUTCOMES
"""
SWING_NOW = """\
    swung_at_once: {when: "action == swing and time <= 0.5", success: true}
    swung_later: {when: "action == swing"}
    reached: {when: "distance_to(goal) < 0.3"}"""
GOAL_FIRST = """\
    reached: {when: "distance_to(goal) < 0.3", success: true}
    swung: {when: "action == swing"}"""


def toy(gamma, outcomes=SWING_NOW, **replace):
    text = TOY.replace("GAMMA", str(gamma)).replace("OUTCOMES", outcomes)
    for old, new in replace.items():
        text = text.replace(old, new)
    return load_task(text, "toy_swing.plan.yaml", CATALOG)


def errors(text):
    with pytest.raises(TaskValidationError) as info:
        load_task(text, "toy_swing.plan.yaml", CATALOG)
    return [(d.line, d.column, d.field, d.message) for d in info.value.diagnostics]


@pytest.fixture(scope="module")
def data():
    return collect(toy(0.9), PointMassBatch(n=8, speed_noise=0.05), REGISTRY, progress=False)


@pytest.fixture(scope="module")
def relabelled(data):
    return relabel(toy(0.9), data.dataset)


# ----------------------------------------------------------------------------- the language

def test_action_and_action_names_in_reward_and_termination():
    task = toy(0.9)
    env = {**_env(0.0, 0.0), "goal": np.array([3.0, 0.0])}
    assert task.reward_of(env, "swing") == 1.0 and task.terminated(env, "swing")
    assert task.reward_of(env, 3) == 1.0  # by index
    assert task.reward_of(env, "walk") == 0.0 and not task.terminated(env, "walk")
    at_goal = {**_env(2.9, 0.0), "goal": np.array([3.0, 0.0])}
    assert task.reward_of(at_goal, "walk") == 2.0 and task.terminated(at_goal, "turn_left")
    assert task.action_env("swing") == {"walk": 0.0, "turn_left": 1.0, "turn_right": 2.0,
                                        "swing": 3.0, "action": 3.0}
    with pytest.raises(ValueError, match="unknown action 'swim' \\(did you mean 'swing'"):
        task.reward_of(env, "swim")
    with pytest.raises(ValueError, match="out of range"):
        task.terminated(env, 4)
    outcomes = {o.name: o.reads_action for o in task.evaluation.outcomes}
    assert outcomes == {"swung_at_once": True, "swung_later": True, "reached": False}


def test_unknown_action_names_are_refused_with_file_line_and_column():
    text = TOY.replace("GAMMA", "0.9").replace("OUTCOMES", SWING_NOW)
    text = text.replace('termination: "action == swing or', 'termination: "action == swng or')
    text = text.replace('swung_later: {when: "action == swing"}',
                        'swung_later: {when: "action != slash"}')
    found = errors(text)
    assert found == [
        (18, 25, "termination", "unknown name 'swng' (did you mean 'swing'?)"),
        (34, 36, "evaluation.outcomes.swung_later.when", "unknown name 'slash'"),
    ], found
    with pytest.raises(FSMValidationError) as info:
        load_task(text, "tasks/toy_swing.plan.yaml", CATALOG)
    assert str(info.value).splitlines()[0] == (
        "tasks/toy_swing.plan.yaml:18:25: termination: unknown name 'swng' (did you mean "
        "'swing'?)")


@pytest.mark.parametrize("reward, column, message", [  # column: within the expression
    ('"1.0 if action == 3 else 0.0"', 8, "'action' (the action taken) can only be compared"),
    ('"1.0 if action > walk else 0.0"', 8, "'action' (the action taken) can only be compared"),
    ('"swing * 2.0"', 1, "'swing' is an action; compare the action taken with it"),
    ('"1.0 if action == swing == walk else 0.0"', 8, "'action' (the action taken)"),
    ('"1.0 if action == action else 0.0"', 8, "'action' (the action taken)"),
])
def test_action_names_are_only_compared_with_the_action_taken(reward, column, message):
    text = TOY.replace("GAMMA", "0.9").replace("OUTCOMES", SWING_NOW)
    text = text.replace('"1.0 if action == swing else (2.0 if distance_to(goal) < 0.3 else '
                        '0.0)"', reward)
    found = errors(text)
    assert found[0][:3] == (17, 9 + column, "reward") and message in found[0][3], found


def test_action_names_may_not_shadow_built_in_names_or_goals():
    text = TOY.replace("GAMMA", "0.9").replace("OUTCOMES", SWING_NOW)
    found = errors(text.replace("  turn_left:", "  speed:").replace("  turn_right:", "  goal:"))
    assert [(f[0], f[2]) for f in found] == [(6, "actions.speed"), (7, "actions.goal")]
    assert "'speed' is a built-in name" in found[0][3] and "a goal's name" in found[1][3]
    found = errors(text.replace("  goal: {region", "  action: {region"))
    assert any(f[2] == "goals.action" and "'action' is a built-in name" in f[3] for f in found)


def test_misuses_and_indices_follow_the_expression_compiler_columns():
    names = ["walk", "swing"]
    assert action_misuses("action == swing or swing != action", names) == []
    assert action_misuses("  swing + 1 > 2", names) == [
        (3, "'swing' is an action; compare the action taken with it: action == swing")]
    task = toy(0.9)
    assert with_action_indices("action == swing and\ntime <= 0.5", task) == (
        "action == 3 and time <= 0.5")
    assert with_action_indices(" walk != action", task) == " 0 != action"
    assert with_action_indices("fallen", task) == "fallen"


# ----------------------------------------------------------------------------- the DAC-MDP

def test_relabelled_rewards_and_terminations_follow_the_action_taken(data, relabelled):
    task = toy(0.9)
    swing = task.action_names.index("swing")
    swung = relabelled.a == swing
    assert 0.15 < swung.mean() < 0.35  # a quarter of the random actions
    np.testing.assert_array_equal(relabelled.r[swung], 1.0)
    assert relabelled.done[swung].all()
    reached = np.linalg.norm(relabelled.raw["root_pos2"][:, :2] - relabelled.raw["goal"],
                             axis=1) < 0.3
    np.testing.assert_array_equal(relabelled.r[~swung], np.where(reached[~swung], 2.0, 0.0))
    np.testing.assert_array_equal(relabelled.done[~swung], reached[~swung])
    assert reached[~swung].any()
    # The MDP's swing rewards are the data's, less the distance cost; swinging ends it.
    mdp = build_mdp(relabelled, task.dacmdp)
    terminal = mdp.terminal
    assert np.all(mdp.next_state[:-1, swing] == terminal)
    assert np.all(mdp.reward[:-1, swing] <= 1.0)
    assert np.all(mdp.reward[:-1, swing] > 0.95)


def _q_at_start(relabelled, gamma, distance=3.0):
    task = toy(gamma)
    mdp = build_mdp(relabelled, task.dacmdp)
    policy = lift_policy(mdp, solve(mdp, gamma=gamma))
    return task, policy.q_values(np.array([distance, 0.0]))


def test_low_discount_takes_the_immediate_swing_high_discount_the_far_goal(relabelled):
    task, q_low = _q_at_start(relabelled, 0.9)
    _, q_high = _q_at_start(relabelled, 0.999)
    swing, walk = task.action_names.index("swing"), task.action_names.index("walk")
    assert q_low[swing] == pytest.approx(1.0, abs=0.05)
    assert q_high[swing] == pytest.approx(1.0, abs=0.05)
    # At 0.9 the goal (2 * 0.9^12 = 0.56) is worth less than a swing a decision later: the
    # best walk is worth exactly that, 0.9 * 1.
    assert int(np.argmax(q_low)) == swing
    assert q_low[walk] == pytest.approx(0.9 * q_low[swing], abs=0.01)
    assert int(np.argmax(q_high)) == walk and q_high[walk] > 1.6  # 2 * 0.999^12 = 1.98
    # Next to the goal even gamma 0.9 walks: 2 * 0.9 > 1.
    _, q_near = _q_at_start(relabelled, 0.9, distance=0.5)
    assert int(np.argmax(q_near)) == walk


# ----------------------------------------------------------------------------- the plan's FSM

def run(task, out, **kwargs):
    return plan_cli.run_plan(task, out, make_standin(), REGISTRY, "standin", progress=False,
                             log=lambda message: None, episode_plots=False, **kwargs)


@pytest.fixture(scope="module")
def plans(tmp_path_factory):
    low_dir, high_dir = tmp_path_factory.mktemp("c1"), tmp_path_factory.mktemp("c2")
    low, high = toy(0.9, SWING_NOW), toy(0.999, GOAL_FIRST)
    low_summary = run(low, low_dir)
    high_summary = run(high, high_dir, data_path=low_dir / "data.npz")  # the same data
    return (low, low_dir, low_summary), (high, high_dir, high_summary)


def test_gamma_09_swings_at_the_first_decision_and_0999_reaches_the_goal_first(plans):
    (_, _, low), (_, _, high) = plans
    assert high["data"]["reused"] and high["data"]["fingerprint"] == low["data"]["fingerprint"]
    assert low["outcomes"] == {"swung_at_once": 3, "swung_later": 0, "reached": 0,
                               "timeout": 0}
    assert low["success_rate"] == 1.0
    for episode in low["episodes"]:
        assert episode["end_time"] == pytest.approx(0.1)  # the first tick of the first decision
        assert episode["decisions"] == {"swing": 1}
    assert high["outcomes"] == {"reached": 3, "swung": 0, "timeout": 0}
    assert high["success_rate"] == 1.0
    for episode in high["episodes"]:
        assert "swing" not in episode["decisions"]
        assert episode["goal_distance"]["goal"]["final"] < 0.3
    assert high["ended_farther"] == {"goal": 0.0}


def test_the_fsm_records_the_policy_choice_in_a_variable(plans):
    (low, low_dir, _), _ = plans
    text = (low_dir / "plan.fsm.yaml").read_text()
    catalog = catalog_from_plan(REGISTRY, low_dir, CATALOG)
    machine = fsm_io.load(text, "plan.fsm.yaml", catalog=catalog)
    assert machine == plan_machine(low)
    assert fsm_io.dump(machine) == text
    decide = machine.states["decide"]
    assert machine.variables["action"] == -1.0
    assert decide.on_entry[0].values["action"] == f"{POLICY_FUNCTION}(goal)"
    assert decide.directive.args["action"] == "action"
    assert builder_arguments(low) == ["action", "pos", "heading", "goal"]
    guards = {t.to: t.guard for t in decide.transitions}
    assert guards["swung_at_once"] == "action == 3 and time <= 0.5"
    assert machine.states["swung_at_once"].description == (
        "outcome: action == swing and time <= 0.5")
    # policy_action is the planner's: the standard functions alone refuse the file.
    with pytest.raises(FSMValidationError, match=f"unknown function '{POLICY_FUNCTION}'"):
        fsm_io.load(text, "plan.fsm.yaml")
    # The variable is what the builder builds: one swing, then the outcome.
    executor = PointMassBatch(n=1)
    record = Runner(machine, executor, catalog).run_episode(5)
    assert record.final_state == "swung_at_once" and record.end_time == pytest.approx(0.1)
    assert executor.units[0].directives[0].kind == "combine"
    assert catalog.registry["policy"].counts == {"swing": 1}


def test_a_task_whose_outcomes_ignore_the_action_keeps_the_plain_fsm(relabelled):
    task = toy(0.999, GOAL_FIRST.split("\n")[0])  # only `reached`
    assert not task.outcomes_read_action
    machine = plan_machine(task)
    assert "action" not in machine.variables
    assert "action" not in machine.states["decide"].directive.args
    fsm_io.load(fsm_io.dump(machine))  # the standard functions suffice
    mdp = build_mdp(relabelled, task.dacmdp)
    policy = lift_policy(mdp, solve(mdp, gamma=task.gamma))
    catalog = plan_catalog(REGISTRY, policy, task)
    record = Runner(machine, PointMassBatch(n=1), catalog).run_episode(0)
    assert record.final_state == "reached"


def test_outcomes_plot_and_summary_files(plans):
    (_, low_dir, low), (_, high_dir, _) = plans
    for folder in (low_dir, high_dir):
        assert (folder / "outcomes.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert json.loads((folder / "summary.json").read_text())["files"]["outcomes"] == \
            "outcomes.png"
    policy = LiftedPolicy.load(low_dir / "policy.npz")
    assert policy.action_names == ["walk", "turn_left", "turn_right", "swing"]


def _env(x, y):
    return humanoid_env(HumanoidState(time=1.0, root_pos=np.array([x, y, 0.9]), heading=0.0,
                                      root_vel=np.zeros(3), fallen=False))
