"""Falls soon after setting off, from the transition logs of `mhc fsm run` runs. One JSON line. Not a test.

    python bench/fsm_setoffs.py DIR [DIR ...] --setoff turn_away:crouch_swing --fall-state get_up --window 2

DIR is an `--out` folder of `mhc fsm run` (its episode_*/transitions.jsonl). A set-off is a
top-level transition FROM:TO (`--setoff`); it is counted by what came before it (the state the
machine entered FROM from, or `start` for the episode's first) and by whether the machine entered
`--fall-state` within `--window` simulation seconds of it. Under `turn_away:crouch_swing`, A2's
set-offs after a get-up count under `get_up`, its first under `start`.
"""
from __future__ import annotations

import argparse
import json
from collections import Counter
from pathlib import Path


def top_level(path: Path) -> list[dict]:
    """The transitions of an episode's top-level machine (a sub-machine's name has a '/')."""
    rows = [json.loads(line) for line in path.read_text().splitlines() if line.strip()]
    return [r for r in rows if "/" not in r["machine"]]


def setoffs(rows: list[dict], source: str, target: str, fall_state: str, window: float):
    """(what came before, fell within window) for each set-off source -> target in one episode."""
    before = "start"
    for i, r in enumerate(rows):
        if r["to"] == source:
            before = r["from"] or "start"
        if r["from"] == source and r["to"] == target:
            yield before, _falls_first(rows[i + 1:], source, fall_state, r["time"] + window)


def _falls_first(rows: list[dict], source: str, fall_state: str, until: float) -> bool:
    """Whether the machine enters fall_state before `until` and before it comes back to source
    (a fall after the next set-off is that one's)."""
    for r in rows:
        if r["time"] >= until or r["to"] == source:
            return False
        if r["to"] == fall_state:
            return True
    return False


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dirs", nargs="+", type=Path)
    ap.add_argument("--setoff", default="turn_away:crouch_swing", help="FROM:TO, the set-off transition")
    ap.add_argument("--fall-state", default="get_up", help="the state a fall enters")
    ap.add_argument("--window", type=float, default=2.0, help="simulation seconds after a set-off")
    args = ap.parse_args()
    source, _, target = args.setoff.partition(":")
    if not source or not target:
        ap.error(f"--setoff takes FROM:TO, got {args.setoff!r}")
    files = sorted(f for d in args.dirs for f in d.glob("episode_*/transitions.jsonl"))
    if not files:
        raise SystemExit(f"no episode_*/transitions.jsonl under {', '.join(map(str, args.dirs))}")
    total, fell = Counter(), Counter()
    for f in files:
        for before, fall in setoffs(top_level(f), source, target, args.fall_state, args.window):
            total[before] += 1
            fell[before] += fall
    print(json.dumps({"episodes": len(files), "setoff": args.setoff, "window_s": args.window,
                      "by_before": {b: {"setoffs": total[b], "fell": fell[b]} for b in sorted(total)}}))


if __name__ == "__main__":
    main()
