"""Running machines on an executor (mhc_core.executor_api.Executor).

Each tick: the active leaf state's directive arguments are evaluated (so "heading toward
the goal" tracks), the directive runs for `tick` seconds, then transitions are evaluated,
innermost machine first, first true guard winning. Events of that step are visible to the
guards of that tick. While a state's arguments do not change the runner hands the executor
the *same* directive object (nested ones included), and a fresh one on every state entry,
so an executor can tell "continue this clip" from "start it again".
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Mapping, Sequence

import numpy as np

from mhc_core.machine import describe

from .compiler import (Catalog, CompiledDirective, CompiledLog, CompiledMachine,
                       CompiledTransition, compile_machine)
from .expr import RNG_KEY, CompiledExpr, as_runtime_value, humanoid_env, type_of_value
from .model import Machine
from .validate import check

_EPS = 1e-9  # float slack when comparing accumulated simulation times


@dataclass
class TransitionEvent:
    time: float
    machine: str  # "go_to" or, inside a sub-machine, "patrol/leg_a"
    source: str | None  # None for the initial state's entry
    target: str
    guard: str

    def to_dict(self) -> dict[str, Any]:
        return {"time": self.time, "machine": self.machine, "from": self.source,
                "to": self.target, "guard": self.guard}


@dataclass
class Trajectory:
    time: list[float] = field(default_factory=list)
    position: list[list[float]] = field(default_factory=list)  # (x, y, z) of the pelvis
    heading: list[float] = field(default_factory=list)
    state: list[str] = field(default_factory=list)  # active state path, e.g. "leg_a/walk"
    qpos: list[np.ndarray] = field(default_factory=list)  # when the executor provides it

    def to_dict(self) -> dict[str, Any]:
        return {"time": self.time, "position": self.position, "heading": self.heading,
                "state": self.state}


@dataclass
class EpisodeRecord:
    """Everything about one episode; what render hooks receive."""

    machine: str
    seed: int
    success: bool
    final_state: str | None
    reason: str  # "final" or "timeout"
    end_time: float
    parameters: dict[str, Any]
    transitions: list[TransitionEvent]
    trajectory: Trajectory
    messages: list[dict[str, Any]]  # from log actions

    def states_entered(self) -> list[str]:
        """Every state entered at least once, as paths from the top machine ("leg/walk"): what a
        milestone on the way (A1's "fall": at the goal) needs to be counted apart from success."""
        paths = {"/".join([*t.machine.split("/")[1:], t.target]) for t in self.transitions}
        return sorted(paths)

    def summary(self) -> dict[str, Any]:
        return {"seed": self.seed, "success": self.success, "final_state": self.final_state,
                "reason": self.reason, "end_time": self.end_time,
                "transitions": sum(t.source is not None for t in self.transitions),
                "states_entered": self.states_entered()}


RenderHook = Callable[[EpisodeRecord, Path], Any]


@dataclass(frozen=True)
class RunConfig:
    seeds: Sequence[int] = (0,)
    overrides: Mapping[str, Any] = field(default_factory=dict)  # parameter -> value
    out_dir: Path | None = None  # where episode folders and summary.json go
    hooks: Sequence[RenderHook] = ()  # e.g. fsm.plot.render_run, called per episode
    per_seed: Callable[[int], Mapping[str, Any]] | None = None  # extra overrides drawn per episode


@dataclass
class BatchResult:
    records: list[EpisodeRecord]
    summary: dict[str, Any]


class Runner:
    """Runs one validated machine on one executor, any number of episodes."""

    def __init__(self, machine: Machine, executor: Any, catalog: Catalog):
        if catalog.registry is None:
            raise ValueError("running a machine needs a directive registry in the catalog")
        check(machine, catalog)
        self.compiled, _ = compile_machine(machine, catalog)
        self.machine, self.executor, self.registry = machine, executor, catalog.registry
        self.tick = machine.tick
        steps = self.tick / executor.control_dt
        if round(steps) < 1 or abs(steps - round(steps)) > 1e-6:
            raise ValueError(f"tick {self.tick} s is not a multiple of the executor's "
                             f"control_dt {executor.control_dt} s")

    def run_episode(self, seed: int, overrides: Mapping[str, Any] | None = None) -> EpisodeRecord:
        return _Episode(self, seed, parameter_values(self.machine, overrides or {})).run()


def parameter_values(machine: Machine, overrides: Mapping[str, Any]) -> dict[str, Any]:
    """The machine's parameters with `overrides` applied; refuses unknown names and types."""
    types = machine.parameter_types()
    values = dict(machine.parameters)
    for name, value in overrides.items():
        if name not in types:
            raise ValueError(f"unknown parameter '{name}' (known: {', '.join(types) or 'none'})")
        if type_of_value(value) != types[name]:
            raise ValueError(f"parameter '{name}' is a {types[name]}, got {value!r}")
        values[name] = value
    return values


def run_batch(machine: Machine, executor: Any, catalog: Catalog,
              config: RunConfig = RunConfig()) -> BatchResult:
    """One episode per seed; writes episode folders and summary.json when out_dir is set."""
    runner = Runner(machine, executor, catalog)
    records = []
    for index, seed in enumerate(config.seeds):
        overrides = {**config.overrides, **(config.per_seed(seed) if config.per_seed else {})}
        record = runner.run_episode(seed, overrides)
        records.append(record)
        if config.out_dir is not None:
            episode_dir = Path(config.out_dir) / f"episode_{index:03d}"
            write_episode(record, episode_dir)
            for hook in config.hooks:
                hook(record, episode_dir)
    summary = summarize(machine, records)
    summary["computer"] = describe()  # "machine" is the state machine here
    if config.out_dir is not None:
        (Path(config.out_dir) / "summary.json").write_text(json.dumps(summary, indent=2))
    return BatchResult(records, summary)


def summarize(machine: Machine, records: Sequence[EpisodeRecord]) -> dict[str, Any]:
    successes = [r for r in records if r.success]
    episodes = [r.summary() for r in records]
    entered = [set(e["states_entered"]) for e in episodes]
    return {
        "machine": machine.name,
        "success_rate": len(successes) / len(records) if records else 0.0,
        "n_episodes": len(records),
        "n_success": len(successes),
        "mean_success_time": (float(np.mean([r.end_time for r in successes]))
                              if successes else None),
        # the fraction of episodes that entered each state at least once
        "entered_rate": {state: sum(state in e for e in entered) / len(records)
                         for state in sorted(set().union(*entered))},
        "episodes": episodes,
    }


def write_episode(record: EpisodeRecord, directory: Path) -> None:
    """transitions.jsonl (one JSON object a line), messages.jsonl, trajectory.json."""
    directory.mkdir(parents=True, exist_ok=True)
    _write_jsonl(directory / "transitions.jsonl", [t.to_dict() for t in record.transitions])
    _write_jsonl(directory / "messages.jsonl", record.messages)
    trajectory = {**record.summary(), "machine": record.machine,
                  "parameters": record.parameters, **record.trajectory.to_dict()}
    (directory / "trajectory.json").write_text(json.dumps(trajectory))
    if record.trajectory.qpos:
        np.save(directory / "qpos.npy", np.stack(record.trajectory.qpos))


def _write_jsonl(path: Path, rows: list[dict]) -> None:
    path.write_text("".join(json.dumps(row) + "\n" for row in rows))


# ----------------------------------------------------------------------------- one episode

@dataclass
class _Instance:
    """A running (sub-)machine."""

    compiled: CompiledMachine
    path: str
    values: dict[str, Any]  # parameters and variables
    started: float
    state: str = ""
    entered: float = 0.0
    sub: "_Instance | None" = None
    done: bool = False
    success: bool = False
    cache: dict = field(default_factory=dict)  # directive objects of the current activation


class _Episode:
    def __init__(self, runner: Runner, seed: int, parameters: dict[str, Any]):
        self.runner, self.seed, self.parameters = runner, seed, parameters
        self.rng = np.random.default_rng(seed)
        self.transitions: list[TransitionEvent] = []
        self.messages: list[dict[str, Any]] = []
        self.trajectory = Trajectory()
        self.last_directive: Any = None

    @property
    def now(self) -> float:
        return self.humanoid["time"]

    def run(self) -> EpisodeRecord:
        runner, compiled = self.runner, self.runner.compiled
        start_env = {**{k: as_runtime_value(v) for k, v in self.parameters.items()},
                     RNG_KEY: self.rng}
        position = compiled.start_position.evaluate(start_env)
        state = runner.executor.reset(
            seed=self.seed, position=tuple(float(v) for v in position),
            heading=float(compiled.start_heading.evaluate(start_env)),
            pose=runner.machine.start.pose)
        self.humanoid = humanoid_env(state)
        root = self.start_machine(compiled, self.parameters, runner.machine.name)
        self.record(root, state)
        while not root.done and self.now < runner.machine.timeout - _EPS:
            result = runner.executor.execute(self.directive(root), runner.tick)
            self.humanoid = humanoid_env(result.state, result.events)
            self.record(root, result.state)
            self.step(root)
        return EpisodeRecord(
            machine=runner.machine.name, seed=self.seed, success=root.done and root.success,
            final_state=root.state if root.done else None,
            reason="final" if root.done else "timeout", end_time=self.now,
            parameters={k: _jsonable(v) for k, v in self.parameters.items()},
            transitions=self.transitions, trajectory=self.trajectory, messages=self.messages)

    def record(self, root: _Instance, state: Any) -> None:
        t = self.trajectory
        t.time.append(self.now)
        t.position.append([float(v) for v in self.humanoid["pos"]])
        t.heading.append(self.humanoid["heading"])
        t.state.append(_active_path(root))
        if getattr(state, "qpos", None) is not None:
            t.qpos.append(np.asarray(state.qpos))

    # --- machines and states
    def start_machine(self, compiled: CompiledMachine, parameters: Mapping[str, Any],
                      path: str) -> _Instance:
        machine = compiled.machine
        values = {k: as_runtime_value(v) for k, v in {**machine.parameters, **parameters}.items()}
        values.update({k: as_runtime_value(v) for k, v in machine.variables.items()})
        instance = _Instance(compiled, path, values, started=self.now)
        self.transitions.append(TransitionEvent(self.now, path, None, machine.initial, "initial"))
        self.enter(instance, machine.initial)
        return instance

    def enter(self, inst: _Instance, name: str) -> None:
        inst.state, inst.entered, inst.cache = name, self.now, {}
        compiled_state = inst.compiled.states[name]
        self.act(inst, compiled_state.on_entry)
        if compiled_state.machine is not None:
            env = self.env(inst)
            arguments = {k: e.evaluate(env) for k, e in compiled_state.arguments.items()}
            inst.sub = self.start_machine(compiled_state.machine, arguments, f"{inst.path}/{name}")
        if compiled_state.state.final:
            inst.done, inst.success = True, compiled_state.state.success

    def exit(self, inst: _Instance) -> None:
        if inst.sub is not None:
            self.exit(inst.sub)
            inst.sub = None
        self.act(inst, inst.compiled.states[inst.state].on_exit)

    def step(self, inst: _Instance) -> None:
        """Evaluate transitions, the sub-machine's first (so guards see sub_done at once)."""
        sub = inst.sub
        if sub is not None and not sub.done:
            self.step(sub)
            if not sub.done and self.now - sub.started >= sub.compiled.machine.timeout - _EPS:
                sub.done, sub.success = True, False
                self.message(sub, "sub-machine timed out")
        env = self.env(inst)
        for transition in inst.compiled.states[inst.state].transitions:
            if transition.guard.evaluate(env):
                self.fire(inst, transition)
                return

    def fire(self, inst: _Instance, transition: CompiledTransition) -> None:
        self.transitions.append(TransitionEvent(self.now, inst.path, inst.state, transition.to,
                                                transition.label))
        self.exit(inst)
        self.enter(inst, transition.to)

    def env(self, inst: _Instance) -> dict[str, Any]:
        env = {**self.humanoid, **inst.values,
               "time_in_state": round(self.now - inst.entered, 9),  # see humanoid_env's time
               RNG_KEY: self.rng}
        if inst.sub is not None:
            env["sub_done"], env["sub_success"] = inst.sub.done, inst.sub.success
        return env

    # --- actions
    def act(self, inst: _Instance, actions: list) -> None:
        for action in actions:
            env = self.env(inst)
            if isinstance(action, CompiledLog):
                self.message(inst, "".join(p if isinstance(p, str) else _format(p.evaluate(env))
                                           for p in action.parts))
            else:  # all right-hand sides see the values before the assignment
                new = {name: e.evaluate(env) for name, e in action.assignments}
                inst.values.update(new)

    def message(self, inst: _Instance, text: str) -> None:
        self.messages.append({"time": self.now, "machine": inst.path, "state": inst.state,
                              "message": text})

    # --- directives
    def directive(self, inst: _Instance) -> Any:
        if inst.sub is not None:
            return self.directive(inst.sub)
        compiled = inst.compiled.states[inst.state].directive
        if compiled is None:  # a finished sub-machine waiting for its parent to move on
            directive = self.idle(inst)
        else:
            directive = self.build(compiled, self.env(inst), inst.cache, ())
        self.last_directive = directive
        return directive

    def idle(self, inst: _Instance) -> Any:
        if "idle" not in self.runner.registry:
            return self.last_directive
        if ("idle",) not in inst.cache:
            inst.cache[("idle",)] = ({}, self.runner.registry["idle"]())
        return inst.cache[("idle",)][1]

    def build(self, compiled: CompiledDirective, env: Mapping[str, Any], cache: dict,
              path: tuple) -> Any:
        kwargs = {}
        for name, arg in compiled.args.items():
            if isinstance(arg, CompiledDirective):
                kwargs[name] = self.build(arg, env, cache, path + (name,))
            elif isinstance(arg, CompiledExpr):
                kwargs[name] = arg.evaluate(env)
            else:
                kwargs[name] = arg  # a resolved name (clip)
        previous = cache.get(path)
        if previous is not None and _same_arguments(previous[0], kwargs):
            return previous[1]
        directive = self.runner.registry[compiled.builder](**kwargs)
        cache[path] = (kwargs, directive)
        return directive


def _same_arguments(a: dict[str, Any], b: dict[str, Any]) -> bool:
    if a.keys() != b.keys():
        return False
    for key, value in a.items():
        other = b[key]
        if isinstance(value, np.ndarray) or isinstance(other, np.ndarray):
            if not np.array_equal(value, other):
                return False
        elif isinstance(value, (int, float, str, bool)) or value is None:
            if value != other:
                return False
        elif value is not other:  # nested directives: cached, so identity tells
            return False
    return True


def _active_path(inst: _Instance) -> str:
    return inst.state if inst.sub is None else f"{inst.state}/{_active_path(inst.sub)}"


def _format(value: Any) -> str:
    if isinstance(value, np.ndarray):
        return "(" + ", ".join(f"{v:.3g}" for v in value) + ")"
    if isinstance(value, float):
        return f"{value:.3g}" if math.isfinite(value) else str(value)
    return str(value)


def _jsonable(value: Any) -> Any:
    return [float(v) for v in value] if isinstance(value, (list, tuple, np.ndarray)) else value
