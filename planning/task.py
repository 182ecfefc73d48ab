"""Planning tasks declared in YAML (`*.plan.yaml`, JSON Schema in planning/task_schema.json).

A task names the abstract actions (directives, their arguments expressions evaluated against
the humanoid's state when an action is chosen) and those of them the plan may choose
(`plan_actions`: the data cover all), how long each is held (`decision_period`), the
state abstraction (named feature expressions), reward and termination (expressions of the
state *after* a decision period and of the action taken: `action == swing`), the discount, the
DAC-MDP hyper-parameters, how data are collected and relabelled, and how the plan is
evaluated. docs/planning.md describes the format.

Loading validates everything at once, like the FSM loader, and reuses its machinery: YAML is
composed with fsm.loader.compose (positions of every node), schema errors are described by
fsm.loader._describe, expressions and directives are compiled by fsm.compiler's
_MachineCompiler, and problems are fsm.diagnostics.Diagnostic (file:line:col: field: message).
"""
from __future__ import annotations

import ast
import dataclasses
import hashlib
import json
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Any, Iterable, Mapping, Sequence

import jsonschema
import numpy as np

from fsm.compiler import Catalog, CompiledDirective, _MachineCompiler
from fsm.diagnostics import Diagnostic, FSMValidationError, SourceMap, diagnose, suggestion
from fsm.expr import (BOOL, CONSTANTS, HUMANOID_NAMES, NUMBER, RNG_KEY, STANDARD_FUNCTIONS,
                      CompiledExpr, FunctionSig, Type)
from fsm.loader import _describe, _directive, compose
from fsm.model import STATE_NAMES, Directive, Machine, value_source
from planning.dacmdp import DACMDPConfig

SCHEMA_PATH = Path(__file__).with_name("task_schema.json")
TASK_SUFFIX = ".plan.yaml"
FINGERPRINT_VERSION = 1
DECIDE_STATE = "decide"  # the compiled FSM's decision state; outcomes may not use the name
# Rewards, terminations and outcomes may read the action taken (the one held over the decision
# period): `action`, compared with an action's name, `action == swing` (action names are
# numbers there: their index in `actions`). The expression language has no strings.
ACTION_NAME = "action"

# Features, rewards, terminations and action arguments must be functions of the state, so
# the seeded draws (random, uniform, choice) are left out; start poses may use them.
PLANNER_FUNCTIONS: Mapping[str, FunctionSig] = {
    name: sig for name, sig in STANDARD_FUNCTIONS.items() if RNG_KEY not in sig.requires}
RESERVED_NAMES = {*HUMANOID_NAMES, *STATE_NAMES, *CONSTANTS, *STANDARD_FUNCTIONS, ACTION_NAME}


class TaskValidationError(FSMValidationError):
    """Every problem found in a task file, raised once with all of them."""


@lru_cache(maxsize=1)
def schema_validator() -> jsonschema.Draft202012Validator:
    return jsonschema.Draft202012Validator(json.loads(SCHEMA_PATH.read_text()))


# ----------------------------------------------------------------------------- the model

@dataclass(frozen=True)
class Goal:
    """A vec2 parameter the state, reward and termination may read; relabelled after collection."""

    name: str
    region: tuple[tuple[float, float], tuple[float, float]]  # (x range, y range) relabelled in
    eval: tuple[float, float]  # its value (world frame) in the evaluation episodes
    frame: str = "humanoid"  # region relative to the humanoid at each decision, or "world"


@dataclass(frozen=True)
class Start:
    position: Any = (0.0, 0.0)  # vec2 or an expression (seeded draws allowed)
    heading: Any = "uniform(-pi, pi)"
    pose: str | None = None


@dataclass(frozen=True)
class Collection:
    n_humanoids: int
    episodes: int
    steps: int  # decisions per episode
    seed: int = 0
    start: Start = Start()
    poses: tuple[str | None, ...] = (None,)  # cycled over the humanoids; None: standing

    def to_dict(self) -> dict[str, Any]:
        return {"n_humanoids": self.n_humanoids, "episodes": self.episodes,
                "steps": self.steps, "seed": self.seed,
                "start": {"position": _plain(self.start.position),
                          "heading": _plain(self.start.heading)},
                "poses": list(self.poses)}


@dataclass(frozen=True)
class Outcome:
    name: str
    when: str  # a guard over the humanoid, the goals and `action` (the action being held)
    success: bool = False
    reads_action: bool = False  # `when` reads `action`: the plan's FSM records its choices


@dataclass(frozen=True)
class Heatmap:
    goal: str | None  # the goal that varies (the others keep their eval values)
    x: tuple[float, float]
    y: tuple[float, float]
    resolution: int = 41


@dataclass(frozen=True)
class Evaluation:
    outcomes: tuple[Outcome, ...]
    episodes: int = 10
    seed: int = 1000
    timeout: float = 30.0
    start: Start = Start()
    heatmap: Heatmap | None = None


@dataclass
class CompiledTask:
    features: list[CompiledExpr]
    reward: CompiledExpr
    termination: CompiledExpr
    actions: list[CompiledDirective]
    state_names: frozenset[str]  # humanoid names the features and action arguments read
    feature_state_names: frozenset[str] = frozenset()  # humanoid names the features read


@dataclass
class PlanTask:
    name: str
    description: str
    decision_period: float
    gamma: float
    actions: dict[str, Directive]  # name -> directive, arguments as written
    plan_actions: list[str]  # the actions the plan may choose (default all), `actions` order
    goals: dict[str, Goal]
    features: dict[str, str]  # name -> expression source
    reward: str
    termination: str
    dacmdp: DACMDPConfig
    collection: Collection
    relabel_copies: int  # relabelled copies of the data (relabel.goals)
    relabel_seed: int
    evaluation: Evaluation
    action_data: dict[str, Any] = field(repr=False)  # the actions as YAML data (fingerprint)
    compiled: CompiledTask = field(repr=False, compare=False)
    file: str = "<string>"
    text: str = field(default="", repr=False, compare=False)  # the source, copied to plans

    @property
    def action_names(self) -> list[str]:
        return list(self.actions)

    @property
    def feature_names(self) -> list[str]:
        return list(self.features)

    @property
    def goal_names(self) -> list[str]:
        return list(self.goals)

    @property
    def outcomes_read_action(self) -> bool:
        return any(o.reads_action for o in self.evaluation.outcomes)

    def action_indices(self, names: Sequence[str]) -> np.ndarray:
        """The task's index of each named action (a policy over `plan_actions` -> the task's)."""
        return np.array([self.action_index(name) for name in names], dtype=int)

    def action_index(self, action: int | str) -> int:
        """An action's index from its index or name."""
        if isinstance(action, str):
            if action not in self.actions:
                raise ValueError(f"unknown action '{action}'"
                                 + suggestion(action, self.actions))
            return self.action_names.index(action)
        index = int(action)
        if not 0 <= index < len(self.actions):
            raise ValueError(f"action index {index} out of range for {len(self.actions)} "
                             f"actions")
        return index

    def action_env(self, action: int | str | None = None) -> dict[str, float]:
        """What rewards, terminations and outcomes read about actions: every action's name
        (its index) and, given the action taken, `action`."""
        env = {name: float(i) for i, name in enumerate(self.actions)}
        if action is not None:
            env[ACTION_NAME] = float(self.action_index(action))
        return env

    # --- evaluation against a humanoid env (fsm.expr.humanoid_env + goal values)
    def features_of(self, env: Mapping[str, Any]) -> np.ndarray:
        return np.array([e.evaluate(env) for e in self.compiled.features], dtype=np.float64)

    def reward_of(self, env: Mapping[str, Any], action: int | str | None = None) -> float:
        """The reward of a transition ending in `env` (the next state) after `action`."""
        return float(self.compiled.reward.evaluate(self._with_action(env, action)))

    def terminated(self, env: Mapping[str, Any], action: int | str | None = None) -> bool:
        """Whether a transition ending in `env` after `action` ends the episode."""
        return bool(self.compiled.termination.evaluate(self._with_action(env, action)))

    def _with_action(self, env: Mapping[str, Any], action: int | str | None
                     ) -> Mapping[str, Any]:
        if action is None and ACTION_NAME in env:
            return env  # relabelling's envs carry the action (and the names) already
        return {**env, **self.action_env(action)}

    def directive(self, action: int, env: Mapping[str, Any], registry: Mapping[str, Any]) -> Any:
        """The directive of action `action` with its arguments evaluated in `env`."""
        return build_directive(self.compiled.actions[action], env, registry)

    def goal_values(self, vector: Sequence[float]) -> dict[str, np.ndarray]:
        """A packed goal vector (2 numbers per goal, declaration order) as name -> vec2."""
        vector = np.asarray(vector, dtype=np.float64).reshape(-1)
        if vector.shape != (2 * len(self.goals),):
            raise ValueError(f"expected {2 * len(self.goals)} goal coordinates "
                             f"({', '.join(self.goals) or 'no goals'}), got {vector.shape[0]}")
        return {name: vector[2 * i:2 * i + 2].copy() for i, name in enumerate(self.goals)}

    def eval_goal_vector(self) -> np.ndarray:
        return np.array([c for g in self.goals.values() for c in g.eval], dtype=np.float64)

    # --- data identity
    def collection_settings(self, executor_id: str) -> dict[str, Any]:
        """What the collected motion depends on: actions, decision period, collection, executor.

        Features, rewards, goals, gamma and plan_actions are not in it: data collected for one
        task serve every task that shares these (reach / avoid / discount demos, zero-shot).
        """
        return {"fingerprint_version": FINGERPRINT_VERSION,
                "decision_period": self.decision_period, "actions": self.action_data,
                "collection": self.collection.to_dict(), "executor": executor_id}

    def with_overrides(self, episodes: int | None = None, seed: int | None = None,
                       eval_episodes: int | None = None) -> "PlanTask":
        collection = self.collection
        if episodes is not None:
            collection = dataclasses.replace(collection, episodes=int(episodes))
        if seed is not None:
            collection = dataclasses.replace(collection, seed=int(seed))
        evaluation = self.evaluation
        if eval_episodes is not None:
            evaluation = dataclasses.replace(evaluation, episodes=int(eval_episodes))
        return dataclasses.replace(self, collection=collection, evaluation=evaluation)


def fingerprint(settings: Mapping[str, Any]) -> str:
    text = json.dumps(settings, sort_keys=True, separators=(",", ":"), default=_plain)
    return hashlib.sha256(text.encode()).hexdigest()


def build_directive(compiled: CompiledDirective, env: Mapping[str, Any],
                    registry: Mapping[str, Any]) -> Any:
    kwargs = {}
    for name, arg in compiled.args.items():
        if isinstance(arg, CompiledDirective):
            kwargs[name] = build_directive(arg, env, registry)
        elif isinstance(arg, CompiledExpr):
            kwargs[name] = arg.evaluate(env)
        else:
            kwargs[name] = arg  # a resolved name (a clip)
    return registry[compiled.builder](**kwargs)


def names_read(expr: CompiledExpr, functions: Mapping[str, FunctionSig] = PLANNER_FUNCTIONS
               ) -> set[str]:
    """The env names an expression reads, those its functions read (pos, heading) included."""
    names = set(expr.names)
    for node in ast.walk(ast.parse(expr.source.replace("\n", " ").strip(), mode="eval")):
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Name):
            sig = functions.get(node.func.id)
            if sig is not None:
                names.update(r for r in sig.requires if r != RNG_KEY)
    return names


def _directive_exprs(compiled: CompiledDirective) -> Iterable[tuple[tuple, CompiledExpr]]:
    for name, arg in compiled.args.items():
        if isinstance(arg, CompiledDirective):
            for path, expr in _directive_exprs(arg):
                yield (name, arg.builder) + path, expr
        elif isinstance(arg, CompiledExpr):
            yield (name,), arg


def _plain(value: Any) -> Any:
    if isinstance(value, (tuple, list, np.ndarray)):
        return [_plain(v) for v in value]
    if isinstance(value, np.generic):
        return value.item()
    return value


# ----------------------------------------------------------------------------- loading

def load_task(text: str, file: str = "<string>", catalog: Catalog = Catalog()) -> PlanTask:
    """A task from YAML text; raises TaskValidationError listing every problem.

    `catalog` checks the actions' directives (builders, arguments, clip names) like FSM files;
    its `functions` are ignored (the planner's expressions use PLANNER_FUNCTIONS).
    """
    data, source, diagnostics = compose(text, file)
    if not isinstance(data, dict):
        if data is not None:
            diagnostics.append(diagnose(source, (), "the file must be a mapping of fields"))
        raise TaskValidationError(_renamed(diagnostics))
    for error in schema_validator().iter_errors(data):
        for path, message, at_key in _describe(error):
            diagnostics.append(diagnose(source, path, message, at_key=at_key))
    task = _Builder(data, source, catalog, diagnostics, file, text).task()
    if diagnostics:
        raise TaskValidationError(_renamed(diagnostics))
    return task


def load_task_file(path: str | Path, catalog: Catalog = Catalog()) -> PlanTask:
    path = Path(path)
    return load_task(path.read_text(), str(path), catalog)


def _renamed(diagnostics: list[Diagnostic]) -> list[Diagnostic]:
    return [dataclasses.replace(d, field="(task)") if d.field == "(machine)" else d
            for d in diagnostics]


def _default_name(file: str) -> str:
    name = Path(file).name
    return name[:-len(TASK_SUFFIX)] if name.endswith(TASK_SUFFIX) else Path(name).stem or "task"


def _number(value: Any, default: Any) -> Any:
    ok = isinstance(value, (int, float)) and not isinstance(value, bool)
    return float(value) if ok else default


def _integer(value: Any, default: int) -> int:
    return value if isinstance(value, int) and not isinstance(value, bool) else default


def _mapping(value: Any) -> dict:
    return value if isinstance(value, dict) else {}


def _pair(value: Any) -> tuple[float, float] | None:
    if (isinstance(value, list) and len(value) == 2
            and all(_number(v, None) is not None for v in value)):
        return float(value[0]), float(value[1])
    return None


class _Builder:
    """Schema-checked (or partly broken) data -> PlanTask, reporting the semantic problems."""

    def __init__(self, data: dict, source: SourceMap, catalog: Catalog,
                 diagnostics: list[Diagnostic], file: str, text: str):
        self.data, self.source, self.diagnostics = data, source, diagnostics
        self.file, self.text = file, text
        name = data.get("name") if isinstance(data.get("name"), str) else _default_name(file)
        self.name = name
        holder = Machine(name=name, initial="", states={}, source=source)
        # One compiler for the state expressions (no seeded draws), one for start poses.
        self.compiler = _MachineCompiler(holder, dataclasses.replace(catalog, functions=PLANNER_FUNCTIONS))
        self.start_compiler = _MachineCompiler(holder, dataclasses.replace(catalog, functions=STANDARD_FUNCTIONS))

    def report(self, path: tuple, message: str, at_key: bool = False) -> None:
        self.diagnostics.append(diagnose(self.source, path, message, at_key=at_key))

    def flush(self, compiler: _MachineCompiler) -> None:
        for d in compiler.diagnostics:
            name = d.message.split("'")[1] if d.message.startswith("unknown function '") \
                else None
            if name in STANDARD_FUNCTIONS and name not in PLANNER_FUNCTIONS:
                d = dataclasses.replace(d, message=(
                    f"{name}() draws random numbers; features, rewards, terminations, "
                    f"outcomes and action arguments must be functions of the state"))
            self.diagnostics.append(d)
        compiler.diagnostics = []

    def task(self) -> PlanTask:
        data = self.data
        goals = self.goals(_mapping(data.get("goals")))
        names = {**HUMANOID_NAMES, **{g: Type.VEC2 for g in goals}}
        self.action_names = self.check_action_names(_mapping(data.get("actions")), goals)
        # Rewards, terminations and outcomes also see the action taken and the actions' names.
        acted = {**{a: Type.NUMBER for a in self.action_names}, **names,
                 ACTION_NAME: Type.NUMBER}
        features, compiled_features = {}, []
        for fname, value in _mapping(data.get("features")).items():
            if fname in goals:
                self.report(("features", fname), f"'{fname}' is a goal's name", at_key=True)
            compiled = self.compiler.expr(value, ("features", fname), names, NUMBER)
            features[fname] = value_source(value) if value is not None else ""
            compiled_features.append(compiled)
        reward_value = data.get("reward", 0.0)
        reward = self.acted_expr(reward_value, ("reward",), acted, NUMBER)
        termination_value = data.get("termination", False)
        termination = self.acted_expr(termination_value, ("termination",), acted, BOOL)
        actions, compiled_actions = self.actions(_mapping(data.get("actions")), goals)
        self.flush(self.compiler)
        task = PlanTask(
            name=self.name,
            description=data.get("description") if isinstance(data.get("description"),
                                                              str) else "",
            decision_period=_number(data.get("decision_period"), 0.5),
            gamma=_number(data.get("gamma"), 0.95),
            actions=actions, goals=goals, features=features,
            plan_actions=self.plan_actions(data.get("plan_actions"),
                                           _mapping(data.get("actions"))),
            reward=value_source(reward_value), termination=value_source(termination_value),
            dacmdp=self.dacmdp(_mapping(data.get("dacmdp")), data.get("gamma")),
            collection=self.collection(_mapping(data.get("collection"))),
            relabel_copies=_integer(_mapping(data.get("relabel")).get("goals"), 32),
            relabel_seed=_integer(_mapping(data.get("relabel")).get("seed"), 0),
            evaluation=self.evaluation(_mapping(data.get("evaluation")), goals, acted),
            action_data=_plain(_mapping(data.get("actions"))),
            compiled=None,  # type: ignore[arg-type]
            file=self.file, text=self.text)
        parts = [*compiled_features, reward, termination, *compiled_actions]
        if all(p is not None for p in parts) and compiled_features and compiled_actions:
            state_names = set()
            for expr in compiled_features:
                state_names |= names_read(expr)
            for action in compiled_actions:
                for _, expr in _directive_exprs(action):
                    state_names |= names_read(expr)
            feature_names = set()
            for expr in compiled_features:
                feature_names |= names_read(expr)
            task.compiled = CompiledTask(compiled_features, reward, termination,
                                         compiled_actions,
                                         frozenset(state_names & set(HUMANOID_NAMES)),
                                         frozenset(feature_names & set(HUMANOID_NAMES)))
        return task

    # --- the action taken, in rewards, terminations and outcomes
    def check_action_names(self, raw: dict, goals: Mapping[str, Goal]) -> list[str]:
        """The actions' names, which are names in rewards, terminations and outcomes; those
        that would shadow a built-in name or a goal are reported and left out there."""
        usable = []
        for name in raw:
            if not isinstance(name, str):
                continue  # reported by the schema
            if name in RESERVED_NAMES or name in goals:
                what = "a goal's name" if name in goals else "a built-in name"
                self.report(("actions", name),
                            f"'{name}' is {what}; actions are names in rewards, terminations "
                            f"and outcomes (action == {name}): choose another", at_key=True)
            else:
                usable.append(name)
        return usable

    def plan_actions(self, raw: Any, actions: Mapping[str, Any]) -> list[str]:
        """The actions the plan may choose, in `actions` order: all of them unless
        `plan_actions` names some (an empty list and non-names are the schema's to report)."""
        if not isinstance(raw, list):
            return list(actions)
        listed: dict[str, int] = {}
        for i, name in enumerate(raw):
            if not isinstance(name, str):
                continue
            if name in listed:
                self.report(("plan_actions", i), f"'{name}' is listed twice (first as "
                                                 f"plan_actions[{listed[name]}])")
            elif name not in actions:
                self.report(("plan_actions", i), f"unknown action '{name}'"
                            + suggestion(name, actions))
            else:
                listed[name] = i
        return [name for name in actions if name in listed] or list(actions)

    def acted_expr(self, value: Any, path: tuple, names: Mapping[str, Type],
                   expected: frozenset[Type]) -> CompiledExpr | None:
        """An expression that may compare the action taken with actions' names."""
        before = len(self.compiler.diagnostics)
        compiled = self.compiler.expr(value, path, names, expected)
        if compiled is not None and len(self.compiler.diagnostics) == before:
            for column, message in action_misuses(value_source(value), self.action_names):
                where = {"expr_column": column} if isinstance(value, str) else {}
                self.diagnostics.append(diagnose(self.source, path, message, **where))
        return compiled

    # --- sections
    def goals(self, raw: dict) -> dict[str, Goal]:
        goals = {}
        for name, spec in raw.items():
            spec = _mapping(spec)
            if name in RESERVED_NAMES:
                self.report(("goals", name), f"'{name}' is a built-in name; choose another",
                            at_key=True)
            region = spec.get("region")
            ranges = [_pair(r) for r in region] if isinstance(region, list) else []
            for axis, r in zip("xy", ranges):
                if r is not None and not r[0] < r[1]:
                    self.report(("goals", name, "region", "xy".index(axis)),
                                f"empty {axis} range [{r[0]:g}, {r[1]:g}]: the lower bound "
                                f"must be below the upper")
            value = _pair(spec.get("eval"))
            frame = spec.get("frame") if spec.get("frame") in ("humanoid", "world") \
                else "humanoid"
            if len(ranges) == 2 and all(ranges) and value is not None:
                goals[name] = Goal(name, (ranges[0], ranges[1]), value, frame)
            else:
                goals[name] = Goal(name, ((-1.0, 1.0), (-1.0, 1.0)), (0.0, 0.0))
        return goals

    def actions(self, raw: dict, goals: Mapping[str, Goal]
                ) -> tuple[dict[str, Directive], list[CompiledDirective]]:
        # Action arguments are evaluated while data are collected, without goals: reading one
        # is an error, reported with a clearer message than "unknown name".
        names = {**HUMANOID_NAMES, **{g: Type.VEC2 for g in goals}}
        actions, compiled = {}, []
        for name, value in raw.items():
            directive = _directive(value)
            if directive is None:
                continue  # reported by the schema
            actions[name] = directive
            result = self.compiler.directive(directive, ("actions", name), names)
            bad = False
            for path, expr in _directive_exprs(result):
                used = sorted(set(expr.names) & set(goals))
                if used:
                    bad = True
                    self.report(("actions", name, directive.builder) + path,
                                f"action arguments are evaluated while data are collected, "
                                f"without goals; '{used[0]}' is not available here")
            if not bad and not any(a is None for _, a in _directive_args(result)):
                compiled.append(result)
            else:
                compiled.append(None)  # type: ignore[arg-type]
        return actions, compiled

    def dacmdp(self, raw: dict, gamma: Any) -> DACMDPConfig:
        values = {k: raw[k] for k in ("k", "C", "k_pi", "weighting", "scale") if k in raw}
        if "C" in values and _number(values["C"], None) is not None:
            values["C"] = float(values["C"])
        gamma = _number(gamma, 0.95)
        try:
            return DACMDPConfig(gamma=gamma if 0 <= gamma < 1 else 0.95, **values)
        except (TypeError, ValueError) as exc:
            if not any(d.field.startswith("dacmdp") for d in self.diagnostics):
                self.report(("dacmdp",), str(exc))
            return DACMDPConfig(gamma=gamma if 0 <= gamma < 1 else 0.95)

    def start(self, raw: dict, path: tuple, names: Mapping[str, Type]) -> Start:
        position = raw.get("position", [0.0, 0.0])
        heading = raw.get("heading", "uniform(-pi, pi)")
        self.start_compiler.expr(position, path + ("position",), names, frozenset({Type.VEC2}))
        self.start_compiler.expr(heading, path + ("heading",), names, NUMBER)
        self.flush(self.start_compiler)
        pose = raw.get("pose") if isinstance(raw.get("pose"), str) else None
        return Start(tuple(position) if isinstance(position, list) else position, heading, pose)

    def collection(self, raw: dict) -> Collection:
        poses = raw.get("poses")
        poses = tuple(p if isinstance(p, str) else None for p in poses) if isinstance(
            poses, list) and poses else (None,)
        return Collection(
            n_humanoids=_integer(raw.get("n_humanoids"), 1),
            episodes=_integer(raw.get("episodes"), 1),
            steps=_integer(raw.get("steps"), 1),
            seed=_integer(raw.get("seed"), 0),
            start=self.start(_mapping(raw.get("start")), ("collection", "start"), {}),
            poses=poses)

    def evaluation(self, raw: dict, goals: Mapping[str, Goal],
                   names: Mapping[str, Type]) -> Evaluation:
        goal_types = {g: Type.VEC2 for g in goals}
        outcomes = []
        for name, spec in _mapping(raw.get("outcomes")).items():
            spec = _mapping(spec)
            path = ("evaluation", "outcomes", name)
            if name == DECIDE_STATE or name in goals:
                what = "the decision state's name" if name == DECIDE_STATE else "a goal's name"
                self.report(path, f"'{name}' is {what}; choose another", at_key=True)
            when = spec.get("when", False)
            compiled = self.acted_expr(when, path + ("when",), names, BOOL)
            reads = compiled is not None and ACTION_NAME in compiled.names
            outcomes.append(Outcome(name, value_source(when), spec.get("success") is True,
                                    reads))
        self.flush(self.compiler)
        heatmap = None
        raw_map = raw.get("heatmap")
        if goals or raw_map is not None:
            heatmap = self.heatmap(_mapping(raw_map), goals)
        start = self.start(_mapping(raw.get("start")), ("evaluation", "start"), goal_types)
        return Evaluation(outcomes=tuple(outcomes),
                          episodes=_integer(raw.get("episodes"), 10),
                          seed=_integer(raw.get("seed"), 1000),
                          timeout=_number(raw.get("timeout"), 30.0),
                          start=start, heatmap=heatmap)

    def heatmap(self, raw: dict, goals: Mapping[str, Goal]) -> Heatmap | None:
        path = ("evaluation", "heatmap")
        goal = raw.get("goal", next(iter(goals), None))
        if goal is None:
            self.report(path, "a heat map over goal positions needs a goal; declare 'goals'",
                        at_key=True)
            return None
        if goal not in goals:
            self.report(path + ("goal",), f"unknown goal '{goal}'" + suggestion(goal, goals))
            return None
        ranges = {}
        for axis in "xy":
            r = _pair(raw.get(axis)) or goals[goal].region["xy".index(axis)]
            if not r[0] < r[1]:
                self.report(path + (axis,), f"empty {axis} range [{r[0]:g}, {r[1]:g}]")
            ranges[axis] = r
        return Heatmap(goal, ranges["x"], ranges["y"], _integer(raw.get("resolution"), 41))


def _name_spans(source: str) -> tuple[str, int, ast.AST] | None:
    """(the flattened source, its indent, the parsed tree), as fsm.expr.compile_expr sees it."""
    flat = source.replace("\n", " ")
    stripped = flat.lstrip()
    try:
        tree = ast.parse(stripped, mode="eval")
    except SyntaxError:
        return None
    return flat, len(flat) - len(stripped), tree


def _column(flat: str, indent: int, node: ast.AST) -> int:
    """fsm.expr's 1-based column of a node (ast offsets count UTF-8 bytes)."""
    prefix = flat[indent:].encode()[:node.col_offset].decode(errors="ignore")
    return indent + len(prefix) + 1


def action_misuses(source: str, action_names: Sequence[str]) -> list[tuple[int, str]]:
    """(column, message) for every use of `action` or an action's name other than comparing
    the two with == or != (`action == swing`): they are numbers only so that the comparison
    type-checks."""
    parsed = _name_spans(source)
    if parsed is None:
        return []
    flat, indent, tree = parsed
    actions = set(action_names)

    def named(node: ast.AST, names: set[str]) -> bool:
        return isinstance(node, ast.Name) and node.id in names

    fine: set[int] = set()
    for node in ast.walk(tree):
        if (isinstance(node, ast.Compare) and len(node.ops) == 1
                and isinstance(node.ops[0], (ast.Eq, ast.NotEq))):
            pair = (node.left, node.comparators[0])
            for one, other in (pair, pair[::-1]):
                if named(one, {ACTION_NAME}) and named(other, actions):
                    fine |= {id(one), id(other)}
    out = []
    for node in ast.walk(tree):
        if not isinstance(node, ast.Name) or id(node) in fine:
            continue
        example = next(iter(action_names), "walk")
        if node.id == ACTION_NAME:
            out.append((_column(flat, indent, node),
                        f"'{ACTION_NAME}' (the action taken) can only be compared with an "
                        f"action's name: {ACTION_NAME} == {example}"))
        elif node.id in actions:
            out.append((_column(flat, indent, node),
                        f"'{node.id}' is an action; compare the action taken with it: "
                        f"{ACTION_NAME} == {node.id}"))
    return sorted(out)


def with_action_indices(source: str, task: "PlanTask") -> str:
    """`source` with every action's name replaced by its index (`action == swing` ->
    `action == 5`), for the plan's FSM, where `action` is a number variable."""
    parsed = _name_spans(source)
    if parsed is None:
        return source
    flat, indent, tree = parsed
    spans = sorted(((n.col_offset, n.end_col_offset, task.action_names.index(n.id))
                    for n in ast.walk(tree)
                    if isinstance(n, ast.Name) and n.id in task.actions), reverse=True)
    text = flat[indent:].encode()
    for start, end, index in spans:
        text = text[:start] + str(index).encode() + text[end:]
    return flat[:indent] + text.decode()


def _directive_args(compiled: CompiledDirective) -> Iterable[tuple[str, Any]]:
    for name, arg in compiled.args.items():
        if isinstance(arg, CompiledDirective):
            yield from _directive_args(arg)
        else:
            yield name, arg
