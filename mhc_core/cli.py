"""The `mhc` command. Sub-groups of the layers above (fsm, plan) load lazily, so that the core
never imports them and `mhc data check` stays fast."""
from __future__ import annotations

import importlib
import json
import sys
from pathlib import Path

import click
import numpy as np

from mhc_core import paths


class LazyGroup(click.Group):
    lazy = {"fsm": "fsm.cli:fsm", "plan": "planning.cli:plan", "eval": "mhc_core.evaluation.cli:eval_group",
            "demo": "fsm.cli:demo"}

    def list_commands(self, ctx):
        return sorted(set(super().list_commands(ctx)) | set(self.lazy))

    def get_command(self, ctx, name):
        if name in self.lazy:
            module, attr = self.lazy[name].split(":")
            try:
                return getattr(importlib.import_module(module), attr)
            except (ImportError, AttributeError) as exc:
                message = f"`mhc {name}` is not available: {exc}"

                def unavailable():
                    raise click.ClickException(message)
                return click.Command(name, callback=unavailable, help=f"(unavailable: {exc})")
        return super().get_command(ctx, name)


@click.group(cls=LazyGroup)
def main():
    """Masked Humanoid Controller: data, simulation, training, evaluation, FSMs and planning."""


def _emit(result: dict, as_json: bool, lines: list[str]) -> None:
    click.echo(json.dumps(result, indent=2) if as_json else "\n".join(lines))


# ---------------------------------------------------------------------------------------- data
@main.group()
def data():
    """The motion data directory."""


@data.command("check")
@click.option("--json", "as_json", is_flag=True, help="machine-readable output")
def data_check(as_json):
    """List the clips, frames, fps and character file found in the data directory."""
    from mhc_core.motion.clip import ClipFormatError, load_clip

    result = {"data_dir": str(paths.data_dir()), "dataset": paths.DATASET_NAME, "ok": False, "missing": [], "errors": []}
    try:
        files = paths.clip_files()
    except paths.DataMissingError as exc:
        result["missing"].append(str(exc))
        _emit(result, as_json, [f"MISSING: {exc}"])
        sys.exit(1)
    clips, frames, fps = [], 0, set()
    for f in files:
        try:
            c = load_clip(f)
        except ClipFormatError as exc:
            result["errors"].append(str(exc))
            continue
        clips.append({"name": c.name, "frames": c.n_frames, "fps": round(c.fps, 4)})
        frames += c.n_frames
        fps.add(round(c.fps, 2))
    try:
        result["character"] = str(paths.character_file())
    except paths.DataMissingError as exc:
        result["missing"].append(str(exc))
        result["character"] = None
    result.update(clips=len(clips), frames=frames, fps=sorted(fps), clip_list=clips,
                  ok=not result["missing"] and not result["errors"])
    lines = [f"data dir:  {result['data_dir']}", f"clips:     {len(clips)}", f"frames:    {frames}",
             f"fps:       {sorted(fps)}", f"character: {result['character']}"]
    lines += [f"ERROR: {e}" for e in result["errors"]] + [f"MISSING: {m}" for m in result["missing"]]
    _emit(result, as_json, lines)
    sys.exit(0 if result["ok"] else 1)


# -------------------------------------------------------------------------------------- motion
@main.group()
def motion():
    """Kinematic motion: conversion checks and previews."""


@motion.command("fk-check")
@click.option("--json", "as_json", is_flag=True)
def fk_check(as_json):
    """Worst MuJoCo-FK vs clip-FK body position error over every frame of every clip."""
    from mhc_core.motion.fk_check import fk_check_all

    rows = fk_check_all()
    worst = max(rows, key=lambda r: r["max_error_mm"])
    result = {"clips": len(rows), "frames": sum(r["frames"] for r in rows), "max_error_mm": worst["max_error_mm"],
              "worst_clip": worst["clip"], "per_clip": rows}
    _emit(result, as_json, [f"{len(rows)} clips, {result['frames']} frames: max error {worst['max_error_mm']:.2e} mm ({worst['clip']})"])


@motion.command("render")
@click.argument("clip")
@click.option("--out", type=click.Path(dir_okay=False), required=True)
@click.option("--seconds", type=float, default=None, help="render only the first S seconds")
def motion_render(clip, out, seconds):
    """Kinematic playback of CLIP to an mp4, labelled as a preview (no physics)."""
    from mhc_core.motion.library import UnknownClipError, load_library
    from mhc_core.render import render_video
    from mhc_core.sim.character import build_model

    lib = load_library()
    try:
        feats = lib.features[lib.index(clip)]
    except UnknownClipError as exc:
        raise click.ClickException(str(exc))
    qpos = feats.qpos if seconds is None else feats.qpos[: int(seconds * lib.fps)]
    name = lib.names[lib.index(clip)]
    path = render_video(build_model(), qpos, out,
                        caption=lambda t: f"PREVIEW: kinematic playback, no physics\n{name}  t={t / lib.fps:.2f}s")
    click.echo(f"wrote {path}")


@motion.command("joint-ranges")
@click.option("--write", is_flag=True, help="rewrite mhc_core/resources/joint_ranges.yaml")
def joint_ranges(write):
    """Hinge ranges that cover every clip frame (where the MJCF's own are exceeded)."""
    import yaml

    from mhc_core.motion.library import load_library
    from mhc_core.sim.character import CONFIG_DIR

    ranges = load_library().required_joint_ranges_deg()
    text = ("# Hinge ranges (degrees) widened to cover every clip frame + 5 degrees, where the MJCF's are exceeded.\n"
            "# Regenerate with `mhc motion joint-ranges --write`.\n"
            + yaml.safe_dump({"ranges_deg": ranges}, default_flow_style=None, sort_keys=False))
    if write:
        (CONFIG_DIR / "joint_ranges.yaml").write_text(text)
    click.echo(text)


@main.command("run-directive")
@click.argument("spec")
@click.option("--seconds", type=float, default=5.0, show_default=True)
@click.option("--out", type=click.Path(file_okay=False), required=True)
@click.option("--checkpoint", type=click.Path(exists=True, dir_okay=False), default=None)
@click.option("--pose", default=None, help="start pose: CLIP[@FRAME] or 'fallen' (default: standing)")
@click.option("--seed", type=int, default=0)
@click.option("--video/--no-video", default=True)
def run_directive(spec, seconds, out, checkpoint, pose, seed, video):
    """Follow one directive SPEC (YAML, e.g. "joystick: {velocity: 1.0}") with the MHC; write
    the video, the top-down plot, the trajectory and the numbers (metrics.json) under OUT."""
    from mhc_core.directives.builders import REGISTRY
    from mhc_core.directives.directive import DirectiveError
    from mhc_core.directives.spec import build_directive, parse_spec
    from mhc_core.evaluation.directive_metrics import directive_metrics
    from mhc_core.executor import MHCExecutor
    from mhc_core.render import plot_topdown, render_trajectory
    from mhc_core.training.checkpoint import CheckpointError

    try:
        directive = build_directive(parse_spec(spec), REGISTRY)
        ex = MHCExecutor(checkpoint, n=1, seed=seed, max_directive_seconds=max(seconds, directive.duration) + 1)
    except (DirectiveError, CheckpointError) as exc:
        raise click.ClickException(str(exc))
    ex.reset(pose=pose)
    ex.execute(directive, seconds)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    tr = ex.trajectories[0]
    tr.save(out / "trajectory.npz")
    result = directive_metrics(ex, tr)
    (out / "metrics.json").write_text(json.dumps(result, indent=2))
    plot_topdown([tr], out / "path.png", title=directive.label)
    if video:
        render_trajectory(ex.env.model, tr, out / "video.mp4")
    ex.close()
    click.echo(json.dumps(result, indent=2))


@main.command()
@click.argument("csvs", nargs=-1, type=click.Path(exists=True, dir_okay=False), required=True)
@click.option("--out", type=click.Path(dir_okay=False), required=True)
@click.option("--x", "x_axis", type=click.Choice(["wall_s", "samples"]), default="wall_s")
@click.option("--chain", is_flag=True, help="each CSV goes on from the one before (warm-started steps, in order)")
def curves(csvs, out, x_axis, chain):
    """Plot training learning curves (progress.csv files) side by side into one PNG."""
    from mhc_core.training.curves import plot_curves

    try:
        click.echo(f"wrote {plot_curves([Path(c) for c in csvs], Path(out), x_axis, chain)}")
    except (KeyError, ValueError) as exc:  # not a learning-curve CSV
        raise click.ClickException(str(exc))


# --------------------------------------------------------------------------------------- bench
@main.group()
def bench():
    """Benchmarks (machine-readable; never part of the tests)."""


@bench.command("env")
@click.option("--n-envs", type=int, default=128)
@click.option("--substeps", type=int, default=None, help="default: the physics configuration's")
@click.option("--steps", type=int, default=200)
@click.option("--repeats", type=int, default=3, help="(a), (b), (c) measured in turn this often; medians reported")
@click.option("--json", "as_json", is_flag=True)
def bench_env_cmd(n_envs, substeps, steps, repeats, as_json):
    """Physics alone vs the full env step vs env + policy inference, in control steps/s."""
    import dataclasses

    from mhc_core.sim.bench import bench_env
    from mhc_core.sim.env import EnvConfig

    cfg = EnvConfig(n_envs=n_envs)
    if substeps:
        cfg = dataclasses.replace(cfg, physics=dataclasses.replace(cfg.physics, substeps=substeps))
    r = bench_env(cfg, steps=steps, repeats=repeats)
    _emit(r, as_json, [f"{k}: {v}" for k, v in r.items()])


def _comma_list(kind, low, high):
    """A click callback: comma-separated numbers of `kind` in [low, high), or None."""
    def parse(ctx, param, value):
        if value is None:
            return None
        try:
            numbers = tuple(kind(v) for v in value.split(",") if v.strip())
        except ValueError:
            raise click.BadParameter(f"expected comma-separated numbers, got {value!r}")
        if not numbers or not all(low <= n < high for n in numbers):
            raise click.BadParameter(f"expected numbers in [{low}, {high}), got {value!r}")
        return numbers
    return parse


@bench.command("solver")
@click.option("--sizes", callback=_comma_list(int, 10, float("inf")), default=None,
              help="core-state counts, comma-separated (default 1000,10000,100000,1000000)")
@click.option("--worlds", default=None,
              help="goal (episodes end at the goal), stay (they never end), comma-separated "
                   "(default goal,stay)")
@click.option("--gammas", callback=_comma_list(float, 1e-9, 1.0), default=None,
              help="discounts, comma-separated (default 0.99,0.999)")
@click.option("--wide-actions", type=click.IntRange(min=0), default=None,
              help="actions of the one extra MDP (default 16; 0: none)")
@click.option("--quick", is_flag=True, help="sizes 1000,10000 and VI capped at 10 s: a smoke run")
@click.option("--dim", type=click.IntRange(min=1), default=None, help="features (default 3)")
@click.option("--eps", type=click.FloatRange(min=0, min_open=True), default=None,
              help="solve tolerance: max |V - V*| (default 1e-3)")
@click.option("--vi-max-seconds", type=click.FloatRange(min=0, min_open=True), default=None,
              help="cap on each value-iteration run (default 120, --quick 10)")
@click.option("--json", "as_json", is_flag=True, help="one JSON object per line")
def bench_solver_cmd(sizes, worlds, gammas, wide_actions, quick, dim, eps, vi_max_seconds,
                     as_json):
    """DAC-MDP build and solve: policy iteration vs value iteration, times and value errors."""
    from planning.bench_solver import BenchConfig, format_row, run_bench

    given = {"sizes": sizes, "gammas": gammas, "wide_actions": wide_actions, "dim": dim,
             "eps": eps, "vi_max_seconds": vi_max_seconds,
             "worlds": None if worlds is None else tuple(w.strip() for w in worlds.split(","))}
    overrides = {name: value for name, value in given.items() if value is not None}
    try:
        config = BenchConfig.quick(**overrides) if quick else BenchConfig(**overrides)
    except ValueError as exc:
        raise click.UsageError(str(exc))
    for row in run_bench(config):
        click.echo(json.dumps(row) if as_json else format_row(row))


@bench.command("executor")
@click.option("--seconds", type=float, default=20.0, help="simulated seconds to time")
@click.option("--checkpoint", type=click.Path(exists=True, dir_okay=False), default=None)
@click.option("--json", "as_json", is_flag=True)
def bench_executor_cmd(seconds, checkpoint, as_json):
    """Real-time factor of one humanoid under the controller (simulated s per wall s)."""
    import time

    from mhc_core.directives.builders import joystick
    from mhc_core.executor import MHCExecutor

    ex = MHCExecutor(checkpoint, n=1, seed=0, record=False, max_directive_seconds=seconds + 2)
    ex.reset()
    d = joystick(0.8, 0.0, seconds=seconds + 2)
    ex.execute(d, 1.0)  # warm-up
    t = time.perf_counter()
    ex.execute(d, seconds)
    wall = time.perf_counter() - t
    from mhc_core.machine import describe

    r = {"simulated_s": seconds, "wall_s": round(wall, 3), "real_time_factor": round(seconds / wall, 1),
         "machine": describe()}
    _emit(r, as_json, [f"{k}: {v}" for k, v in r.items()])


# --------------------------------------------------------------------------------------- train
@main.command()
@click.option("--config", "config_path", type=click.Path(dir_okay=False), help="YAML training config")
@click.option("--out", type=click.Path(file_okay=False), default=None, help="run directory (default runs/<name>)")
@click.option("--resume", is_flag=True, help="continue from <out>/resume.pt where it stopped")
@click.option("--smoke", is_flag=True, help="the tiny configuration (configs/smoke.yaml): under a minute")
def train(config_path, out, resume, smoke):
    """Train the MHC with PPO, or by DAgger from teacher policies (distill: in the config);
    checkpoints, CSV learning curve and TensorBoard logs in the run directory."""
    from mhc_core import config as config_io
    from mhc_core.training.checkpoint import CheckpointError
    from mhc_core.training.config import TrainConfig
    from mhc_core.training.runner import trainer_for

    if smoke:
        config_path = config_path or str(paths.REPO_ROOT / "configs" / "smoke.yaml")
    if not config_path:
        raise click.UsageError("give --config FILE (or --smoke)")
    try:
        cfg = config_io.load(TrainConfig, config_path)
    except config_io.ConfigError as exc:
        raise click.ClickException(str(exc))
    run_dir = Path(out or paths.REPO_ROOT / "runs" / cfg.run.name)
    try:
        trainer = trainer_for(cfg, run_dir, resume=resume)
    except CheckpointError as exc:
        raise click.ClickException(str(exc))
    trainer.train()
    click.echo(f"run directory: {run_dir}")


@main.command()
@click.argument("first", type=click.Path(exists=True, dir_okay=False))
@click.argument("second", type=click.Path(exists=True, dir_okay=False))
@click.option("--weight", type=click.FloatRange(0.0, 1.0), required=True,
              help="0: FIRST's weights, 1: SECOND's, between: the line between them")
@click.option("--out", type=click.Path(dir_okay=False), required=True, help="the blended policy file")
def blend(first, second, weight, out):
    """Interpolate two policies of the same network weight by weight (a checkpoint and its fine-tune)."""
    from mhc_core.training.checkpoint import CheckpointError, blend_policies, save_policy

    try:
        model, env_cfg, meta = blend_policies(first, second, weight)
    except CheckpointError as exc:
        raise click.ClickException(str(exc))
    save_policy(model, env_cfg, Path(out), meta)
    click.echo(f"{out}: {1 - weight:g} x {first} + {weight:g} x {second}")


if __name__ == "__main__":
    main()
