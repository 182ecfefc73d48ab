"""Which clips fall faster than gravity allows (mhc_core/motion/feasibility.py): per clip, the
most the whole body's centre of mass drops below a free fall from its height and speed at some
frame (and the frames), and its largest downward acceleration in g. One JSON line per clip, then
a summary line. Not a test.

    python bench/clip_feasibility.py [CLIP ...] [--tolerance 0.05] [--window 3] [--plot PNG]

--plot draws each named clip's CoM height with the free fall it outruns most (the clips named, or
the three fall clips).
"""
from __future__ import annotations

import argparse
import json
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))

import numpy as np  # noqa: E402

from mhc_core.motion.clip import short_name  # noqa: E402
from mhc_core.motion.feasibility import com_heights, free_fall_from, free_fall_gap, library_feasibility  # noqa: E402
from mhc_core.motion.library import load_library  # noqa: E402
from mhc_core.sim.character import PhysicsConfig, build_model  # noqa: E402


PLOT_DEFAULT = ("Fall_Backward", "Fall_Left", "Fall_Right")


def scan(clips: tuple[str, ...] | None = None, tolerance: float = 0.05, window: int = 3) -> list[dict]:
    """clip_feasibility's row for each of `clips` (None: all 87)."""
    return [f.row() for f in library_feasibility(load_library(clips), None, tolerance, window).values()]


def plot(clips: tuple[str, ...], path: str) -> None:
    """Each clip's CoM height (s) and the free fall from the frame it outruns most."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    lib = load_library(clips)
    model = build_model(PhysicsConfig())
    heights = [com_heights(model, feats.qpos) for feats in lib.features]
    fig, axes = plt.subplots(1, len(clips), figsize=(4.5 * len(clips), 3.4), squeeze=False)
    for ax, name, z in zip(axes[0], lib.names, heights):
        gap, start, worst = free_fall_gap(z, lib.fps)
        t = np.arange(len(z)) / lib.fps
        shown = min(worst + 8, len(z)) - start
        ax.plot(t, z, label="clip's CoM")
        ax.plot(t[start:start + shown], free_fall_from(z, lib.fps, start, shown), "--", label="free fall from it")
        ax.vlines(t[worst], z[worst], z[worst] + gap, colors="red", label=f"outruns it by {gap:.2f} m")
        ax.set(title=short_name(name), xlabel="s", ylabel="CoM height (m)", ylim=(-0.1, 1.3))
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("clips", nargs="*", help="default: all 87")
    ap.add_argument("--tolerance", type=float, default=0.05, help="m: a clip outrunning free fall by more is infeasible")
    ap.add_argument("--window", type=int, default=3, help="frames the acceleration is averaged over")
    ap.add_argument("--plot", default=None, help="PNG: CoM height and its free fall for the clips named")
    args = ap.parse_args()
    if args.plot:
        plot(tuple(args.clips) or PLOT_DEFAULT, args.plot)
    rows = scan(tuple(args.clips) or None, args.tolerance, args.window)
    for r in rows:
        print(json.dumps(r))
    infeasible = [r["clip"] for r in rows if not r["feasible"]]
    print(json.dumps({"clips": len(rows), "tolerance_m": args.tolerance, "infeasible": infeasible,
                      "n_infeasible": len(infeasible)}))


if __name__ == "__main__":
    main()
