"""How a run's clip-check passes change from snapshot to snapshot: a raster of pass/fail per clip and
snapshot, from one or more files of bench/clip_check_snapshots.py, and per clip how often a pass
is followed by a pass in the next snapshot checked against how often it passes at all (equal: the
next snapshot's outcome owes nothing to this one's), and its passes in each block of `--block`
snapshots (a drift over training, which the first leaves out). One JSON line. Not a test.

    python bench/clip_check_raster.py results/training/NAME_checks.json [...] --out F.png [--block 20]
"""
from __future__ import annotations

import argparse
import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.colors import ListedColormap  # noqa: E402

PASS_FAIL = ListedColormap(["#e6e6e6", "#1b7837"])  # fail grey, pass green


def pass_table(checks: dict) -> tuple[list[str], np.ndarray, np.ndarray]:
    """(clips, iterations (S,), passed (S, clips) bool) of one clip_check_snapshots.py result."""
    rows = sorted(checks["rows"], key=lambda r: r["iteration"])
    if not rows:
        raise ValueError(f"{checks.get('snapshots', 'checks')}: no snapshots checked")
    clips = list(rows[0]["clips"])
    passed = np.array([[bool(r["clips"][c][1]) for c in clips] for r in rows])
    return clips, np.array([r["iteration"] for r in rows]), passed


def persistence(passed: np.ndarray) -> dict[str, np.ndarray]:
    """Per clip (columns of `passed`): the fraction of snapshots passing, and the fraction of
    passes followed by a pass in the next row (NaN where a clip never passes before the last)."""
    rate = passed.mean(axis=0)
    before, after = passed[:-1], passed[1:]
    with np.errstate(invalid="ignore", divide="ignore"):
        kept = (before & after).sum(axis=0) / before.sum(axis=0)
    return {"pass_rate": rate, "pass_after_pass": kept}


def block_passes(passed: np.ndarray, block: int) -> np.ndarray:
    """(blocks, clips) int: the passes in each run of `block` consecutive rows (the last may be shorter)."""
    if block < 1:
        raise ValueError(f"--block must be at least 1, got {block}")
    return np.array([passed[k:k + block].sum(axis=0) for k in range(0, len(passed), block)])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("checks", nargs="+", type=Path)
    ap.add_argument("--out", type=Path, required=True, help="the raster (PNG)")
    ap.add_argument("--block", type=int, default=20, help="snapshots per block in `block_passes`")
    args = ap.parse_args()
    tables = [(path, *pass_table(json.loads(path.read_text()))) for path in args.checks]
    fig, axes = plt.subplots(len(tables), 1, figsize=(11, 1.2 + 0.35 * len(tables[0][1]) * len(tables)), squeeze=False)
    out = {}
    for ax, (path, clips, iterations, passed) in zip(axes[:, 0], tables):
        ax.imshow(passed.T, aspect="auto", cmap=PASS_FAIL, vmin=0, vmax=1, interpolation="nearest",
                  extent=(-0.5, len(iterations) - 0.5, len(clips) - 0.5, -0.5))
        ax.set_yticks(range(len(clips)), clips, fontsize=8)
        every = max(1, len(iterations) // 20)
        ax.set_xticks(range(0, len(iterations), every), iterations[::every], fontsize=7)
        all_pass = np.flatnonzero(passed.all(axis=1))
        ax.plot(all_pass, np.full(len(all_pass), -0.5), "v", color="crimson", clip_on=False)
        ax.set_title(f"{path.stem}: pass (green) or fail (grey) per snapshot; all pass (red mark) in {len(all_pass)} of "
                     f"{len(iterations)}", fontsize=9)
        ax.set_xlabel("snapshot (iteration)", fontsize=8)
        stats = persistence(passed)
        blocks = block_passes(passed, args.block)
        out[str(path)] = {"snapshots": len(iterations), "all_pass": iterations[all_pass].tolist(),
                          **{k: {c: round(float(v), 3) for c, v in zip(clips, vals)} for k, vals in stats.items()},
                          f"passes_per_{args.block}": {c: blocks[:, i].tolist() for i, c in enumerate(clips)}}
    fig.tight_layout()
    args.out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.out, dpi=110)
    print(json.dumps({"out": str(args.out), **out}))


if __name__ == "__main__":
    main()
