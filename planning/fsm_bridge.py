"""A solved plan as a machine of the FSM engine, and the directive builder its decisions use.

`plan_machine(task, ...)` builds fsm.model objects (write them with fsm.io.dump):

    decide:                      # the decision state
      on_entry: [set: {at_pos: pos, at_heading: heading, ...}]     # the state at decision time
      directive: {policy: {pos: at_pos, heading: at_heading, ..., goal: goal}}
      transitions: [<one per outcome: its guard>, {to: decide, guard: time_in_state >= period}]
    <outcome>: {final: true, success: ...}

Entering `decide` snapshots the humanoid names the task's features and action arguments read
into variables; the `policy` directive reads only those, so the FSM runner builds it once per
entry and hands the executor the same directive object until the self-transition re-enters
`decide` one decision period later: the chosen action is held exactly `decision_period` s,
as in the collected data. The `policy` builder (PlannedAction) turns the snapshot into the
task's features, asks the lifted DAC-MDP policy for an action and returns that action's
directive from the base registry, its arguments evaluated on the snapshot.

A task whose outcomes read the action taken (`swung: {when: "action == swing"}`) gets the
choice into the machine, where guards can see it: a variable `action` that entering `decide`
sets to the policy's choice with the function `policy_action(<goals>)` (the lifted policy at
the task's features of the current state), and the `policy` directive builds that action
instead of choosing itself. Guards read action names as their indices (`action == 5`).

    decide:
      on_entry: [set: {at_heading: heading, ..., action: "policy_action(goal)"}]
      directive: {policy: {action: action, heading: at_heading, ..., goal: goal}}

A task planning with some of its actions (`plan_actions`) has a policy over those only,
indexed among them; the builder and `policy_action` translate its choice into the task's
index (its place in `actions`), which is what guards, rewards and outcomes compare with.

`registry_with_policy(base, lifted_policy, task)` is the registry to run the machine with,
`plan_catalog(base, lifted_policy, task, clips)` the catalog (that registry and, for machines
using it, `policy_action`). FSM directive arguments are expressions, so the policy file cannot
be one of them; the machine's description names it, and `registry_from_plan(base, plan_dir)`
and `catalog_from_plan(base, plan_dir)` load a plan folder written by `mhc plan` (policy.npz +
task.plan.yaml).
"""
from __future__ import annotations

import inspect
from collections import Counter
from pathlib import Path
from typing import Any, Callable, Mapping

import numpy as np

from fsm.compiler import Catalog
from fsm.expr import HUMANOID_NAMES, STANDARD_FUNCTIONS, FunctionSig, Type, as_runtime_value
from fsm.model import Directive, Machine, SetVariables, Start, State, Transition, value_source
from planning.policy import LiftedPolicy
from planning.task import (ACTION_NAME, DECIDE_STATE, PlanTask, load_task_file,
                           with_action_indices)

POLICY_BUILDER = "policy"
POLICY_FUNCTION = "policy_action"  # the policy's choice as a number, for `set: {action: ...}`
SNAPSHOT_PREFIX = "at_"
NO_ACTION = -1.0  # the `action` variable before the first decision
_ZERO = {Type.NUMBER: 0.0, Type.BOOL: False, Type.VEC2: [0.0, 0.0], Type.VEC3: [0.0, 0.0, 0.0]}


class PlannedAction:
    """The `policy` directive builder: humanoid snapshot -> features -> action -> directive."""

    def __init__(self, policy: LiftedPolicy, task: PlanTask,
                 registry: Mapping[str, Callable[..., Any]]):
        if policy.feature_names != task.feature_names:
            raise ValueError(f"the policy's features {policy.feature_names} are not the "
                             f"task's {task.feature_names}")
        if policy.action_names != task.plan_actions:
            raise ValueError(f"the policy's actions {policy.action_names} are not the "
                             f"task's plan actions {task.plan_actions}")
        self.policy, self.task, self.registry = policy, task, registry
        # The policy's action i is the task's action_index(policy.action_names[i]).
        self.task_action = task.action_indices(policy.action_names)
        self.argument_names = builder_arguments(task)
        # FSM validation reads the signature: every snapshot name and goal is required.
        self.__signature__ = inspect.Signature(
            [inspect.Parameter(n, inspect.Parameter.KEYWORD_ONLY) for n in self.argument_names])
        self.counts: Counter[str] = Counter()  # decisions per action name
        self.last: tuple[np.ndarray, str] | None = None  # (features, action) of the last one

    def __call__(self, **values: Any) -> Any:
        chosen = values.pop(ACTION_NAME, None)  # the machine's `action`, when it records it
        env = {name: as_runtime_value(v) for name, v in values.items()}
        features = self.task.features_of(env)
        action = self.choose(features) if chosen is None else int(chosen)
        name = self.task.action_names[action]
        self.counts[name] += 1
        self.last = (features, name)
        return self.task.directive(action, env, self.registry)

    def choose(self, features: np.ndarray) -> int:
        """The task's index of the policy's action for these features."""
        return int(self.task_action[int(self.policy.act(features))])

    def function(self) -> FunctionSig:
        """`policy_action(<goals>)`: the task's index of the policy's action at the current
        state."""
        task = self.task
        reads = tuple(n for n in HUMANOID_NAMES if n in task.compiled.feature_state_names)

        def policy_action(env: Mapping[str, Any], *goals: Any) -> float:
            values = {n: env[n] for n in reads}
            values.update(zip(task.goal_names, goals))
            return float(self.choose(task.features_of(values)))
        return FunctionSig(policy_action, tuple(frozenset({Type.VEC2}) for _ in task.goals),
                           Type.NUMBER, requires=reads,
                           doc=f"the index of the action the plan for {task.name} takes here")


def builder_arguments(task: PlanTask) -> list[str]:
    """The `policy` builder's arguments: `action` when the machine records the choice (it does
    when an outcome reads it), humanoid names read (HUMANOID_NAMES order), goals."""
    return (([ACTION_NAME] if task.outcomes_read_action else [])
            + [n for n in HUMANOID_NAMES if n in task.compiled.state_names] + task.goal_names)


def planned_action(policy_file: str | Path, task: PlanTask,
                   registry: Mapping[str, Callable[..., Any]]) -> PlannedAction:
    """The `policy` builder for a policy file (the registry entry a plan's FSM needs)."""
    return PlannedAction(LiftedPolicy.load(policy_file), task, registry)


def registry_with_policy(base_registry: Mapping[str, Callable[..., Any]],
                         lifted_policy: LiftedPolicy, task: PlanTask) -> dict[str, Any]:
    """base_registry plus the `policy` builder that queries `lifted_policy` for `task`."""
    if POLICY_BUILDER in base_registry:
        raise ValueError(f"the base registry already has a '{POLICY_BUILDER}' builder")
    return {**base_registry,
            POLICY_BUILDER: PlannedAction(lifted_policy, task, base_registry)}


def plan_catalog(base_registry: Mapping[str, Callable[..., Any]], lifted_policy: LiftedPolicy,
                 task: PlanTask, clips: frozenset[str] | None = None) -> Catalog:
    """The catalog to load and run the plan's machine with: registry_with_policy's registry
    and the standard functions plus `policy_action` (bound to the same policy)."""
    registry = registry_with_policy(base_registry, lifted_policy, task)
    functions = {**STANDARD_FUNCTIONS, POLICY_FUNCTION: registry[POLICY_BUILDER].function()}
    return Catalog(registry=registry, clips=clips, functions=functions)


def registry_from_plan(base_registry: Mapping[str, Callable[..., Any]], plan_dir: str | Path,
                       catalog: Catalog = Catalog()) -> dict[str, Any]:
    """The registry for `plan_dir/plan.fsm.yaml`, from the folder's policy.npz and task copy."""
    plan_dir = Path(plan_dir)
    task = load_task_file(plan_dir / "task.plan.yaml", catalog)
    return registry_with_policy(base_registry, LiftedPolicy.load(plan_dir / "policy.npz"), task)


def catalog_from_plan(base_registry: Mapping[str, Callable[..., Any]], plan_dir: str | Path,
                      catalog: Catalog = Catalog()) -> Catalog:
    """plan_catalog for a plan folder (policy.npz, task.plan.yaml); `catalog` checks the
    task's directives and gives the clips."""
    plan_dir = Path(plan_dir)
    task = load_task_file(plan_dir / "task.plan.yaml", catalog)
    return plan_catalog(base_registry, LiftedPolicy.load(plan_dir / "policy.npz"), task,
                        catalog.clips)


def _snapshot_prefix(task: PlanTask) -> str:
    prefix, n = SNAPSHOT_PREFIX, 1
    taken = set(task.goals)
    while any(prefix + name in taken for name in HUMANOID_NAMES):
        n += 1
        prefix = f"at{n}_"
    return prefix


def decision_tick(decision_period: float, control_dt: float, max_tick: float = 0.1) -> float:
    """The machine's tick: the longest whole number of control steps <= max_tick that divides
    the decision period (guards are checked every tick, decisions every period)."""
    steps = int(round(decision_period / control_dt))
    if steps < 1 or abs(decision_period / control_dt - steps) > 1e-6:
        raise ValueError(f"decision_period {decision_period} s is not a whole number of "
                         f"control steps ({control_dt:.6g} s)")
    limit = max(1, int(round(max_tick / control_dt + 1e-9)))
    tick_steps = max(d for d in range(1, min(steps, limit) + 1) if steps % d == 0)
    return round(tick_steps * control_dt, 9)


def plan_machine(task: PlanTask, policy_file: str = "policy.npz",
                 control_dt: float = 1.0 / 30.0) -> Machine:
    """The task's plan as an fsm.model.Machine (validated and run like any FSM file)."""
    prefix = _snapshot_prefix(task)
    snapshot = [n for n in builder_arguments(task) if n in HUMANOID_NAMES]
    recorded = task.outcomes_read_action
    args: dict[str, Any] = {ACTION_NAME: ACTION_NAME} if recorded else {}
    args.update({n: prefix + n for n in snapshot})
    args.update({g: g for g in task.goal_names})
    assignments: dict[str, Any] = {prefix + n: n for n in snapshot}
    if recorded:  # the policy's choice, where guards can read it
        assignments[ACTION_NAME] = f"{POLICY_FUNCTION}({', '.join(task.goal_names)})"
    period = float(task.decision_period)
    transitions = [Transition(o.name, with_action_indices(o.when, task) if o.reads_action
                              else o.when) for o in task.evaluation.outcomes]
    transitions.append(Transition(DECIDE_STATE, f"time_in_state >= {period!r}"))
    actions = (", ".join(f"{name} ({task.action_index(name)})" for name in task.plan_actions)
               if recorded else ", ".join(task.plan_actions))
    decide = State(
        name=DECIDE_STATE,
        description=(f"every {period:g} s the DAC-MDP policy ({policy_file}) picks one of "
                     f"{actions} from the features {', '.join(task.feature_names)}"
                     + (f"; '{ACTION_NAME}' holds its index" if recorded else "")),
        directive=Directive(POLICY_BUILDER, args),
        on_entry=[SetVariables(assignments)] if assignments else [],
        transitions=transitions)
    states = {DECIDE_STATE: decide}
    for outcome in task.evaluation.outcomes:
        states[outcome.name] = State(name=outcome.name, final=True, success=outcome.success,
                                     description=f"outcome: {outcome.when}")
    start = task.evaluation.start
    position = start.position
    return Machine(
        name=task.name,
        description=(f"Plan compiled by `mhc plan` from {Path(task.file).name}: run with "
                     + (f"planning.fsm_bridge.plan_catalog (the policy builder and "
                        f"{POLICY_FUNCTION}; policy file {policy_file})." if recorded else
                        f"planning.fsm_bridge.registry_with_policy (policy file "
                        f"{policy_file}).")
                     + (f" {task.description}" if task.description else "")),
        initial=DECIDE_STATE,
        states=states,
        parameters={g.name: [float(v) for v in g.eval] for g in task.goals.values()},
        variables={**{prefix + n: _ZERO[HUMANOID_NAMES[n]] for n in snapshot},
                   **({ACTION_NAME: NO_ACTION} if recorded else {})},
        start=Start(position=[float(v) if not isinstance(v, str) else v for v in position]
                    if isinstance(position, (list, tuple)) else value_source(position),
                    heading=(float(start.heading) if isinstance(start.heading, (int, float))
                             else value_source(start.heading)),
                    pose=start.pose),
        tick=decision_tick(period, control_dt),
        timeout=float(task.evaluation.timeout))
