"""Learning curves as one PNG: from training CSVs (results/training/*.csv), or from Table 1's suites
measured over a run's snapshots (bench/suite_snapshots.py's JSON lines)."""
from __future__ import annotations

import csv
import re
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

PANELS = (("track", "mean tracking reward per step"), ("episode_length", "episode length (steps)"),
          ("drift_rate", "episodes ended by the drift rule (share)"),
          ("eval_mpjpe_mm", "quick-eval MPJPE (mm)"), ("eval_success", "quick-eval success"),
          ("getup_rate", "fallen starts up again (pelvis > 0.7 m)"),
          ("distill_loss", "distillation loss (squared action error)"))


def read_curve(path: Path) -> dict[str, list[float]]:
    with open(path) as f:
        rows = list(csv.DictReader(f))
    out: dict[str, list[float]] = {}
    for key in ("wall_s", "samples") + tuple(k for k, _ in PANELS):
        out[key] = [float(r[key]) if r.get(key) not in (None, "") else float("nan") for r in rows]
    return out


def panels_with_data(curves: list[dict[str, list[float]]]) -> list[tuple[str, str]]:
    """The panels some curve has a value for (a PPO run logs no distillation loss, and older files
    lack later columns)."""
    return [(k, t) for k, t in PANELS if any(v == v for c in curves for v in c[k])]


def chain_offsets(curves: list[dict[str, list[float]]], x: str) -> list[float]:
    """Where each curve starts when each run went on from the one before it (a warm start): the
    x values of the runs before it, each run's last, added up."""
    out, total = [], 0.0
    for c in curves:
        out.append(total)
        total += c[x][-1] if c[x] else 0.0
    return out


def plot_curves(paths: list[Path], out: Path, x: str = "wall_s", chain: bool = False) -> Path:
    """One panel a logged quantity, one colour a file; with `chain`, each file's x goes on from
    where the file before it ended (chain_offsets)."""
    curves = [read_curve(p) for p in paths]
    offsets = chain_offsets(curves, x) if chain else [0.0] * len(curves)
    panels = panels_with_data(curves)
    if not panels:
        raise ValueError(f"{', '.join(map(str, paths))}: no row has a value in any of {[k for k, _ in PANELS]}")
    fig, axes = _figure(len(panels))
    for i, (p, c, x0) in enumerate(zip(paths, curves, offsets)):
        for ax, (key, title) in zip(axes[0], panels):
            pts = [(x0 + a, b) for a, b in zip(c[x], c[key]) if b == b]
            if pts:  # one colour a file in every panel, also where an older file lacks a column
                ax.plot(*zip(*pts), label=Path(p).stem, lw=1.2, color=f"C{i % 10}")
            ax.set_title(title, fontsize=9)
            ax.set_xlabel("wall-clock s" if x == "wall_s" else "samples", fontsize=8)
    return _save(fig, axes, out)


def _figure(n_panels: int):
    return plt.subplots(1, n_panels, figsize=(4.2 * n_panels, 3.4), squeeze=False)


def _save(fig, axes, out: Path) -> Path:
    axes[0][0].legend(fontsize=7)
    fig.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


SUITE_METRICS = (("mpjpe_mm", "MPJPE (mm)"), ("success", "success"), ("fallen_fraction", "share of frames fallen"))


def run_of(checkpoint: str) -> str:
    """The run a measured checkpoint belongs to: its run directory's name for a snapshot
    (runs/NAME/snapshots/policy_*.pt), else the file's stem."""
    path = Path(checkpoint)
    return path.parent.parent.name if path.parent.name == "snapshots" else path.stem


def plot_suite_curves(rows: list[dict], out: Path, x: str = "wall_s") -> Path:
    """One panel a suite's metric (SUITE_METRICS), one colour a run (run_of), its points in order
    of x: branches of a curriculum compared in the paper's numbers."""
    suites = sorted({m.group(1) for r in rows for k in r if (m := re.fullmatch(r"(.+)_mpjpe_mm", k))})
    if not suites:
        raise ValueError("no row has a suite's measurements (a '<suite>_mpjpe_mm' key)")
    runs: dict[str, list[dict]] = {}
    for r in rows:
        runs.setdefault(run_of(r["checkpoint"]), []).append(r)
    panels = [(f"{s}_{k}", f"{s}: {t}") for s in suites for k, t in SUITE_METRICS]
    fig, axes = _figure(len(panels))
    for i, (run, points) in enumerate(runs.items()):
        points = sorted(points, key=lambda r: r.get(x) or 0.0)
        for ax, (key, title) in zip(axes[0], panels):
            pts = [(r.get(x) or 0.0, r[key]) for r in points if r.get(key) is not None]
            if pts:
                ax.plot(*zip(*pts), marker="o", ms=3, lw=1.2, label=run, color=f"C{i % 10}")
            ax.set_title(title, fontsize=9)
            ax.set_xlabel("wall-clock s" if x == "wall_s" else x, fontsize=8)
    return _save(fig, axes, out)
