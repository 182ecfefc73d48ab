"""Learning curves from training CSVs (results/training/*.csv) as one PNG."""
from __future__ import annotations

import csv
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
    fig, axes = plt.subplots(1, len(panels), figsize=(4.2 * len(panels), 3.4), squeeze=False)
    for i, (p, c, x0) in enumerate(zip(paths, curves, offsets)):
        for ax, (key, title) in zip(axes[0], panels):
            pts = [(x0 + a, b) for a, b in zip(c[x], c[key]) if b == b]
            if pts:  # one colour a file in every panel, also where an older file lacks a column
                ax.plot(*zip(*pts), label=Path(p).stem, lw=1.2, color=f"C{i % 10}")
            ax.set_title(title, fontsize=9)
            ax.set_xlabel("wall-clock s" if x == "wall_s" else "samples", fontsize=8)
    axes[0][0].legend(fontsize=7)
    fig.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out
