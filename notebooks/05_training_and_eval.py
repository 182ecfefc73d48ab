# ---
# jupyter:
#   jupytext:
#     text_representation:
#       extension: .py
#       format_name: percent
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # 5. Training and evaluation
#
# The learning curves of our training runs (`results/training/*.csv`, the `progress.csv` a run
# writes), the paper's Table 1 beside our numbers (`results/eval/*.json`, written by
# `mhc eval`; docs/evaluation.md), and a tiny training run that shows the loop end to end
# (`configs/smoke.yaml`, fewer samples).
#
# Nothing here needs the controller checkpoint: the evaluation numbers are read from files.
# `MHC_NOTEBOOK_SMALL=1` trains for two iterations only. Outputs:
# `out/notebooks/05_training_and_eval/`.

# %%
from mhc_core.notebook import notebook_context

ctx = notebook_context("05_training_and_eval")
ROOT, CKPT, SMALL, OUT = ctx.root, ctx.checkpoint, ctx.small, ctx.out

from IPython.display import Image, Markdown, display  # noqa: E402

# %% [markdown]
# ## Learning curves
#
# `mhc_core.training.curves.plot_curves` (also `mhc curves CSV... --out PNG`): the mean
# tracking reward per step, the episode length, and the quick evaluation the trainer runs
# every few iterations (imitation MPJPE and success on a few clips), against wall-clock time.

# %%
from mhc_core.training.curves import plot_curves, read_curve  # noqa: E402

csvs = sorted((ROOT / "results" / "training").glob("*.csv"))
for p in csvs:
    c = read_curve(p)
    print(f"{p.name}: {len(c['samples'])} iterations, {c['samples'][-1] / 1e6:.2f}M samples, "
          f"{c['wall_s'][-1] / 3600:.2f} h" if c["samples"] else f"{p.name}: empty")
if csvs:
    display(Image(filename=str(plot_curves(csvs, OUT / "curves.png", "wall_s"))))
else:
    print("no learning curves in results/training/")

# %% [markdown]
# ## Table 1
#
# The paper's Table 1 (E_mpjpe in mm and success rate for imitation, catch-up and combine on
# the Reallusion clips, Isaac Gym) beside our policy and the PD baseline (no policy: a floor,
# never a result of ours), from the JSON files `mhc eval SUITE` writes. The simulators and
# training budgets differ: the paper's rows are for orientation, not a like-for-like comparison.

# %%
from mhc_core.evaluation.report import SUITE_TITLES, controller_label, load_results, table1  # noqa: E402
from mhc_core.evaluation.suites import SUITES  # noqa: E402

results = load_results(ROOT / "results" / "eval")
lines = table1(results)
display(Markdown("\n".join(lines) if results else "no evaluation results in results/eval/ (run `mhc eval all`)"))

# %% [markdown]
# Every suite, with the guards against standing still (global error, root velocity error) and
# shaking (jitter, beside the reference motion's own).

# %%
lines = ["| Suite | Controller | Episodes | MPJPE (mm) | Success | Global (mm) | Root vel. err (m/s) | "
         "Jitter (m/s^3; ref.) | Fallen frames |", "|" + "---|" * 9]
for s in SUITES:
    for tag in sorted(results):
        r = results[tag].get(s)
        if r:
            lines.append(f"| {SUITE_TITLES[s]} | {controller_label(tag, results[tag])} | {len(r['cases'])} | "
                         f"{r['mpjpe_mm']:.1f} | {r['success']:.3f} | {r['global_mm']:.1f} | "
                         f"{r['root_vel_error']:.3f} | {r['jitter']:.0f} ({r['ref_jitter']:.0f}) | "
                         f"{r['fallen_fraction']:.3f} |")
display(Markdown("\n".join(lines)))
for png in ("fig6_channels.png", "fig6_joints.png"):
    if (ROOT / "results" / "eval" / png).is_file():
        display(Image(filename=str(ROOT / "results" / "eval" / png), width=640))

# %% [markdown]
# ## A tiny training run
#
# `Trainer(config, run_dir).train()` is what `mhc train --config FILE` runs. Each iteration:
# collect `steps_per_env` steps from every environment with the current policy, compute
# advantages (GAE), run the PPO update, log a row to `progress.csv` (and TensorBoard when
# enabled), every `eval_every` iterations run the quick evaluation and write `policy.pt`
# (`best.pt` on a new best), every `save_every` iterations write `resume.pt` (resumable bit for
# bit with `--resume`). The smoke configuration tracks one idle clip with small networks.

# %%
import csv  # noqa: E402
import dataclasses  # noqa: E402
import shutil  # noqa: E402
import time  # noqa: E402

from mhc_core import config as config_io  # noqa: E402
from mhc_core.training.config import TrainConfig  # noqa: E402
from mhc_core.training.runner import Trainer  # noqa: E402

cfg = config_io.load(TrainConfig, ROOT / "configs" / "smoke.yaml")
per_iteration = cfg.ppo.steps_per_env * cfg.env.n_envs
iterations = 2 if SMALL else cfg.run.max_samples // per_iteration
cfg = dataclasses.replace(cfg, run=dataclasses.replace(cfg.run, max_samples=iterations * per_iteration,
                                                       eval_every=1 if SMALL else cfg.run.eval_every))
print(f"{cfg.env.n_envs} envs x {cfg.ppo.steps_per_env} steps = {per_iteration} samples per iteration; "
      f"{iterations} iterations; clips {cfg.env.clips}; networks {cfg.network}")

run_dir = OUT / "smoke_run"
shutil.rmtree(run_dir, ignore_errors=True)  # a fresh run (progress.csv is appended to)
started = time.perf_counter()
Trainer(cfg, run_dir).train(progress=False)
print(f"trained in {time.perf_counter() - started:.1f} s wall; {sorted(p.name for p in run_dir.iterdir())}")

with open(run_dir / "progress.csv") as f:
    rows = list(csv.DictReader(f))
keys = ("iteration", "samples", "wall_s", "samples_per_s", "reward", "track", "episode_length", "approx_kl",
        "eval_mpjpe_mm", "eval_success")
table = ["| " + " | ".join(keys) + " |", "|" + "---|" * len(keys)]
table += ["| " + " | ".join(r[k][:8] for k in keys) + " |" for r in rows]
display(Markdown("\n".join(table)))
display(Image(filename=str(plot_curves([run_dir / "progress.csv"], OUT / "smoke_curves.png", "samples"))))
