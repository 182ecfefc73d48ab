"""One JSON line summarising bench/measure_checkpoint.sh's output folder.

usage: python bench/checkpoint_summary.py OUT CHECKPOINT
"""
from __future__ import annotations

import argparse
import json
import pathlib


def fsm_tally(out: pathlib.Path, prefix: str) -> dict:
    """Successes over the FSM runs OUT/<prefix>_<seed>/summary.json, in seed order."""
    runs = sorted(out.glob(prefix + "_*"), key=lambda p: int(p.name.rsplit("_", 1)[1]))
    eps = [e for p in runs for e in json.loads((p / "summary.json").read_text())["episodes"]]
    return {"seed_sets": [p.name for p in runs], "success": sum(e["success"] for e in eps), "episodes": len(eps),
            "within_60s": sum(e["success"] and e["end_time"] <= 60 for e in eps)}


def summary(out: pathlib.Path, checkpoint: str) -> dict:
    read = lambda name: json.loads((out / name).read_text())  # noqa: E731
    s1 = read("stage1.json")
    ev = {k: read(f"eval/{k}.json") for k in ("imitation", "catchup", "combine")}
    return {"checkpoint": checkpoint, "velocity_error_m_s": round(s1["walk_run"]["mean_velocity_error_m_s"], 3),
            "stay_up_20s": s1["stay_up_20s"]["stay_up_rate"], "clips": s1["clips"]["success"],
            "getup": s1["getup"]["got_up_rate"], "stay_up_nine_seeds": read("stay_up.json")["stayed_up"],
            "getup_trials": read("getup_trials.json")["got_up"],
            **{f"{k}_mpjpe_mm": round(v["mpjpe_mm"], 1) for k, v in ev.items()},
            **{f"{k}_success": round(v["success"], 3) for k, v in ev.items()},
            "a1": fsm_tally(out, "a1"), "a2": fsm_tally(out, "a2"), "get_up": fsm_tally(out, "get_up")}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out", type=pathlib.Path)
    ap.add_argument("checkpoint")
    a = ap.parse_args()
    print(json.dumps(summary(a.out, a.checkpoint)))


if __name__ == "__main__":
    main()
