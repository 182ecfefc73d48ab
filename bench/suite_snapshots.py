"""Table 1's suites over a training run's snapshots (or any checkpoints): one JSON line each, with
the snapshot's iteration, samples and wall seconds, so that two runs' learning curves can be read
in the paper's own numbers rather than the training loop's quick evaluation (a few clips).

usage: python bench/suite_snapshots.py [CK_OR_DIR ...] [--suites imitation,combine]
           [--every K] [--first I] [--last J] [--out FILE.jsonl] [--lines OLD.jsonl ...] [--plot FILE.png]
A directory stands for its policy_NNNNNN.pt snapshots from iteration I to J, K iterations apart
(bench/clip_check_snapshots.py's choice). --plot draws the lines measured here and those read from
--lines, one colour a run, against wall seconds (mhc_core/training/curves.py: plot_suite_curves).
"""
from __future__ import annotations

import argparse
import json
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1]))

from tqdm import tqdm  # noqa: E402

from bench.clip_check_snapshots import snapshot_iterations  # noqa: E402
from mhc_core.evaluation.harness import load_controller, run_suite  # noqa: E402
from mhc_core.training.checkpoint import load_policy  # noqa: E402
from mhc_core.training.curves import plot_suite_curves  # noqa: E402


def checkpoints(paths: list[str], every: int = 25, first: int = 0, last: int | None = None) -> list[pathlib.Path]:
    """The checkpoints `paths` name, in order: files as given, directories as their snapshots."""
    out = []
    for p in map(pathlib.Path, paths):
        if p.is_dir():
            out += [f for _, f in snapshot_iterations(p, every, first, last)]
        elif p.is_file():
            out.append(p)
        else:
            raise SystemExit(f"{p}: no such checkpoint or snapshot directory")
    return out


def measure(path: pathlib.Path, suites: list[str]) -> dict:
    meta = load_policy(path)[2]
    row = {"checkpoint": str(path), **{k: meta.get(k) for k in ("iteration", "samples", "wall_s")}}
    controller = load_controller(path)
    for suite in suites:
        r = run_suite(suite, controller, progress=False, out_dir=None)
        row[f"{suite}_mpjpe_mm"], row[f"{suite}_success"] = round(r["mpjpe_mm"], 1), round(r["success"], 3)
        row[f"{suite}_fallen_fraction"] = round(r["fallen_fraction"], 3)
    return row


def read_lines(path: pathlib.Path) -> list[dict]:
    """The rows of a JSON-lines file this script wrote (a clear error naming the file and line)."""
    rows = []
    for n, line in enumerate(path.read_text().splitlines(), 1):
        if not line.strip():
            continue
        try:
            row = json.loads(line)
        except json.JSONDecodeError as exc:
            raise SystemExit(f"{path}:{n}: not a JSON line ({exc.msg})")
        if not isinstance(row, dict) or "checkpoint" not in row:
            raise SystemExit(f"{path}:{n}: not a row of this script's (an object with a 'checkpoint' field)")
        rows.append(row)
    return rows


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("paths", nargs="*")
    ap.add_argument("--suites", default="imitation")
    ap.add_argument("--every", type=int, default=25, help="iterations between the snapshots of a directory")
    ap.add_argument("--first", type=int, default=0)
    ap.add_argument("--last", type=int, default=None)
    ap.add_argument("--out", type=pathlib.Path)
    ap.add_argument("--lines", type=pathlib.Path, action="append", default=[], help="JSON lines measured before")
    ap.add_argument("--plot", type=pathlib.Path, help="a PNG of every line's suite metrics against wall seconds")
    a = ap.parse_args(argv)
    if not a.paths and not (a.lines and a.plot):
        ap.error("give checkpoints to measure, or --lines to plot with --plot")
    rows = [row for f in a.lines for row in read_lines(f)]
    suites = [s for s in a.suites.split(",") if s]
    for path in tqdm(checkpoints(a.paths, a.every, a.first, a.last), desc="checkpoints", unit="ck"):
        rows.append(measure(path, suites))
        line = json.dumps(rows[-1])
        print(line, flush=True)
        if a.out:
            with open(a.out, "a") as f:
                f.write(line + "\n")
    if a.plot:
        print(f"plot: {plot_suite_curves(rows, a.plot)}")


if __name__ == "__main__":
    main()
