"""Top-down path plots of episodes (the stand-in for mhc_core's video rendering).

Figures are drawn on Agg canvases directly, so importing this never changes the
process-wide matplotlib backend.
"""
from __future__ import annotations

from pathlib import Path
from typing import Sequence

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from .runner import EpisodeRecord

PATH_PLOT = "path.png"


def render_run(record: EpisodeRecord, out_dir: Path) -> Path:
    """The render hook: writes out_dir/path.png for one episode and returns its path."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    return plot_paths([record], out_dir / PATH_PLOT, label_transitions=True)


def plot_paths(records: Sequence[EpisodeRecord], path: Path,
               label_transitions: bool = False) -> Path:
    """Paths of one or more episodes, the goal-like (vector) parameters, transition points."""
    figure = Figure(figsize=(6, 6))
    FigureCanvasAgg(figure)
    axes = figure.add_subplot()
    for record in records:
        xy = _path_xy(record)
        colour = "tab:green" if record.success else "tab:red"
        axes.plot(xy[:, 0], xy[:, 1], color=colour, alpha=0.8, linewidth=1.5)
        axes.plot(*xy[0], marker="o", color="black", markersize=4)
        _mark_transitions(axes, record, xy, label_transitions)
    _mark_parameters(axes, records)
    title = records[0].machine if records else ""
    if len(records) == 1:
        outcome = "success" if records[0].success else f"failure ({records[0].reason})"
        title += f" - seed {records[0].seed}: {outcome}"
    else:
        title += f" - {sum(r.success for r in records)}/{len(records)} successes"
    axes.set_title(title, fontsize=9)
    axes.set_xlabel("x [m]")
    axes.set_ylabel("y [m]")
    axes.set_aspect("equal", adjustable="datalim")
    axes.grid(True, alpha=0.3)
    figure.savefig(path, dpi=100)
    return Path(path)


def _path_xy(record: EpisodeRecord) -> np.ndarray:
    """(T, 2) the pelvis's ground track."""
    return np.asarray(record.trajectory.position, float).reshape(-1, 3)[:, :2]


def _mark_transitions(axes, record: EpisodeRecord, xy: np.ndarray, labelled: bool) -> None:
    times = np.asarray(record.trajectory.time, float)
    # Transitions at one spot (a sub-machine's and its parent's, or a clip played standing
    # still) share one marker and one stacked label instead of overprinting.
    at: dict[tuple[float, float], list[str]] = {}
    for event in record.transitions:
        if event.source is not None and len(times):
            i = int(np.argmin(np.abs(times - event.time)))
            spot = (round(float(xy[i, 0]), 1), round(float(xy[i, 1]), 1))
            at.setdefault(spot, []).append(f"\u2192 {event.target}")
    for spot, labels in at.items():
        axes.plot(*spot, marker="x", color="tab:blue", markersize=7)
        if labelled:
            axes.annotate("\n".join(labels), spot, fontsize=7, xytext=(3, 3), rotation=30,
                          textcoords="offset points", verticalalignment="bottom")


def _mark_parameters(axes, records: Sequence[EpisodeRecord]) -> None:
    """Each episode's goal-like parameters (episodes with random goals have one each), and a dotted
    line from where the episode ended to each of its own."""
    marked: set[tuple[str, float, float]] = set()
    named: set[str] = set()
    for record in records:
        path = _path_xy(record)
        end = path[-1] if len(records) > 1 and len(path) else None
        for name, value in record.parameters.items():
            if not (isinstance(value, list) and len(value) in (2, 3)):
                continue
            x, y = float(value[0]), float(value[1])
            if end is not None:
                axes.plot([end[0], x], [end[1], y], linestyle=":", color="grey", linewidth=0.8)
            if (name, x, y) in marked:
                continue
            marked.add((name, x, y))
            axes.plot(x, y, marker="*", color="gold", markeredgecolor="black", markersize=14 if len(records) == 1 else 10)
            if name not in named:
                named.add(name)
                axes.annotate(name, (x, y), fontsize=8, xytext=(6, -10), textcoords="offset points")
