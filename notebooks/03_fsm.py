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
# # 3. State machines in YAML
#
# The FSM engine (`fsm/`, docs/fsm.md): each state selects a directive for the controller,
# guarded transitions move between states. Here: writing a machine, validating it (and what a
# broken one reports, with file, line and column), running the paper's Figure 8A tasks A1 and
# A2 from `tasks/` on the MHC executor, and drawing machines (mermaid text and a PNG).
#
# `MHC_CHECKPOINT` picks the policy (default `checkpoints/mhc_policy.pt`);
# `MHC_NOTEBOOK_SMALL=1` brings the goals closer and the timeouts down. Outputs:
# `out/notebooks/03_fsm/`. The same from the shell: `mhc fsm validate|run|graph`.

# %%
from mhc_core.notebook import notebook_context

ctx = notebook_context("03_fsm")
ROOT, CKPT, SMALL, OUT = ctx.root, ctx.checkpoint, ctx.small, ctx.out

from IPython.display import Image, Markdown, Video, display  # noqa: E402

# %% [markdown]
# ## Writing a machine
#
# Walk to a goal by joystick, slash once there, done. Parameters can be overridden per run;
# variables are changed by `set` actions; `log` messages interpolate expressions.

# %%
MACHINE = """\
name: walk_and_slash
description: Walk to the goal, then slash once.
parameters:
  goal: [2.0, 1.0]          # m, world frame
  walk_speed: 1.0           # m/s
variables:
  slashes: 0
tick: 0.1
timeout: 20.0
initial: walk
states:
  walk:
    directive:
      joystick: {velocity: walk_speed, heading: "heading_to(goal)"}
    transitions:
      - {to: slash, guard: "distance_to(goal) < 0.6"}
      - {to: fell, guard: fallen}
  slash:
    on_entry:
      - set: {slashes: "slashes + 1"}
      - log: "slash {slashes} at {pos}"
    directive: {clip: {name: Atk_SlashRight}}
    transitions:
      - {to: done, guard: clip_finished}
      - {to: fell, guard: fallen}
  done: {final: true, success: true}
  fell: {final: true}
"""
machine_file = OUT / "walk_and_slash.fsm.yaml"
machine_file.write_text(MACHINE)
print(f"wrote {machine_file}")

# %% [markdown]
# ## Validating
#
# `fsm.io.load_file` checks the whole file at once: the JSON Schema, names, directive builders
# and their arguments (against `mhc_core.directives.builders.REGISTRY`), clip names (against the
# dataset), expression types, reachability. The `Catalog` says what names exist.

# %%
from fsm.clips import clip_names  # noqa: E402
from fsm.compiler import Catalog  # noqa: E402
from fsm.diagnostics import FSMValidationError  # noqa: E402
from fsm.io import dump, load, load_file  # noqa: E402
from mhc_core.directives.builders import REGISTRY  # noqa: E402

catalog = Catalog(registry=REGISTRY, clips=clip_names() or None)
mine = load_file(machine_file, catalog)
print(f"{machine_file.name}: ok, {len(mine.states)} states {list(mine.states)}, parameters {mine.parameters}")
assert load(dump(mine), catalog=catalog) == mine  # fsm.io.dump round-trips

# %% [markdown]
# A deliberately broken copy: a misspelt goal, clip and state, and a guard that is a number,
# not a bool. Every problem is reported, each as `file:line:col: field: message`.

# %%
broken = (MACHINE.replace('heading: "heading_to(goal)"', 'heading: "heading_to(gaol)"')
          .replace("Atk_SlashRight", "Atk_SlashRigth")
          .replace("{to: done,", "{to: dnoe,")
          .replace('"distance_to(goal) < 0.6"', '"distance_to(goal) * 0.6"'))
broken_file = OUT / "walk_and_slash_broken.fsm.yaml"
broken_file.write_text(broken)
try:
    load_file(broken_file, catalog)
    raise AssertionError("the broken machine loaded")
except FSMValidationError as exc:
    print(exc)
    print(f"\n{len(exc.diagnostics)} problem(s); the first, in the file:")
    first = exc.diagnostics[0]
    print(f"{first.line:4d} | {broken.splitlines()[first.line - 1]}\n     | {' ' * (first.column - 1)}^")

# %% [markdown]
# ## Running: our machine, A1 and A2
#
# `fsm.runner.run_batch(machine, executor, catalog, RunConfig(...))` runs one episode per seed
# on the executor (here the MHC with one humanoid) and writes, per episode,
# `transitions.jsonl`, `messages.jsonl`, `trajectory.json`, and what the hooks draw:
# `fsm.plot.render_run` the top-down path, `mhc_core.render.episode_video_hook` a video.
# Overrides: parameter values through `RunConfig.overrides` (like `--set goal=1.5,0`), the
# machine's `timeout` through `dataclasses.replace`.

# %%
import contextlib  # noqa: E402
import dataclasses  # noqa: E402
import io  # noqa: E402
import json  # noqa: E402
import time  # noqa: E402

from fsm.plot import render_run  # noqa: E402
from fsm.runner import RunConfig, run_batch  # noqa: E402
from mhc_core.executor import MHCExecutor  # noqa: E402
from mhc_core.render import RenderConfig, episode_video_hook  # noqa: E402

ex = MHCExecutor(checkpoint=CKPT, seed=0)
video_cfg = RenderConfig(width=192, height=144) if SMALL else RenderConfig(width=320, height=240)
frame_step = 6 if SMALL else 2  # control steps per video frame: 5 or 15 fps

a1 = load_file(ROOT / "tasks" / "a1_slash_walk_fall.fsm.yaml", catalog)
a2 = load_file(ROOT / "tasks" / "a2_crouch_walk_backwards.fsm.yaml", catalog)
runs = {  # machine, parameter overrides, timeout (s), video
    "walk_and_slash": (mine, {"goal": [1.5, 0.5]} if SMALL else {}, 6.0 if SMALL else mine.timeout, False),
    "a1": (a1, {"goal": [1.2, 0.0]} if SMALL else {}, 5.0 if SMALL else a1.timeout, True),
    "a2": (a2, {"goal": [1.2, 0.6]} if SMALL else {}, 4.0 if SMALL else a2.timeout, True),
}


def quiet(hook):
    """The hook with its progress bar silenced (tqdm writes to stderr)."""
    def run(record, directory):
        with contextlib.redirect_stderr(io.StringIO()):
            return hook(record, directory)
    return run


results = {}
for name, (machine, overrides, timeout, video) in runs.items():
    hooks = (render_run, quiet(episode_video_hook(ex, frame_step, video_cfg))) if video else (render_run,)
    started = time.perf_counter()
    results[name] = run_batch(dataclasses.replace(machine, timeout=timeout), ex, catalog,
                              RunConfig(seeds=[0], overrides=overrides, out_dir=OUT / name, hooks=hooks))
    record = results[name].records[0]
    print(f"{name}: {'success' if record.success else 'failure'} ({record.reason}, final state "
          f"{record.final_state}) at t={record.end_time:.1f} s of {timeout:g}; "
          f"{time.perf_counter() - started:.1f} s wall")

# %% [markdown]
# What the runner logged: the transitions (with the guard that fired) and messages of A1, and
# the summary every run writes.

# %%
for name in ("walk_and_slash", "a1"):
    episode = OUT / name / "episode_000"
    print(f"--- {name}: transitions.jsonl")
    print((episode / "transitions.jsonl").read_text().strip())
    messages = (episode / "messages.jsonl").read_text().strip()
    print(f"--- {name}: messages.jsonl\n{messages or '(none)'}")
summary = json.loads((OUT / "a1" / "summary.json").read_text())
print("--- a1: summary.json", {k: v for k, v in summary.items() if k != "episodes"})

# %%
for name in ("a1", "a2"):
    display(Markdown(f"**{name}**: {runs[name][0].description} (overrides {runs[name][1] or 'none'})"))
    display(Image(filename=str(OUT / name / "episode_000" / "path.png"), width=360))
    display(Video(str(OUT / name / "episode_000" / "episode.mp4"), embed=True, width=video_cfg.width * 3 // 2,
                  html_attributes="controls loop autoplay muted"))
display(Image(filename=str(OUT / "walk_and_slash" / "episode_000" / "path.png"), width=360))
ex.close()

# %% [markdown]
# ## Graphs
#
# `fsm.graph.to_mermaid` (a stateDiagram-v2, guards on the edges, sub-machines nested; Jupyter
# and GitHub render it in markdown), `to_dot`, and `write_png` (networkx + matplotlib).

# %%
from fsm.graph import to_mermaid, write_png  # noqa: E402

text = to_mermaid(a1)
(OUT / "a1.mmd").write_text(text)
print(text)
display(Markdown(f"```mermaid\n{text}\n```"))
display(Image(filename=str(write_png(a1, OUT / "a1.png")), width=640))

# %% [markdown]
# A machine with sub-machines: `patrol_taunt` runs `go_to_location` three times as nested states.

# %%
patrol = load_file(ROOT / "tasks" / "patrol_taunt.fsm.yaml", catalog)
print(to_mermaid(patrol))
