"""Planning tasks in YAML: the demo files, the model, and every validation error with its place."""
import math
from pathlib import Path

import numpy as np
import pytest

from fsm.compiler import Catalog
from fsm.diagnostics import FSMValidationError
from fsm.expr import humanoid_env
from mhc_core.directives.builders import REGISTRY as REAL_REGISTRY
from mhc_core.directives.directive import Directive as RealDirective
from mhc_core.executor_api import HumanoidState
from planning.dacmdp import DACMDPConfig
from planning.task import (TaskValidationError, fingerprint, load_task, load_task_file,
                           names_read)
from test_fsm_standins import CATALOG, REAL_CLIPS, REGISTRY

TASKS = Path(__file__).resolve().parent.parent / "tasks"
DEMOS = ["b1_reach_goal", "b2_avoid_goal", "b3_discount_low", "b3_discount_high",
         "c1_swing_now", "c2_goal_first"]
REAL = Catalog(registry=REAL_REGISTRY, clips=REAL_CLIPS or None)

MINIMAL = """\
decision_period: 0.5
gamma: 0.9
actions:
  walk: {joystick: {velocity: 1.0, heading: "heading"}}
  stand: {joystick: {velocity: 0.0, heading: "heading"}}
goals:
  goal: {region: [[-4, 4], [-3, 3]], eval: [2.0, 1.0]}
features:
  gx: "local_x(goal)"
  gy: "local_y(goal)"
reward: "-distance_to(goal)"
termination: "distance_to(goal) < 0.5"
collection: {n_humanoids: 2, episodes: 1, steps: 3}
evaluation:
  outcomes:
    reached: {when: "distance_to(goal) < 0.5", success: true}
"""


def env_at(x, y, heading, vx=0.0, vy=0.0, fallen=False, **goals):
    state = HumanoidState(time=1.0, root_pos=np.array([x, y, 0.9]), heading=heading,
                          root_vel=np.array([vx, vy, 0.0]), fallen=fallen)
    return {**humanoid_env(state), **{k: np.array(v, float) for k, v in goals.items()}}


def errors(text, catalog=CATALOG):
    with pytest.raises(TaskValidationError) as info:
        load_task(text, "task.plan.yaml", catalog)
    return info.value.diagnostics


# ----------------------------------------------------------------------------- the demos

@pytest.mark.parametrize("name", DEMOS)
def test_demo_tasks_validate_against_the_real_builders(name):
    task = load_task_file(TASKS / f"{name}.plan.yaml", REAL)
    assert task.name == name
    assert task.action_names == ["walk", "run", "turn_left", "turn_right", "stand", "swing"]
    assert all(n.endswith(("_x", "_y")) or n == "speed" for n in task.feature_names)
    assert any(o.success for o in task.evaluation.outcomes)


def test_demos_share_their_data_and_differ_in_reward_or_discount():
    tasks = {n: load_task_file(TASKS / f"{n}.plan.yaml", CATALOG) for n in DEMOS}
    prints = {fingerprint(t.collection_settings("mhc")) for t in tasks.values()}
    assert len(prints) == 1  # one collection serves all six (zero-shot reuse)
    b1, b2 = tasks["b1_reach_goal"], tasks["b2_avoid_goal"]
    env = env_at(0, 0, 0, goal=[3.0, 0.0])
    assert b2.reward_of(env) == pytest.approx(-b1.reward_of(env))
    assert b2.reward_of(env_at(3, 0.2, 0, goal=[3.0, 0.0])) == -1.0
    low, high = tasks["b3_discount_low"], tasks["b3_discount_high"]
    assert (low.gamma, high.gamma) == (0.5, 0.99)
    assert low.features == high.features and low.reward == high.reward
    assert low.goals == high.goals
    # The swing pays and ends the episode in c1/c2 only; elsewhere it is one more way to stand.
    swing, walk = "swing", "walk"
    for name in ("b1_reach_goal", "b2_avoid_goal"):
        task = tasks[name]
        assert task.reward_of(env, swing) == task.reward_of(env, walk) == task.reward_of(env)
        assert not task.terminated(env, swing)
    c1, c2 = tasks["c1_swing_now"], tasks["c2_goal_first"]
    assert (c1.gamma, c2.gamma) == (0.7, 0.999)
    assert c1.reward == c2.reward and c1.termination == c2.termination
    at_goal = env_at(3, 0.2, 0, goal=[3.0, 0.0])
    for task in (c1, c2):
        assert task.reward_of(env, swing) == 1.0 and task.terminated(env, swing)
        assert task.reward_of(at_goal, walk) == 3.0 and task.terminated(at_goal, walk)
        assert task.reward_of(env, walk) == pytest.approx(-0.06)
        assert not task.terminated(env, walk)


def test_minimal_task_defaults_and_model():
    task = load_task(MINIMAL, "tasks/reach.plan.yaml")
    assert task.name == "reach"  # from the file name
    assert task.dacmdp == DACMDPConfig(gamma=0.9)
    assert task.relabel_copies == 32 and task.relabel_seed == 0
    assert task.goals["goal"].frame == "humanoid"
    assert task.collection.poses == (None,) and task.collection.seed == 0
    assert task.evaluation.episodes == 10 and task.evaluation.timeout == 30.0
    assert task.evaluation.heatmap.goal == "goal"  # the first goal, over its region
    assert task.evaluation.heatmap.x == (-4.0, 4.0) and task.evaluation.heatmap.y == (-3, 3)
    # local_x/local_y read pos and heading; the policy builder needs them.
    assert task.compiled.state_names == {"pos", "heading"}
    assert names_read(task.compiled.features[0]) == {"goal", "pos", "heading"}


def test_features_reward_termination_and_directives_evaluate_in_the_heading_frame():
    task = load_task(MINIMAL)
    env = env_at(1.0, 1.0, math.pi / 2, goal=[1.0, 3.0])  # the goal 2 m straight ahead
    np.testing.assert_allclose(task.features_of(env), [2.0, 0.0], atol=1e-12)
    assert task.reward_of(env) == pytest.approx(-2.0)
    assert not task.terminated(env)
    assert task.terminated(env_at(1.0, 2.7, 0.0, goal=[1.0, 3.0]))
    directive = task.directive(0, env, REGISTRY)
    assert directive.kind == "joystick"
    assert directive.args["velocity"] == 1.0 and directive.args["heading"] == math.pi / 2
    real = task.directive(0, env, REAL_REGISTRY)  # the real builder takes the same arguments
    assert isinstance(real, RealDirective) and "v=1.00" in real.label


def test_goal_values_and_overrides():
    task = load_task(MINIMAL)
    assert task.goal_values([1, 2])["goal"].tolist() == [1.0, 2.0]
    with pytest.raises(ValueError, match="expected 2 goal coordinates"):
        task.goal_values([1, 2, 3])
    changed = task.with_overrides(episodes=7, seed=3, eval_episodes=2)
    assert (changed.collection.episodes, changed.collection.seed) == (7, 3)
    assert changed.evaluation.episodes == 2 and task.collection.episodes == 1


def test_fingerprint_follows_what_the_motion_depends_on():
    base = load_task(MINIMAL)

    def fp(text=MINIMAL, executor="mhc:abc"):
        return fingerprint(load_task(text).collection_settings(executor))
    assert fp() == fingerprint(base.collection_settings("mhc:abc"))
    same = [MINIMAL.replace('"-distance_to(goal)"', '"1 - distance_to(goal)"'),
            MINIMAL.replace("gamma: 0.9", "gamma: 0.5"),
            MINIMAL.replace("[[-4, 4], [-3, 3]]", "[[-1, 1], [-1, 1]]")]
    for text in same:
        assert fp(text) == fp()
    different = [MINIMAL.replace("decision_period: 0.5", "decision_period: 0.4"),
                 MINIMAL.replace("velocity: 1.0", "velocity: 1.5"),
                 MINIMAL.replace("steps: 3", "steps: 4")]
    for text in different:
        assert fp(text) != fp()
    assert fp(executor="mhc:other") != fp()


# ----------------------------------------------------------------------------- validation

BROKEN = """\
name: broken
decision_period: fast
gamam: 0.9
gamma: 0.95
actions:
  walk: {joystick: {velocity: 1.0, heading: "heading + 0.0"}}
  seek: {joystick: {velocity: 1.0, heading: "heading_to(goal)"}}
  hop: {jump: {height: 1.0}}
  spin: {joystick: {velocity: 1.0, turn: 0.5}}
goals:
  goal: {region: [[-5, 5], [3, -3]], eval: [1.0, 2.0]}
  speed: {region: [[-1, 1], [-1, 1]], eval: [0.0, 0.0]}
features:
  gx: "local_x(goal)"
  gy: "local_y(gaol)"
  noisy: "uniform(0, 1)"
reward: "distance_to(goal) < 0.5"
termination: "distance_to(goal)"
dacmdp: {k: 0, weighting: cosine}
collection:
  n_humanoids: 4
  episodes: 1
  steps: 10
  start: {heading: "uniform(-pi)"}
evaluation:
  outcomes:
    decide: {when: "distance_to(goal) < 0.5", success: true}
    fell: {when: "fallen + 1"}
  heatmap: {goal: target}
"""


def test_every_problem_is_reported_at_once_with_line_and_column():
    found = [(d.line, d.column, d.field, d.message) for d in errors(BROKEN)]
    expected = [
        (2, 18, "decision_period", "expected number, got 'fast'"),
        (3, 1, "gamam", "unknown field 'gamam' (did you mean 'gamma'?)"),
        (7, 46, "actions.seek.joystick.heading", "without goals; 'goal' is not available"),
        (8, 9, "actions.hop.jump", "unknown directive 'jump'"),
        (9, 36, "actions.spin.joystick.turn", "joystick() has no argument 'turn'"),
        (11, 28, "goals.goal.region[1]", "empty y range [3, -3]"),
        (12, 3, "goals.speed", "'speed' is a built-in name"),
        (15, 16, "features.gy", "unknown name 'gaol' (did you mean 'goal'?)"),
        (16, 11, "features.noisy", "uniform() draws random numbers"),
        (17, 10, "reward", "expected number, got bool"),
        (18, 15, "termination", "expected bool, got number"),
        (19, 13, "dacmdp.k", "0 is less than the minimum of 1"),
        (19, 27, "dacmdp.weighting", "'cosine' is not one of"),
        (24, 21, "collection.start.heading", "uniform() takes 2 argument(s), got 1"),
        (27, 5, "evaluation.outcomes.decide", "the decision state's name"),
        (28, 28, "evaluation.outcomes.fell.when", "cannot apply '+' to bool and number"),
        (29, 19, "evaluation.heatmap.goal", "unknown goal 'target'"),
    ]
    assert len(found) == len(expected), "\n".join(map(str, found))
    for (line, column, field, message), want in zip(found, expected):
        assert (line, column, field) == want[:3]
        assert want[3] in message, (want, message)


def test_errors_print_as_file_line_column_and_are_fsm_validation_errors():
    with pytest.raises(FSMValidationError) as info:
        load_task(BROKEN, "tasks/broken.plan.yaml", CATALOG)
    first = str(info.value).splitlines()[0]
    assert first == "tasks/broken.plan.yaml:2:18: decision_period: expected number, got 'fast'"


def test_missing_required_fields_are_named():
    found = errors("decision_period: 0.5\n")
    messages = [d.message for d in found]
    for name in ("actions", "features", "reward", "termination", "gamma", "collection",
                 "evaluation"):
        assert f"'{name}' is a required property" in messages
    assert all((d.line, d.column, d.field) == (1, 1, "(task)") for d in found)


def test_yaml_errors_duplicate_keys_and_non_mappings():
    yaml_error, = errors("actions: {walk: [\n")
    assert yaml_error.field == "(yaml)" and yaml_error.line == 2
    duplicate = [d for d in errors(MINIMAL + "gamma: 0.5\n") if "duplicate" in d.message]
    assert duplicate[0].line == 17 and "first defined on line 2" in duplicate[0].message
    empty, = errors("")
    assert empty.message == "the file is empty"
    listed, = errors("- 1\n- 2\n")
    assert listed.message == "the file must be a mapping of fields"


def test_directive_argument_types_come_from_the_builder_signature():
    text = MINIMAL.replace('velocity: 1.0, heading: "heading"', 'velocity: "fallen"')
    found, = errors(text)
    assert (found.line, found.column, found.field) == (4, 32, "actions.walk.joystick.velocity")
    assert found.message == "expected number, got bool: fallen"


def test_goal_names_and_feature_names_may_not_collide():
    text = MINIMAL.replace('  gy: "local_y(goal)"', '  goal: "local_y(goal)"')
    found, = errors(text)
    assert (found.line, found.field) == (10, "features.goal")
    assert "a goal's name" in found.message


def test_heat_map_needs_a_goal():
    text = MINIMAL.split("goals:")[0] + """features:
  s: speed
reward: 0
termination: false
collection: {n_humanoids: 1, episodes: 1, steps: 1}
evaluation:
  outcomes: {fell: {when: fallen}}
  heatmap: {resolution: 10}
"""
    found, = errors(text)
    assert found.field == "evaluation.heatmap" and "needs a goal" in found.message
    task = load_task(text.replace("  heatmap: {resolution: 10}\n", ""))
    assert task.evaluation.heatmap is None and task.goals == {}
