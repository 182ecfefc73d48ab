"""The plan's figures (matplotlib PNGs, drawn on Agg canvases like fsm.plot).

`plot_value_map`: the value function over goal positions in the humanoid's heading frame.
The humanoid stands at the origin facing +x (heading 0, speed 0, pelvis at `height`); one
goal (task.evaluation.heatmap.goal) moves over a grid, any other goal keeps its `eval` value
read in that same frame. Each cell shows V = max_a Q(phi, a) of the lifted policy and its
greedy action.

`plot_outcomes`: the evaluation episodes by outcome: top-down paths coloured by the final
state they ended in (where a swing ended it, where the goal was reached), and when each
ended, against the decision periods.
"""
from __future__ import annotations

from pathlib import Path
from typing import NamedTuple, Sequence

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.colors import BoundaryNorm, ListedColormap
from matplotlib.figure import Figure

from fsm.expr import humanoid_env
from fsm.runner import EpisodeRecord
from mhc_core.directives.joystick_episodes import STAND_HEIGHT
from mhc_core.executor_api import HumanoidState
from planning.policy import LiftedPolicy
from planning.task import Heatmap, PlanTask

DEFAULT_HEIGHT = STAND_HEIGHT  # m, a standing pelvis: what every joystick directive asks for


class ValueMap(NamedTuple):
    xs: np.ndarray  # (nx,) goal x in the heading frame
    ys: np.ndarray  # (ny,)
    V: np.ndarray  # (ny, nx)
    action: np.ndarray  # (ny, nx) greedy action: its index in task.actions
    heatmap: Heatmap


def value_map(task: PlanTask, policy: LiftedPolicy, height: float = DEFAULT_HEIGHT,
              heatmap: Heatmap | None = None) -> ValueMap:
    heatmap = heatmap or task.evaluation.heatmap
    if heatmap is None or heatmap.goal is None:
        raise ValueError(f"task '{task.name}' has no goal to draw a value map over")
    state = HumanoidState(time=0.0, root_pos=np.array([0.0, 0.0, height]), heading=0.0,
                          root_vel=np.zeros(3), fallen=False)
    env = humanoid_env(state)
    env.update({g.name: np.array(g.eval, float) for g in task.goals.values()})
    xs = np.linspace(*heatmap.x, heatmap.resolution)
    ys = np.linspace(*heatmap.y, heatmap.resolution)
    points = []
    for y in ys:
        for x in xs:
            env[heatmap.goal] = np.array([x, y])
            points.append(task.features_of(env))
    Q = policy.q_values(np.array(points))
    shape = (len(ys), len(xs))
    task_index = task.action_indices(policy.action_names)
    return ValueMap(xs, ys, Q.max(axis=1).reshape(shape),
                    task_index[Q.argmax(axis=1)].reshape(shape), heatmap)


def plot_value_map(task: PlanTask, policy: LiftedPolicy, path: str | Path,
                   height: float = DEFAULT_HEIGHT) -> Path:
    vm = value_map(task, policy, height)
    figure = Figure(figsize=(12, 5), layout="constrained")
    FigureCanvasAgg(figure)
    extent = (vm.xs[0], vm.xs[-1], vm.ys[0], vm.ys[-1])
    left, right = figure.add_subplot(1, 2, 1), figure.add_subplot(1, 2, 2)
    image = left.imshow(vm.V, origin="lower", extent=extent, cmap="viridis", aspect="equal")
    figure.colorbar(image, ax=left, label="V (max over actions of the lifted Q)")
    left.set_title(f"value over {vm.heatmap.goal} positions (gamma {policy.gamma:g})",
                   fontsize=9)
    n = len(task.action_names)
    colours = ListedColormap([f"C{i}" for i in range(n)])
    right.imshow(vm.action, origin="lower", extent=extent, cmap=colours,
                 norm=BoundaryNorm(np.arange(n + 1) - 0.5, n), aspect="equal",
                 interpolation="nearest")
    right.set_title(f"greedy action with {vm.heatmap.goal} there", fontsize=9)
    for name in policy.action_names:  # colours by the task's index, as in every task
        right.plot([], [], "s", color=f"C{task.action_index(name)}", label=name)
    right.legend(loc="upper right", fontsize=7, framealpha=0.8)
    for axes in (left, right):
        axes.annotate("", xy=(0.8, 0.0), xytext=(0.0, 0.0),
                      arrowprops=dict(arrowstyle="->", color="white", lw=2))
        axes.plot(0, 0, "o", color="white", markeredgecolor="black")
        for goal in task.goals.values():
            if goal.name != vm.heatmap.goal:
                axes.plot(*goal.eval, "*", color="gold", markeredgecolor="black",
                          markersize=12)
                axes.annotate(goal.name, goal.eval, fontsize=8, color="white",
                              xytext=(5, -10), textcoords="offset points")
        axes.set_xlabel(f"{vm.heatmap.goal} forward [m]")
        axes.set_ylabel(f"{vm.heatmap.goal} left [m]")
    figure.suptitle(f"{task.name}: humanoid at the origin facing +x, standing", fontsize=10)
    figure.savefig(path, dpi=90)
    return Path(path)


TIMEOUT = "timeout"


def plot_outcomes(task: PlanTask, records: Sequence[EpisodeRecord], path: str | Path) -> Path:
    """Left: every episode's path, coloured by its outcome, a marker where it ended. Right:
    each episode's end time by outcome, with the decision periods as grid lines."""
    names = [o.name for o in task.evaluation.outcomes] + [TIMEOUT]
    success = {o.name for o in task.evaluation.outcomes if o.success}
    colour = {name: f"C{i}" for i, name in enumerate(names)}
    colour[TIMEOUT] = "grey"
    marker = {name: ("X" if o.reads_action else "o")
              for name, o in zip(names, task.evaluation.outcomes)}
    marker[TIMEOUT] = "s"
    counts = {name: 0 for name in names}
    figure = Figure(figsize=(12, 5.5), layout="constrained")
    FigureCanvasAgg(figure)
    paths, times = figure.add_subplot(1, 2, 1), figure.add_subplot(1, 2, 2)
    for record in records:
        outcome = record.final_state or TIMEOUT
        counts[outcome] = counts.get(outcome, 0) + 1
        xy = np.asarray(record.trajectory.position, float).reshape(-1, 3)[:, :2]
        c = colour.get(outcome, "black")
        paths.plot(xy[:, 0], xy[:, 1], color=c, alpha=0.7, linewidth=1.2)
        paths.plot(*xy[0], "o", color="black", markersize=3)
        paths.plot(*xy[-1], marker.get(outcome, "o"), color=c, markeredgecolor="black",
                   markersize=9)
        times.plot(record.end_time, names.index(outcome) if outcome in names else -1,
                   marker.get(outcome, "o"), color=c, markeredgecolor="black", markersize=8,
                   alpha=0.6)
    for goal in task.goals.values():
        value = records[0].parameters.get(goal.name, goal.eval) if records else goal.eval
        paths.plot(value[0], value[1], "*", color="gold", markeredgecolor="black",
                   markersize=16, zorder=5)
        paths.annotate(goal.name, (value[0], value[1]), fontsize=8, xytext=(7, -10),
                       textcoords="offset points")
    for name in names:
        label = f"{name}: {counts[name]}" + (" (success)" if name in success else "")
        paths.plot([], [], marker[name], color=colour[name], markeredgecolor="black",
                   label=label)
    paths.legend(loc="best", fontsize=8, framealpha=0.8)
    paths.set_title(f"{len(records)} episodes by outcome (marker: where each ended)",
                    fontsize=9)
    paths.set_xlabel("x [m]")
    paths.set_ylabel("y [m]")
    paths.set_aspect("equal", adjustable="datalim")
    paths.grid(True, alpha=0.3)
    period = task.decision_period
    end = max([r.end_time for r in records], default=task.evaluation.timeout) + period
    for k in range(int(end / period) + 1):
        times.axvline(k * period, color="black", alpha=0.12 if k else 0.4, linewidth=0.8)
    times.set_yticks(range(len(names)), names)
    times.set_ylim(-0.7, len(names) - 0.3)
    times.set_xlim(-0.2, end + 0.2)
    times.set_xlabel(f"end time [s] (grid: decisions, every {period:g} s)")
    times.set_title("when each episode ended", fontsize=9)
    figure.suptitle(f"{task.name}: gamma {task.gamma:g}, "
                    f"{sum(counts[n] for n in success)}/{len(records)} successes", fontsize=10)
    figure.savefig(path, dpi=90)
    return Path(path)
