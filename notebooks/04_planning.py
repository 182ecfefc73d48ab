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
# # 4. Planning with a DAC-MDP
#
# The planner (`planning/`) plans over MHC directives: it collects random sequences of a task's
# abstract actions (joystick directives) with the batched executor, relabels the transitions
# with many goals (hindsight), builds a DAC-MDP (a finite MDP over the data's states, k nearest
# neighbours, a distance cost), solves it, lifts the policy to new states, compiles it into an
# FSM and runs that on seeded episodes. The paper's demos, from `tasks/`:
#
# * **b1** go to a location (`b1_reach_goal.plan.yaml`);
# * **b2** the same reward negated, zero-shot on b1's data (`b2_avoid_goal.plan.yaml`);
# * **b3** a near small reward against a far large one, with a high and a low discount
#   (`b3_discount_high.plan.yaml`, `b3_discount_low.plan.yaml`), again on b1's data.
#
# `planning.cli.run_plan` is the pipeline `mhc plan TASK --out DIR` runs, as a function.
# `MHC_CHECKPOINT` picks the policy (default `checkpoints/mhc_policy.pt`);
# `MHC_NOTEBOOK_SMALL=1` collects far less data and evaluates one short episode per task, so
# its plans show the pipeline working, not the paper's behaviour. Outputs:
# `out/notebooks/04_planning/` (re-running reuses the collected data when its settings match).

# %%
from pathlib import Path

from mhc_core.notebook import notebook_context

ctx = notebook_context("04_planning")
ROOT, CKPT, SMALL, OUT = ctx.root, ctx.checkpoint, ctx.small, ctx.out

from IPython.display import Image, Markdown, display  # noqa: E402

# %% [markdown]
# ## The planner's API
#
# The planner is still growing; what this notebook needs is checked here, and a missing part
# is reported and its cells skipped (no stand-in results are shown).

# %%
import warnings  # noqa: E402

warnings.filterwarnings("ignore", message="IProgress not found")  # tqdm.auto without ipywidgets
PLANNING = True
try:
    from planning.cli import mhc_backend, run_plan
    from planning.collect import load_collection
    from planning.task import load_task_file
except (ImportError, AttributeError) as exc:
    PLANNING = False
    print(f"SKIPPED: the planner's Python API is not available here ({exc}); the demos below are skipped.")
else:
    print("planning API: run_plan, mhc_backend, load_task_file, load_collection")

# %% [markdown]
# ## The tasks
#
# A task file names the actions, the decision period, the state features, the reward and
# termination (expressions of the state after a decision), the discount, the DAC-MDP
# parameters, the collection and the evaluation. Loading validates all of it, like FSM files.

# %%
import dataclasses  # noqa: E402

TASK_FILES = {"b1": "b1_reach_goal", "b2": "b2_avoid_goal",
              "b3_high": "b3_discount_high", "b3_low": "b3_discount_low"}


def small(task, timeout: float):
    """Tiny collection, few relabellings, one short evaluation episode, a coarse value map. The
    collection settings are the same for every task, so they still share one data file."""
    task = task.with_overrides(episodes=1, eval_episodes=1)
    evaluation = task.evaluation
    heatmap = evaluation.heatmap and dataclasses.replace(evaluation.heatmap, resolution=21)
    return dataclasses.replace(
        task, collection=dataclasses.replace(task.collection, n_humanoids=8, steps=8),
        relabel_copies=min(task.relabel_copies, 8),
        evaluation=dataclasses.replace(evaluation, timeout=min(evaluation.timeout, timeout), heatmap=heatmap))


tasks = {}
if PLANNING:
    from fsm.clips import clip_names
    from fsm.compiler import Catalog
    from mhc_core.directives.builders import REGISTRY

    catalog = Catalog(registry=REGISTRY, clips=clip_names() or None)
    for key, stem in TASK_FILES.items():
        task = load_task_file(ROOT / "tasks" / f"{stem}.plan.yaml", catalog)
        tasks[key] = small(task, 16.0 if key == "b2" else 8.0) if SMALL else task  # b2 succeeds at 15 s
        t = tasks[key]
        c = t.collection
        print(f"{key:8s} {t.name}: gamma {t.gamma}, actions {t.action_names}, features {t.feature_names}\n"
              f"         reward: {t.reward}\n         collection {c.n_humanoids} humanoids x {c.episodes} episodes x "
              f"{c.steps} decisions of {t.decision_period} s; {t.relabel_copies} relabellings; "
              f"evaluation {t.evaluation.episodes} episodes of at most {t.evaluation.timeout:g} s")
else:
    print("SKIPPED: no planner")

# %% [markdown]
# ## b1: go to a location
#
# Collection knows no goal: random actions, the raw states before and after each decision.
# Relabelling draws goals around each humanoid and computes the task's features, rewards and
# terminations; the MDP is built and solved; the lifted policy becomes `plan.fsm.yaml`, run on
# the evaluation episodes. `paths.png`: the evaluation paths with the goal; `value.png`: the
# value and greedy action over goal positions, the humanoid at the origin facing +x.

# %%
import json  # noqa: E402
import time  # noqa: E402

summaries = {}


def plan(key: str, data_path=None) -> None:
    started = time.perf_counter()
    summaries[key] = run_plan(tasks[key], OUT / key, make_executor, registry, executor_id, data_path=data_path,
                              clips=catalog.clips, progress=False, log=print)
    s = summaries[key]
    print(f"{key}: outcomes {s['outcomes']}, {s['planner']['mdp_states']} MDP states, "
          f"{time.perf_counter() - started:.1f} s wall ({s['seconds']})")


def show(key: str) -> None:
    s = summaries[key]
    display(Markdown(f"**{key}** ({tasks[key].name}, gamma {tasks[key].gamma}): success rate "
                     f"{s['success_rate']:.2f} over {s['n_episodes']} episode(s), outcomes {s['outcomes']}"))
    for name in ("paths", "value"):
        file = s["files"].get(name)
        if file:
            display(Image(filename=str(OUT / key / file), width=420 if name == "paths" else 840))


if PLANNING:
    make_executor, registry, executor_id = mhc_backend(Path(CKPT))
    plan("b1")
    show("b1")
else:
    print("SKIPPED: no planner")

# %% [markdown]
# The data behind it: b1's collection file (the motion only: position, heading, speed) and the
# first episode's decisions.

# %%
if PLANNING:
    collected = load_collection(OUT / "b1" / "data.npz")
    data = collected.dataset
    print(f"{len(data)} transitions, features {data.feature_names}, actions {data.action_names}, "
          f"{data.done.mean():.1%} ended in a fall; collected in {collected.meta.get('collect_seconds')} s")
    print("first episode's decisions per action:", summaries["b1"]["episodes"][0]["decisions"])
    print("goal distance (start, closest, final):", summaries["b1"]["episodes"][0]["goal_distance"])
else:
    print("SKIPPED: no planner")

# %% [markdown]
# ## b2: the negated reward, zero-shot
#
# Same actions and collection settings, so b1's data file is reused (its fingerprint matches):
# only the relabelling, the MDP and its solution change. Success here is keeping away from the
# goal for 15 s.

# %%
if PLANNING:
    plan("b2", data_path=OUT / "b1" / "data.npz")
    show("b2")
else:
    print("SKIPPED: no planner")

# %% [markdown]
# ## b3: the discount factor decides
#
# A reward of 1 at a near target and 3 at a far one in about the same direction. A reward n
# decisions away is worth gamma^(n-1): with gamma 0.5 the near one wins, with 0.99 the far one.
# Each task counts as a success the outcome its discount should produce.

# %%
if PLANNING:
    for key in ("b3_high", "b3_low"):
        plan(key, data_path=OUT / "b1" / "data.npz")
        show(key)
    print(json.dumps({k: {"gamma": tasks[k].gamma, "outcomes": summaries[k]["outcomes"]}
                      for k in ("b3_high", "b3_low")}, indent=1))
else:
    print("SKIPPED: no planner")
