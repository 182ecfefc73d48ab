"""Data for a planning task: random directive sequences run by the batched MHC executor.

`collect` resets N humanoids (`reset_batch`), then every decision period gives each one a
uniformly random action's directive (arguments evaluated against its state at that moment)
and runs them together (`execute_batch`). Collection knows no goal: the transitions keep the
raw humanoid states before and after each decision (root position, velocity, heading, time,
fall flag and events, qpos/qvel when the executor reports them), and `relabel` turns them
into the task's features, rewards and terminations for many sampled goals afterwards
(hindsight relabelling, dataset.relabel_goals), so one collection serves every task with the
same actions, decision period and collection settings.

Files: `save_collection` / `load_collection` write and read a versioned npz (planning.npz_io)
holding the TransitionDataset fields plus `meta` (JSON: the collection settings and their
fingerprint, which decides whether `mhc plan` may reuse the file).
"""
from __future__ import annotations

import os
import time
from typing import Any, Callable, Mapping, NamedTuple, Sequence

import numpy as np
from tqdm.auto import tqdm

from fsm.expr import RNG_KEY, STANDARD_FUNCTIONS, compile_expr, humanoid_env
from fsm.model import value_source
from mhc_core.executor_api import HumanoidState
from planning.dataset import Relabelling, TransitionDataset, relabel_goals
from planning.npz_io import PlannerFileError, json_field, load_npz, read_json_field, save_npz
from planning.task import PlanTask, fingerprint, names_read

FILE_KIND = "plan_collection"
FORMAT_VERSION = 1
MOTION_FEATURES = ["x", "y", "heading", "speed"]  # the collected file's own (goal-free) state
EVENTS = ("fallen", "clip_finished", "got_up")
# Raw fields humanoid_env needs; each is stored before (name) and after (name + "2").
ENV_FIELDS = ("root_pos", "root_vel", "heading", "time", "fallen",
              *(f"event_{e}" for e in EVENTS))


class Collected(NamedTuple):
    dataset: TransitionDataset  # motion features MOTION_FEATURES, r = 0, done = fell
    meta: dict[str, Any]  # settings, fingerprint, task, executor, timings


# ----------------------------------------------------------------------------- collecting

def _start_values(task: PlanTask, rng: np.random.Generator, n: int
                  ) -> tuple[np.ndarray, np.ndarray]:
    start = task.collection.start
    position = compile_expr(value_source(list(start.position) if isinstance(
        start.position, tuple) else start.position), {}, STANDARD_FUNCTIONS)
    heading = compile_expr(value_source(start.heading), {}, STANDARD_FUNCTIONS)
    env = {RNG_KEY: rng}
    positions = np.array([position.evaluate(env) for _ in range(n)], dtype=np.float64)
    headings = np.array([heading.evaluate(env) for _ in range(n)], dtype=np.float64)
    return positions.reshape(n, 2), headings


def _record(rows: dict[str, list], suffix: str, state: HumanoidState,
            events: frozenset[str]) -> None:
    rows["root_pos" + suffix].append(np.asarray(state.root_pos, np.float64))
    rows["root_vel" + suffix].append(np.asarray(state.root_vel, np.float64))
    rows["heading" + suffix].append(float(state.heading))
    rows["time" + suffix].append(float(state.time))
    rows["fallen" + suffix].append(bool(state.fallen))
    for event in EVENTS:
        rows[f"event_{event}{suffix}"].append(event in events)
    for name in ("qpos", "qvel"):
        value = getattr(state, name, None)
        if value is not None:
            rows[name + suffix].append(np.asarray(value, np.float64))


def collect(task: PlanTask, executor: Any, registry: Mapping[str, Callable[..., Any]],
            progress: bool = True) -> Collected:
    """Run task.collection on a batched executor (reset_batch / execute_batch, n humanoids)."""
    settings = task.collection
    n = int(getattr(executor, "n", settings.n_humanoids))
    if n != settings.n_humanoids:
        raise ValueError(f"the executor runs {n} humanoids, the task's collection "
                         f"{settings.n_humanoids}")
    _check_period(task.decision_period, executor.control_dt)
    poses = [settings.poses[i % len(settings.poses)] for i in range(n)]
    n_actions = len(task.actions)
    rows: dict[str, list] = {name: [] for name in ("a", "episode", "humanoid", "step")}
    rows.update({f + s: [] for f in ENV_FIELDS for s in ("", "2")})
    rows.update({f + s: [] for f in ("qpos", "qvel") for s in ("", "2")})
    started = time.perf_counter()
    bar = tqdm(total=settings.episodes * settings.steps, unit="decision", disable=not progress,
               desc=f"collecting {task.name} ({n} humanoids)")
    try:
        for episode in range(settings.episodes):
            sequence = np.random.SeedSequence([settings.seed, episode])
            rng = np.random.default_rng(sequence)
            positions, headings = _start_values(task, rng, n)
            states = executor.reset_batch(positions, headings, poses,
                                          seed=int(sequence.generate_state(1)[0]))
            events = [frozenset()] * n
            for step in range(settings.steps):
                actions = rng.integers(n_actions, size=n)
                envs = [humanoid_env(s, e) for s, e in zip(states, events)]
                directives = [task.directive(int(a), env, registry)
                              for a, env in zip(actions, envs)]
                results = executor.execute_batch(directives, task.decision_period)
                for i, result in enumerate(results):
                    _record(rows, "", states[i], events[i])
                    _record(rows, "2", result.state, result.events)
                    rows["a"].append(int(actions[i]))
                    rows["episode"].append(episode)
                    rows["humanoid"].append(i)
                    rows["step"].append(step)
                states = [r.state for r in results]
                events = [frozenset(r.events) for r in results]
                bar.update(1)
                bar.set_postfix(fallen=sum(humanoid_env(s, e)["fallen"]
                                           for s, e in zip(states, events)))
    finally:
        bar.close()
    dataset = _motion_dataset(task, rows)
    meta = {"task": task.name, "n_transitions": len(dataset),
            "control_dt": float(executor.control_dt),
            "collect_seconds": round(time.perf_counter() - started, 3)}
    return Collected(dataset, meta)


def _check_period(decision_period: float, control_dt: float) -> None:
    steps = decision_period / control_dt
    if round(steps) < 1 or abs(steps - round(steps)) > 1e-6:
        raise ValueError(f"decision_period {decision_period} s is not a whole number of the "
                         f"executor's control steps ({control_dt:.6g} s)")


def _motion_dataset(task: PlanTask, rows: dict[str, list]) -> TransitionDataset:
    n = len(rows["a"])
    raw = {name: np.asarray(values) for name, values in rows.items()
           if name != "a" and len(values) == n and n > 0}

    def motion(suffix: str) -> np.ndarray:
        pos, vel = raw["root_pos" + suffix], raw["root_vel" + suffix]
        return np.column_stack([pos[:, 0], pos[:, 1], raw["heading" + suffix],
                                np.hypot(vel[:, 0], vel[:, 1])])

    if n == 0:
        raise ValueError("the collection recorded no transitions")
    fell = raw["fallen2"] | raw["event_fallen2"]
    return TransitionDataset(s=motion(""), a=np.asarray(rows["a"]), r=np.zeros(n),
                             s2=motion("2"), done=fell, action_names=task.action_names,
                             feature_names=MOTION_FEATURES, raw=raw)


# ----------------------------------------------------------------------------- files

def save_collection(path: str | os.PathLike, collected: Collected) -> None:
    arrays = collected.dataset.to_arrays()
    arrays["meta"] = json_field(collected.meta)
    save_npz(path, FILE_KIND, FORMAT_VERSION, arrays)


def load_collection(path: str | os.PathLike) -> Collected:
    data = load_npz(path, FILE_KIND, {FORMAT_VERSION}, ("meta", "s", "a"))
    dataset = TransitionDataset.from_arrays(data, path)
    missing = [f + s for f in ENV_FIELDS for s in ("", "2") if f + s not in dataset.raw]
    if missing:
        raise PlannerFileError(f"{path}: missing raw field '{missing[0]}'")
    return Collected(dataset, read_json_field(data, "meta", path))


def with_fingerprint(collected: Collected, task: PlanTask, executor_id: str) -> Collected:
    settings = task.collection_settings(executor_id)
    meta = {**collected.meta, "settings": settings, "fingerprint": fingerprint(settings)}
    return Collected(collected.dataset, meta)


def settings_differences(stored: Mapping[str, Any], wanted: Mapping[str, Any],
                         prefix: str = "") -> list[str]:
    """Dotted keys whose values differ between two settings documents."""
    out = []
    for key in sorted(set(stored) | set(wanted)):
        a, b = stored.get(key), wanted.get(key)
        if isinstance(a, dict) and isinstance(b, dict):
            out += settings_differences(a, b, f"{prefix}{key}.")
        elif a != b:
            out.append(f"{prefix}{key}")
    return out


# ----------------------------------------------------------------------------- relabelling

def humanoid_envs(raw: Mapping[str, np.ndarray]) -> list[dict[str, Any]]:
    """fsm.expr.humanoid_env of every row of a raw-state view (TransitionDataset.raw_states)."""
    envs = []
    for i in range(len(raw["heading"])):
        state = HumanoidState(time=float(raw["time"][i]), root_pos=raw["root_pos"][i],
                              heading=float(raw["heading"][i]), root_vel=raw["root_vel"][i],
                              fallen=bool(raw["fallen"][i]))
        events = [e for e in EVENTS if raw[f"event_{e}"][i]]
        envs.append(humanoid_env(state, events))
    return envs


def goal_offsets(task: PlanTask, n: int, copies: int | None = None,
                 seed: int | None = None) -> list[np.ndarray]:
    """Per relabelled copy, the (n, 2 * n_goals) goal of every tuple, in each goal's frame.

    A 'humanoid' goal gets an independent draw per tuple (so the goal-relative states cover
    the region evenly); a 'world' goal one draw per copy, shared by the copy's tuples.
    """
    copies = task.relabel_copies if copies is None else copies
    rng = np.random.default_rng(task.relabel_seed if seed is None else seed)
    out = []
    for _ in range(copies):
        columns = []
        for goal in task.goals.values():
            size = n if goal.frame == "humanoid" else 1
            for lo, hi in goal.region:
                columns.append(np.broadcast_to(rng.uniform(lo, hi, size=size), (n,)))
        out.append(np.column_stack(columns) if columns else np.zeros((n, 0)))
    return out


def relabel(task: PlanTask, data: TransitionDataset,
            goals: np.ndarray | Sequence[Sequence[float]] | None = None) -> TransitionDataset:
    """The task's features, rewards and terminations (of the next state and the action taken)
    for many goals.

    One copy of the data per relabelling (dataset.relabel_goals, indexed by copy). By default
    goal_offsets draws the goals: task.relabel_copies copies, each goal from its region in its
    frame. A 'humanoid' goal (the default frame) is an offset in the heading frame of the
    humanoid at the decision (x forward, y left): tuple i's goal is
    root_pos_i + R(heading_i) offset. A 'world' goal is a world position. `goals` instead
    gives one packed vector per copy (2 numbers per declared goal, see PlanTask.goal_values),
    shared by all its tuples and read in each goal's frame. Before and after states see the
    same goal. A task without goals gets one copy. The result records raw['goal_offset'] (the
    drawn vectors), raw['goal'] (every tuple's world-frame goals, same packing) and
    raw['relabel_copy'].
    """
    n = len(data)
    if not task.goals:
        offsets = [np.zeros((n, 0))]
    elif goals is None:
        offsets = goal_offsets(task, n)
    else:
        vectors = np.asarray(goals, dtype=np.float64).reshape(len(goals), -1)
        offsets = [np.broadcast_to(v, (n, v.shape[0])) for v in vectors]
    slim = TransitionDataset(
        s=data.s, a=data.a, r=data.r, s2=data.s2, done=data.done,
        action_names=data.action_names, feature_names=data.feature_names,
        raw={f + s: data.raw[f + s] for f in ENV_FIELDS for s in ("", "2")})
    known = {}  # id of a view's root_pos array -> its envs, built once for all goals
    actions = [task.action_env(int(a)) for a in range(len(task.actions))]
    for after in (False, True):
        view = slim.raw_states(after=after)
        envs = known[id(view["root_pos"])] = humanoid_envs(view)
        if after:  # rewards and terminations read the action taken (`action == swing`)
            for env, a in zip(envs, data.a):
                env.update(actions[int(a)])
    goal_free = [not (names_read(e) & set(task.goals)) for e in task.compiled.features]
    cache: dict[tuple[int, int], np.ndarray] = {}
    origin = data.raw["root_pos"][:, :2].astype(np.float64)
    cos, sin = np.cos(data.raw["heading"]), np.sin(data.raw["heading"])
    world_goals: list[np.ndarray] = []

    def per_tuple(offset: np.ndarray) -> dict[str, np.ndarray]:
        """name -> (n, 2) world-frame goal of every tuple."""
        out = {}
        for i, (name, goal) in enumerate(task.goals.items()):
            dx, dy = offset[:, 2 * i], offset[:, 2 * i + 1]
            if goal.frame == "world":
                out[name] = np.column_stack([dx, dy])
            else:
                out[name] = origin + np.column_stack([cos * dx - sin * dy, sin * dx + cos * dy])
        return out

    def envs_for(raw: Mapping[str, np.ndarray], values: dict[str, np.ndarray]) -> list[dict]:
        envs = known.get(id(raw["root_pos"]))
        if envs is None:
            envs = known[id(raw["root_pos"])] = humanoid_envs(raw)
        for name, rows in values.items():
            for env, row in zip(envs, rows):
                env[name] = row
        return envs

    def make(copy: np.ndarray) -> Relabelling:
        values = per_tuple(offsets[int(copy[0])])
        world_goals.append(np.column_stack([values[g] for g in task.goals])
                           if task.goals else np.zeros((n, 0)))

        def features(raw):
            envs = envs_for(raw, values)
            columns = []
            for j, expr in enumerate(task.compiled.features):
                key = (id(envs), j)
                column = cache.get(key) if goal_free[j] else None
                if column is None:
                    column = np.array([expr.evaluate(env) for env in envs], np.float64)
                    if goal_free[j]:
                        cache[key] = column
                columns.append(column)
            return np.column_stack(columns)

        def reward(before, after, a):
            return np.array([task.reward_of(env) for env in envs_for(after, values)])

        def done(before, after, a):
            return np.array([task.terminated(env) for env in envs_for(after, values)], bool)

        return Relabelling(features, reward, done, task.feature_names)

    out = relabel_goals(slim, [float(j) for j in range(len(offsets))], make)
    out.raw["relabel_copy"] = out.raw.pop("goal")[:, 0].astype(np.int64)
    out.raw["goal_offset"] = np.concatenate(offsets)
    out.raw["goal"] = np.concatenate(world_goals)
    return out
