"""Learning curves from training CSVs (results/training/*.csv) as one PNG."""
from __future__ import annotations

import csv
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

PANELS = (("track", "mean tracking reward per step"), ("episode_length", "episode length (steps)"),
          ("eval_mpjpe_mm", "quick-eval MPJPE (mm)"), ("eval_success", "quick-eval success"),
          ("getup_rate", "fallen starts up again (pelvis > 0.7 m)"))


def read_curve(path: Path) -> dict[str, list[float]]:
    with open(path) as f:
        rows = list(csv.DictReader(f))
    out: dict[str, list[float]] = {}
    for key in ("wall_s", "samples") + tuple(k for k, _ in PANELS):
        out[key] = [float(r[key]) if r.get(key) not in (None, "") else float("nan") for r in rows]
    return out


def plot_curves(paths: list[Path], out: Path, x: str = "wall_s") -> Path:
    fig, axes = plt.subplots(1, len(PANELS), figsize=(4.2 * len(PANELS), 3.4))
    for i, p in enumerate(paths):
        c = read_curve(p)
        for ax, (key, title) in zip(axes, PANELS):
            pts = [(a, b) for a, b in zip(c[x], c[key]) if b == b]
            if pts:  # one colour a file in every panel, also where an older file lacks a column
                ax.plot(*zip(*pts), label=Path(p).stem, lw=1.2, color=f"C{i % 10}")
            ax.set_title(title, fontsize=9)
            ax.set_xlabel("wall-clock s" if x == "wall_s" else "samples", fontsize=8)
    axes[0].legend(fontsize=7)
    fig.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out
