"""`mhc eval`: the evaluation suites, their JSON files and the report.

    mhc eval SUITE --checkpoint PATH [--episodes N] [--seed S] [--json]   -> results/eval/SUITE.json
    mhc eval SUITE --baseline pd [--checkpoint PATH]                      -> results/eval/SUITE-pd.json
    mhc eval all ...                                                      every suite, with timings
    mhc eval report                                                       -> results/eval/REPORT.md
"""
from __future__ import annotations

import json
import time
from pathlib import Path

import click

from mhc_core.evaluation.baselines import BASELINES
from mhc_core.evaluation.suites import SUITES


def _options(f):
    for opt in reversed([
        click.option("--checkpoint", type=click.Path(dir_okay=False), default=None,
                     help="policy file (runs/<name>/policy.pt); with --baseline only its env config is used"),
        click.option("--baseline", "baseline_name", type=click.Choice(BASELINES), default=None,
                     help="evaluate a baseline instead of a policy (pd: PD tracking of the reference "
                          "hinge angles, no policy); written as SUITE-pd.json"),
        click.option("--episodes", type=click.IntRange(min=1), default=None,
                     help="episodes per condition (default: all 87 clips; 256 for catchup/combine/heldout)"),
        click.option("--seed", type=int, default=0, show_default=True, help="seeds every random choice of the suite"),
        click.option("--batch", type=click.IntRange(min=1), default=64, show_default=True,
                     help="humanoids simulated together (results are reproducible for a fixed batch)"),
        click.option("--threads", type=click.IntRange(min=1), default=2, show_default=True,
                     help="physics and torch threads"),
        click.option("--out", "out_dir", type=click.Path(file_okay=False), default=None,
                     help="results directory (default results/eval)"),
        click.option("--json", "as_json", is_flag=True, help="print the result JSON instead of a summary"),
        click.option("--no-progress", is_flag=True, help="no progress bars"),
    ]):
        f = opt(f)
    return f


def _controller(checkpoint, baseline_name):
    from mhc_core.evaluation.harness import load_controller
    from mhc_core.training.checkpoint import CheckpointError

    if not checkpoint and not baseline_name:
        raise click.UsageError("give --checkpoint PATH (or --baseline pd)")
    try:
        return load_controller(checkpoint, baseline_name)
    except CheckpointError as exc:
        raise click.ClickException(str(exc))


def _summary(r: dict) -> str:
    line = (f"{r['suite']:<18} {r['controller']['kind']}:{Path(r['controller']['name']).name:<12} "
            f"episodes {r['episodes']:>4}  MPJPE {r['mpjpe_mm']:7.1f} mm  success {r['success']:.3f}  "
            f"global {r['global_mm']:7.1f} mm  root vel {r['root_vel_error']:.2f} m/s  jitter {r['jitter']:.0f}  "
            f"({r['wall_s']:.1f} s)")
    if len(r["groups"]) > 1:
        line += "\n" + "\n".join(f"    {g:<12} MPJPE {v['mpjpe_mm']:7.1f} mm  success {v['success']:.3f}  (n={v['episodes']})"
                                 for g, v in r["groups"].items())
    return line


def _run(suites, checkpoint, baseline_name, episodes, seed, batch, threads, out_dir, as_json, no_progress):
    from mhc_core.evaluation.harness import DEFAULT_DIR, run_suite

    controller = _controller(checkpoint, baseline_name)
    out = Path(out_dir) if out_dir else DEFAULT_DIR
    results = []
    for s in suites:
        r = run_suite(s, controller, episodes, seed, batch, threads, progress=not no_progress, out_dir=out)
        results.append(r)
        if not as_json:
            click.echo(_summary(r))
    if as_json:
        click.echo(json.dumps(results[0] if len(results) == 1 else results, indent=1))
    return results


@click.group("eval")
def eval_group():
    """Evaluation suites of the paper's section 6 (Table 1, Figure 6) and the report."""


def _suite_command(suite: str):
    @_options
    def command(**kw):
        _run([suite], **kw)

    command.__doc__ = {
        "imitation": "Every clip from its first frame, fully specified directive.",
        "catchup": "Random start (clip pose out of sync, or fallen); two sub-sequences; 25% failed frames allowed.",
        "combine": "Upper body of one clip on the lower body of another.",
        "complete-channels": "Imitation under the full / proprio / proprio_fk / keypoints masks (Figure 6).",
        "complete-joints": "Keypoints with 0/25/50/75% of the joints masked (Figure 6).",
        "heldout": "Held-out motions (our M_ASE stand-in): retimed clips and retimed upper/lower pairings.",
    }[suite]
    eval_group.command(suite)(command)


for _s in SUITES:
    _suite_command(_s)


@eval_group.command("all")
@_options
def eval_all(**kw):
    """Every suite in turn, then a timing table."""
    t0 = time.time()
    results = _run(list(SUITES), **kw)
    if not kw["as_json"]:
        click.echo("\nsuite               wall s")
        for r in results:
            click.echo(f"{r['suite']:<18} {r['wall_s']:7.1f}")
        click.echo(f"{'total':<18} {time.time() - t0:7.1f}")


@eval_group.command("report")
@click.option("--dir", "results_dir", type=click.Path(file_okay=False), default=None,
              help="results directory (default results/eval)")
@click.option("--no-videos", is_flag=True, help="skip rendering the best/worst episode videos")
@click.option("--video-seconds", type=float, default=4.0, show_default=True, help="length of each video")
def eval_report(results_dir, no_videos, video_seconds):
    """REPORT.md: our numbers beside the paper's Table 1, Figure 6 plots, best/worst videos."""
    from mhc_core.evaluation.harness import DEFAULT_DIR
    from mhc_core.evaluation.report import write_report

    d = Path(results_dir) if results_dir else DEFAULT_DIR
    if not any(d.glob("*.json")):
        raise click.ClickException(f"no results in {d}: run `mhc eval SUITE` first")
    path = write_report(d, videos=not no_videos, video_seconds=video_seconds)
    click.echo(f"wrote {path}")


@eval_group.command("stage1")
@click.option("--checkpoint", type=click.Path(exists=True, dir_okay=False), default=None)
@click.option("--seed", type=int, default=0)
@click.option("--out", type=click.Path(dir_okay=False), default=None,
              help="[default: results/eval/stage1.json; with --only, results/eval/stage1_CHECK[_CHECK...].json]")
@click.option("--height", type=click.FloatRange(0.3, 1.2), default=None,
              help="pelvis height of the joystick commands (default: the builders' STAND_HEIGHT)")
@click.option("--only", multiple=True, help="run only this check (repeatable), e.g. --only clips")
def eval_stage1(checkpoint, seed, out, height, only):
    """Issue 4's Stage-1 capability checks (joystick walking, turning, staying up, crouching,
    clips, getting up) with the executor; JSON to OUT."""
    import json
    from pathlib import Path

    from mhc_core.evaluation.stage1 import stage1_checks, validate_checks
    from mhc_core.machine import describe

    try:
        validate_checks(only)
    except ValueError as exc:
        raise click.BadParameter(str(exc), param_hint="--only") from None
    result = stage1_checks(checkpoint, seed, height=height, only=tuple(only) or None)
    result["machine"] = describe()
    # a partial run never overwrites the full results file unless asked to
    out = out or ("results/eval/stage1_" + "_".join(only) + ".json" if only else "results/eval/stage1.json")
    Path(out).parent.mkdir(parents=True, exist_ok=True)
    Path(out).write_text(json.dumps(result, indent=2))
    click.echo(json.dumps(result["targets"], indent=2))

