"""`mhc fsm validate|run|graph`: the click group the `mhc` command mounts."""
from __future__ import annotations

from pathlib import Path
from typing import Any

import click

from .clips import clip_names, dataset_dir, mask_names
from .compiler import Catalog
from .diagnostics import FSMValidationError
from .graph import FORMATS, to_dot, to_mermaid, write_png
from .io import load_file
from .model import Machine
from .plot import plot_paths, render_run
from .runner import RunConfig, run_batch

_FILE = click.Path(exists=True, dir_okay=False, path_type=Path)


@click.group("fsm")
def fsm() -> None:
    """YAML state machines driving the humanoid: validate, run, draw."""


@fsm.command()
@click.argument("file", type=_FILE)
def validate(file: Path) -> None:
    """Check FILE; print every problem as file:line:col: field: message."""
    machine = _load(file, _catalog(verbose=True))
    click.echo(f"{file}: ok ({len(machine.states)} states)")


@fsm.command()
@click.argument("file", type=_FILE)
@click.option("--set", "assignments", multiple=True, metavar="NAME=VALUE",
              help="override a parameter, e.g. --set goal=3,4 (repeatable)")
@click.option("--seed", default=0, show_default=True, help="seed of the first episode")
@click.option("--episodes", default=1, show_default=True, type=click.IntRange(min=1),
              help="episodes, seeded seed, seed+1, ...")
@click.option("--out", "out_dir", required=True, type=click.Path(file_okay=False, path_type=Path),
              help="folder for episode logs, plots and summary.json")
@click.option("--checkpoint", type=click.Path(exists=True, dir_okay=False, path_type=Path), default=None,
              help="MHC policy (default: the shipped checkpoint)")
@click.option("--video/--no-video", default=True, show_default=True, help="write episode.mp4 per episode")
@click.option("--random-goal", default=None, metavar="MIN,MAX",
              help="per episode, set the 'goal' parameter at a seeded random direction MIN-MAX m from the start")
def run(file: Path, assignments: tuple[str, ...], seed: int, episodes: int, out_dir: Path,
        checkpoint: Path | None, video: bool, random_goal: str | None = None) -> None:
    """Run FILE on the MHC executor and write logs, path plots and success statistics."""
    overrides = dict(parse_assignment(a) for a in assignments)
    machine = _load(file, _catalog(verbose=True))
    executor, registry = _make_executor(seed, checkpoint)
    catalog = Catalog(registry=registry, clips=_clips(), masks=mask_names())
    config = RunConfig(seeds=range(seed, seed + episodes), overrides=overrides,
                       out_dir=out_dir, hooks=_render_hooks(executor if video else None),
                       per_seed=_random_goal(random_goal) if random_goal else None)
    try:
        result = run_batch(machine, executor, catalog, config)
    except FSMValidationError as exc:
        _fail(exc)
    except ValueError as exc:  # bad --set values, a tick the executor cannot step
        raise click.ClickException(str(exc)) from None
    if episodes > 1:
        plot_paths(result.records, out_dir / "paths.png")
    summary = result.summary
    click.echo(f"{machine.name}: {summary['n_success']}/{summary['n_episodes']} successful "
               f"(success rate {summary['success_rate']:.2f}); see {out_dir / 'summary.json'}")


@fsm.command()
@click.argument("file", type=_FILE)
@click.option("--format", "fmt", type=click.Choice(FORMATS), default="dot", show_default=True)
@click.option("--out", type=click.Path(dir_okay=False, path_type=Path), default=None,
              help="output file; dot and mermaid default to stdout, png to FILE's stem .png")
def graph(file: Path, fmt: str, out: Path | None) -> None:
    """Draw FILE's states and transitions, guards on the edges."""
    machine = _load(file, _catalog(verbose=False))
    if fmt == "png":
        path = write_png(machine, out or Path(machine.name + ".png"))
        click.echo(f"wrote {path}")
        return
    text = to_dot(machine) if fmt == "dot" else to_mermaid(machine)
    if out is None:
        click.echo(text, nl=False)
    else:
        out.write_text(text)
        click.echo(f"wrote {out}")


def _random_goal(spec: str):
    """'5,10' -> a function of the seed giving {'goal': [x, y]} 5-10 m from the origin."""
    try:
        lo, hi = (float(v) for v in spec.split(","))
    except ValueError:
        raise click.BadParameter(f"expected MIN,MAX in metres, got '{spec}'", param_hint="--random-goal") from None

    def draw(seed: int) -> dict[str, Any]:
        import numpy as np

        rng = np.random.default_rng([seed, 7919])  # its own stream: the episode's draws stay as they were
        r, a = rng.uniform(lo, hi), rng.uniform(-np.pi, np.pi)
        return {"goal": [float(r * np.cos(a)), float(r * np.sin(a))]}
    return draw


def parse_assignment(text: str) -> tuple[str, Any]:
    """"goal=3,4" -> ("goal", [3.0, 4.0]); "speed=1.5" -> 1.5; "flag=true" -> True."""
    name, sep, value = text.partition("=")
    if not sep or not name.strip():
        raise click.BadParameter(f"expected NAME=VALUE, got '{text}'", param_hint="--set")
    value = value.strip()
    if value.lower() in ("true", "false"):
        return name.strip(), value.lower() == "true"
    try:
        numbers = [float(v) for v in value.split(",")]
    except ValueError:
        raise click.BadParameter(f"'{value}' is not a number, a vector like 3,4 or a bool",
                                 param_hint="--set") from None
    return name.strip(), numbers[0] if len(numbers) == 1 else numbers


def _make_executor(seed: int, checkpoint: Path | None = None) -> tuple[Any, Any]:
    """The MHC executor and its directive registry, imported only when a run needs them."""
    try:
        from mhc_core.directives.builders import REGISTRY
        from mhc_core.executor import MHCExecutor
        from mhc_core.training.checkpoint import CheckpointError
    except ImportError as exc:
        raise click.ClickException(f"the MHC executor is not available ({exc})") from None
    try:
        return MHCExecutor(checkpoint=checkpoint, seed=seed), REGISTRY
    except CheckpointError as exc:
        raise click.ClickException(str(exc)) from None


def _render_hooks(executor: Any = None) -> tuple:
    """What each episode folder gets: the path plot, and a video of the humanoid when given the executor."""
    if executor is None:
        return (render_run,)
    from mhc_core.render import episode_video_hook

    return (render_run, episode_video_hook(executor))


def _catalog(verbose: bool) -> Catalog:
    """The real directive builders and clip names, where they can be found."""
    try:
        from mhc_core.directives.builders import REGISTRY as registry
    except ImportError:
        registry = None
        if verbose:
            click.echo("note: mhc_core.directives.builders is not available; directive names "
                       "and arguments are not checked", err=True)
    clips = _clips()
    if clips is None and verbose:
        click.echo(f"note: no clips found in {dataset_dir()}; clip names are not checked",
                   err=True)
    return Catalog(registry=registry, clips=clips, masks=mask_names())


def _clips() -> frozenset[str] | None:
    return clip_names() or None


def _load(file: Path, catalog: Catalog) -> Machine:
    try:
        return load_file(file, catalog)
    except FSMValidationError as exc:
        _fail(exc)


def _fail(exc: FSMValidationError) -> None:
    click.echo(str(exc))
    click.echo(f"{len(exc.diagnostics)} problem(s)", err=True)
    raise SystemExit(1)


@click.command("demo")
@click.option("--out", "out_dir", default=Path("out/demo"), type=click.Path(file_okay=False, path_type=Path),
              show_default=True)
@click.option("--goal", default="3,4", show_default=True, help="goal position x,y in metres")
@click.option("--seed", default=0, show_default=True)
@click.option("--checkpoint", type=click.Path(exists=True, dir_okay=False, path_type=Path), default=None,
              help="MHC policy (default: the shipped checkpoint)")
@click.pass_context
def demo(ctx: click.Context, out_dir: Path, goal: str, seed: int, checkpoint: Path | None) -> None:
    """The main demo: the simulated humanoid walks to a goal (tasks/go_to_location.fsm.yaml);
    writes episode.mp4 and the path plot under OUT."""
    task = Path(__file__).resolve().parents[1] / "tasks" / "go_to_location.fsm.yaml"
    ctx.invoke(run, file=task, assignments=(f"goal={goal}",), seed=seed, episodes=1, out_dir=out_dir,
               checkpoint=checkpoint, video=True)
    click.echo(f"video: {out_dir / 'episode_000' / 'episode.mp4'}")
