"""The value function over goal positions in the humanoid's heading frame (matplotlib PNG).

The humanoid stands at the origin facing +x (heading 0, speed 0, pelvis at `height`); one
goal (task.evaluation.heatmap.goal) moves over a grid, any other goal keeps its `eval` value
read in that same frame. Each cell shows V = max_a Q(phi, a) of the lifted policy and its
greedy action. Figures are drawn on Agg canvases, like fsm.plot.
"""
from __future__ import annotations

from pathlib import Path
from typing import NamedTuple

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.colors import BoundaryNorm, ListedColormap
from matplotlib.figure import Figure

from fsm.expr import humanoid_env
from mhc_core.executor_api import HumanoidState
from planning.policy import LiftedPolicy
from planning.task import Heatmap, PlanTask

DEFAULT_HEIGHT = 0.89  # m, a standing pelvis (mhc_core.directives.builders.STAND_HEIGHT)


class ValueMap(NamedTuple):
    xs: np.ndarray  # (nx,) goal x in the heading frame
    ys: np.ndarray  # (ny,)
    V: np.ndarray  # (ny, nx)
    action: np.ndarray  # (ny, nx) greedy action index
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
    return ValueMap(xs, ys, Q.max(axis=1).reshape(shape), Q.argmax(axis=1).reshape(shape),
                    heatmap)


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
    for i, name in enumerate(task.action_names):
        right.plot([], [], "s", color=f"C{i}", label=name)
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
