"""`mhc plan TASK.yaml --out DIR`: collect (or reuse) data, build and solve the DAC-MDP, write
the policy and its FSM, run the FSM on seeded episodes, summarise and draw.

The `mhc` command loads the click command `plan` from here lazily. `run_plan` is the same
pipeline as a function taking the executor factory and directive registry, so tests run it on
a stand-in executor.

DIR gets: task.plan.yaml (a copy of the task), data.npz (unless --data names another file),
policy.npz, plan.fsm.yaml, episodes/ (the FSM runner's episode folders and summary.json),
summary.json, paths.png (top-down paths with the goals), outcomes.png (paths and end times by
outcome) and value.png (value heat map).
"""
from __future__ import annotations

import hashlib
import json
import time
from collections import Counter
from pathlib import Path
from typing import Any, Callable, Mapping

import click
import numpy as np
from tqdm.auto import tqdm

from fsm import io as fsm_io
from fsm.clips import clip_names, mask_names
from fsm.compiler import Catalog
from fsm.diagnostics import FSMValidationError
from fsm.plot import plot_paths, render_run
from fsm.runner import EpisodeRecord, RunConfig, run_batch
from mhc_core.machine import describe
from planning.collect import (Collected, collect, load_collection, relabel, save_collection,
                              settings_differences, with_fingerprint)
from planning.dacmdp import build_mdp
from planning.fsm_bridge import POLICY_BUILDER, PlannedAction, plan_catalog, plan_machine
from planning.npz_io import PlannerFileError
from planning.plots import DEFAULT_HEIGHT, plot_outcomes, plot_value_map
from planning.policy import lift_policy
from planning.solve import solve
from planning.task import PlanTask, fingerprint, load_task_file

ExecutorFactory = Callable[[int, int], Any]  # (n humanoids, seed) -> executor


class PlanError(click.ClickException):
    """A problem `mhc plan` reports without a traceback (bad data file, unknown checkpoint)."""


def run_plan(task: PlanTask, out_dir: str | Path, make_executor: ExecutorFactory,
             registry: Mapping[str, Callable[..., Any]], executor_id: str,
             data_path: str | Path | None = None, clips: frozenset[str] | None = None,
             progress: bool = True, log: Callable[[str], None] = print,
             episode_plots: bool = True) -> dict[str, Any]:
    """The whole pipeline; returns the summary it writes to out_dir/summary.json.

    `episode_plots` draws each episode's path (episodes/episode_NNN/path.png) besides the
    overlay of all of them (paths.png).
    """
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    timings: dict[str, float] = {}
    clock = time.perf_counter()
    if task.text:
        (out_dir / "task.plan.yaml").write_text(task.text)

    collected, data_file, reused = _data(task, out_dir, make_executor, registry, executor_id,
                                         data_path, progress, log)
    timings["collect"] = time.perf_counter() - clock
    data = collected.dataset

    clock = time.perf_counter()
    # Relabelled with every action's index (rewards may read `action == swing`), then cut to
    # the tuples of the actions the plan may choose: the DAC-MDP's data.
    relabelled = relabel(task, data).with_actions(task.plan_actions)
    timings["relabel"] = time.perf_counter() - clock
    clock = time.perf_counter()
    mdp = build_mdp(relabelled, task.dacmdp)
    timings["build"] = time.perf_counter() - clock
    clock = time.perf_counter()
    solution = solve(mdp, gamma=task.gamma)
    timings["solve"] = time.perf_counter() - clock
    policy = lift_policy(mdp, solution)
    policy.save(out_dir / "policy.npz")
    only = ("" if task.plan_actions == task.action_names
            else f" taking {', '.join(task.plan_actions)}")
    log(f"{task.name}: {len(data)} transitions x {task.relabel_copies if task.goals else 1} "
        f"relabellings: {len(relabelled)} tuples{only}, {mdp.n_states} states; "
        f"{solution.method} ({solution.iterations} iterations, residual "
        f"{solution.residual:.2g})")

    clock = time.perf_counter()
    control_dt = float(collected.meta.get("control_dt", 1.0 / 30.0))
    machine = plan_machine(task, "policy.npz", control_dt)
    fsm_path = out_dir / "plan.fsm.yaml"
    fsm_path.write_text(fsm_io.dump(machine))
    catalog = plan_catalog(registry, policy, task, clips)
    loaded = fsm_io.load_file(fsm_path, catalog)  # the file as written is what runs
    if loaded != machine:
        raise RuntimeError(f"{fsm_path} does not load back into the machine it was written "
                           f"from")
    builder: PlannedAction = catalog.registry[POLICY_BUILDER]
    per_episode: list[dict[str, int]] = []
    bar = tqdm(total=task.evaluation.episodes, unit="episode", disable=not progress,
               desc=f"evaluating {task.name}")

    def count_decisions(record: EpisodeRecord, directory: Path) -> None:
        done = Counter()
        for counts in per_episode:
            done.update(counts)
        per_episode.append(dict(builder.counts - done))
        bar.update(1)

    executor = make_executor(1, task.evaluation.seed)
    try:
        seeds = range(task.evaluation.seed, task.evaluation.seed + task.evaluation.episodes)
        result = run_batch(loaded, executor, catalog,
                           RunConfig(seeds=seeds, out_dir=out_dir / "episodes",
                                     hooks=((render_run,) if episode_plots else ())
                                     + (count_decisions,)))
    finally:
        bar.close()
        _close(executor)
    timings["evaluate"] = time.perf_counter() - clock

    plot_paths(result.records, out_dir / "paths.png")
    plot_outcomes(task, result.records, out_dir / "outcomes.png")
    height = (float(np.median(data.raw["root_pos"][:, 2])) if "root_pos" in data.raw
              else DEFAULT_HEIGHT)
    value_png = None
    if task.evaluation.heatmap is not None:
        value_png = plot_value_map(task, policy, out_dir / "value.png", height)

    summary = dict(result.summary)
    summary["task"] = task.name
    outcomes = Counter(r.final_state or "timeout" for r in result.records)
    summary["outcomes"] = {name: outcomes.get(name, 0)
                           for name in [o.name for o in task.evaluation.outcomes] + ["timeout"]}
    for episode, record, decisions in zip(summary["episodes"], result.records, per_episode):
        episode["decisions"] = decisions
        episode["goal_distance"] = _goal_distances(task, record)
    summary["ended_farther"] = {  # per goal: the fraction of episodes ending farther away
        name: float(np.mean([e["goal_distance"][name]["final"]
                             > e["goal_distance"][name]["start"]
                             for e in summary["episodes"]])) if summary["episodes"] else 0.0
        for name in task.goals}
    summary["planner"] = {
        "gamma": task.gamma, "dacmdp": task.dacmdp.to_dict(),
        "features": task.feature_names, "actions": task.plan_actions,
        "collected_actions": task.action_names,
        "motion_transitions": len(data), "tuples": len(relabelled),
        "mdp_states": mdp.n_states, "solver": solution.method,
        "iterations": solution.iterations, "residual": solution.residual,
        "converged": solution.converged,
        "data_reward_mean": float(relabelled.r.mean()),
        "data_done_fraction": float(relabelled.done.mean()),
    }
    summary["data"] = {"file": str(data_file), "reused": reused,
                       "fingerprint": collected.meta.get("fingerprint"),
                       "executor": executor_id,
                       "collect_seconds": collected.meta.get("collect_seconds")}
    summary["seconds"] = {k: round(v, 3) for k, v in timings.items()}
    summary["computer"] = describe()
    summary["files"] = {"policy": "policy.npz", "fsm": "plan.fsm.yaml", "paths": "paths.png",
                        "outcomes": "outcomes.png",
                        "value": value_png.name if value_png else None,
                        "episodes": "episodes"}
    (out_dir / "summary.json").write_text(json.dumps(summary, indent=2))
    log(f"{task.name}: {summary['n_success']}/{summary['n_episodes']} successful (success "
        f"rate {summary['success_rate']:.2f}), outcomes {summary['outcomes']}; see "
        f"{out_dir / 'summary.json'}")
    return summary


def _data(task: PlanTask, out_dir: Path, make_executor: ExecutorFactory,
          registry: Mapping[str, Callable[..., Any]], executor_id: str,
          data_path: str | Path | None, progress: bool, log: Callable[[str], None]
          ) -> tuple[Collected, Path, bool]:
    """Reuse the data file when its fingerprint matches the task's settings, else collect."""
    explicit = data_path is not None
    path = Path(data_path) if explicit else out_dir / "data.npz"
    settings = task.collection_settings(executor_id)
    wanted = fingerprint(settings)
    if path.exists():
        try:
            stored = load_collection(path)
        except PlannerFileError as exc:
            if explicit:
                raise PlanError(str(exc)) from None
            log(f"{exc}; collecting again")
        else:
            if stored.meta.get("fingerprint") == wanted:
                log(f"reusing {path} ({len(stored.dataset)} transitions, fingerprint "
                    f"{wanted[:12]})")
                return stored, path, True
            differences = settings_differences(stored.meta.get("settings", {}), settings)
            message = (f"{path} was collected with other settings (differing: "
                       f"{', '.join(differences) or 'fingerprint'})")
            if explicit:
                raise PlanError(message + "; drop --data to collect anew")
            log(message + "; collecting again")
    executor = make_executor(task.collection.n_humanoids, task.collection.seed)
    try:
        collected = collect(task, executor, registry, progress=progress)
    finally:
        _close(executor)
    collected = with_fingerprint(collected, task, executor_id)
    save_collection(path, collected)
    log(f"collected {len(collected.dataset)} transitions in "
        f"{collected.meta['collect_seconds']:.1f} s -> {path}")
    return collected, path, False


def _goal_distances(task: PlanTask, record: EpisodeRecord) -> dict[str, dict[str, float]]:
    xy = np.asarray(record.trajectory.position, float).reshape(-1, 3)[:, :2]
    out = {}
    for name in task.goals:
        goal = np.asarray(record.parameters.get(name, task.goals[name].eval), float)
        d = np.linalg.norm(xy - goal, axis=1)
        out[name] = {"start": round(float(d[0]), 4), "min": round(float(d.min()), 4),
                     "final": round(float(d[-1]), 4)}
    return out


def _close(executor: Any) -> None:
    close = getattr(executor, "close", None)
    if callable(close):
        close()


# ----------------------------------------------------------------------------- the real MHC

def mhc_backend(checkpoint: Path | None) -> tuple[ExecutorFactory, dict[str, Any], str]:
    """The MHC executor factory, the directive builders and an id naming the checkpoint."""
    try:
        from mhc_core.directives.builders import REGISTRY
        from mhc_core.directives.turning import DEFAULT_TURN_RATE
        from mhc_core.executor import SHIPPED_CHECKPOINT, MHCExecutor
    except ImportError as exc:
        raise PlanError(f"the MHC executor is not available ({exc})") from None
    path = Path(checkpoint or SHIPPED_CHECKPOINT)
    if not path.is_file():
        raise PlanError(f"no controller checkpoint at {path}; train one or pass --checkpoint")
    digest = hashlib.sha256(path.read_bytes()).hexdigest()[:16]

    def make(n: int, seed: int) -> Any:
        _one_torch_thread()
        return MHCExecutor(checkpoint=path, n=n, seed=seed)
    # the turn rate changes what an action does: data collected under another is stale
    return make, dict(REGISTRY), f"MHCExecutor:{digest}:turn_rate={DEFAULT_TURN_RATE}"


def _one_torch_thread() -> None:
    """The controller's small MLP gains nothing from intra-op threads, and on busy cores they
    cost a lot: 0.5 s of 4 humanoids took 14 s with 2 torch threads, 1.1 s with 1 (2 cores
    shared with a training job). MHC_PLAN_TORCH_THREADS overrides the 1."""
    import os

    import torch
    torch.set_num_threads(int(os.environ.get("MHC_PLAN_TORCH_THREADS", "1")))


def _registry_for_validation() -> dict[str, Any] | None:
    try:
        from mhc_core.directives.builders import REGISTRY
    except ImportError:
        return None
    return dict(REGISTRY)


@click.command("plan")
@click.argument("task_file", type=click.Path(exists=True, dir_okay=False, path_type=Path))
@click.option("--out", "out_dir", required=True,
              type=click.Path(file_okay=False, path_type=Path),
              help="folder for data, policy, FSM, episodes, summary and plots")
@click.option("--data", "data_path", type=click.Path(dir_okay=False, path_type=Path),
              default=None, help="collected data to reuse (refused if collected with other "
                                 "settings) or to create; default DIR/data.npz")
@click.option("--episodes", type=click.IntRange(min=1), default=None,
              help="collection episodes (overrides collection.episodes)")
@click.option("--seed", type=int, default=None, help="collection seed (overrides "
                                                     "collection.seed)")
@click.option("--eval-episodes", type=click.IntRange(min=1), default=None,
              help="evaluation episodes (overrides evaluation.episodes)")
@click.option("--checkpoint", type=click.Path(dir_okay=False, path_type=Path), default=None,
              help="controller checkpoint (default checkpoints/mhc_policy.pt)")
@click.option("--no-progress", is_flag=True, help="no progress bars")
def plan(task_file: Path, out_dir: Path, data_path: Path | None, episodes: int | None,
         seed: int | None, eval_episodes: int | None, checkpoint: Path | None,
         no_progress: bool) -> None:
    """Plan TASK_FILE (a *.plan.yaml) with a DAC-MDP over MHC directives and evaluate it."""
    clips = clip_names() or None
    try:
        task = load_task_file(task_file, Catalog(registry=_registry_for_validation(),
                                                 clips=clips, masks=mask_names()))
    except FSMValidationError as exc:
        click.echo(str(exc))
        click.echo(f"{len(exc.diagnostics)} problem(s)", err=True)
        raise SystemExit(1)
    task = task.with_overrides(episodes=episodes, seed=seed, eval_episodes=eval_episodes)
    make_executor, registry, executor_id = backend(checkpoint)
    try:
        run_plan(task, out_dir, make_executor, registry, executor_id, data_path=data_path,
                 clips=clips, progress=not no_progress, log=click.echo)
    except ValueError as exc:  # e.g. a decision period the executor cannot step
        raise PlanError(str(exc)) from None


backend = mhc_backend  # what `plan` runs on; tests swap in a stand-in
