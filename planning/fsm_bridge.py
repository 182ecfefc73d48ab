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

`registry_with_policy(base, lifted_policy, task)` is the registry to run the machine with.
FSM directive arguments are expressions, so the policy file cannot be one of them; the
machine's description names it, and `registry_from_plan(base, plan_dir)` loads a plan
folder written by `mhc plan` (policy.npz + task.plan.yaml).
"""
from __future__ import annotations

import inspect
from collections import Counter
from pathlib import Path
from typing import Any, Callable, Mapping

import numpy as np

from fsm.compiler import Catalog
from fsm.expr import HUMANOID_NAMES, Type, as_runtime_value
from fsm.model import Directive, Machine, SetVariables, Start, State, Transition, value_source
from planning.policy import LiftedPolicy
from planning.task import DECIDE_STATE, PlanTask, load_task_file

POLICY_BUILDER = "policy"
SNAPSHOT_PREFIX = "at_"
_ZERO = {Type.NUMBER: 0.0, Type.BOOL: False, Type.VEC2: [0.0, 0.0], Type.VEC3: [0.0, 0.0, 0.0]}


class PlannedAction:
    """The `policy` directive builder: humanoid snapshot -> features -> action -> directive."""

    def __init__(self, policy: LiftedPolicy, task: PlanTask,
                 registry: Mapping[str, Callable[..., Any]]):
        if policy.feature_names != task.feature_names:
            raise ValueError(f"the policy's features {policy.feature_names} are not the "
                             f"task's {task.feature_names}")
        if policy.action_names != task.action_names:
            raise ValueError(f"the policy's actions {policy.action_names} are not the "
                             f"task's {task.action_names}")
        self.policy, self.task, self.registry = policy, task, registry
        self.argument_names = builder_arguments(task)
        # FSM validation reads the signature: every snapshot name and goal is required.
        self.__signature__ = inspect.Signature(
            [inspect.Parameter(n, inspect.Parameter.KEYWORD_ONLY) for n in self.argument_names])
        self.counts: Counter[str] = Counter()  # decisions per action name
        self.last: tuple[np.ndarray, str] | None = None  # (features, action) of the last one

    def __call__(self, **values: Any) -> Any:
        env = {name: as_runtime_value(v) for name, v in values.items()}
        features = self.task.features_of(env)
        action = int(self.policy.act(features))
        name = self.task.action_names[action]
        self.counts[name] += 1
        self.last = (features, name)
        return self.task.directive(action, env, self.registry)


def builder_arguments(task: PlanTask) -> list[str]:
    """The `policy` builder's arguments: humanoid names read (HUMANOID_NAMES order), goals."""
    return [n for n in HUMANOID_NAMES if n in task.compiled.state_names] + task.goal_names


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


def registry_from_plan(base_registry: Mapping[str, Callable[..., Any]], plan_dir: str | Path,
                       catalog: Catalog = Catalog()) -> dict[str, Any]:
    """The registry for `plan_dir/plan.fsm.yaml`, from the folder's policy.npz and task copy."""
    plan_dir = Path(plan_dir)
    task = load_task_file(plan_dir / "task.plan.yaml", catalog)
    return registry_with_policy(base_registry, LiftedPolicy.load(plan_dir / "policy.npz"), task)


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
    args: dict[str, Any] = {n: prefix + n for n in snapshot}
    args.update({g: g for g in task.goal_names})
    period = float(task.decision_period)
    transitions = [Transition(o.name, o.when) for o in task.evaluation.outcomes]
    transitions.append(Transition(DECIDE_STATE, f"time_in_state >= {period!r}"))
    decide = State(
        name=DECIDE_STATE,
        description=(f"every {period:g} s the DAC-MDP policy ({policy_file}) picks one of "
                     f"{', '.join(task.action_names)} from the features "
                     f"{', '.join(task.feature_names)}"),
        directive=Directive(POLICY_BUILDER, args),
        on_entry=[SetVariables({prefix + n: n for n in snapshot})] if snapshot else [],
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
                     f"planning.fsm_bridge.registry_with_policy (policy file {policy_file})."
                     + (f" {task.description}" if task.description else "")),
        initial=DECIDE_STATE,
        states=states,
        parameters={g.name: [float(v) for v in g.eval] for g in task.goals.values()},
        variables={prefix + n: _ZERO[HUMANOID_NAMES[n]] for n in snapshot},
        start=Start(position=[float(v) if not isinstance(v, str) else v for v in position]
                    if isinstance(position, (list, tuple)) else value_source(position),
                    heading=(float(start.heading) if isinstance(start.heading, (int, float))
                             else value_source(start.heading)),
                    pose=start.pose),
        tick=decision_tick(period, control_dt),
        timeout=float(task.evaluation.timeout))
