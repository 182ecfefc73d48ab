#!/usr/bin/env bash
# Two checkpoints measured side by side on one machine (a seeded rollout repeats exactly only on one
# CPU kind, so a new checkpoint is compared with the old one measured again, not with old figures):
# the Stage-1 suite, the nine stay-up seeds, the three 87-clip suites, bench/getup_trials.py, and the
# FSM tasks over the seed sets the README reports. Writes OUT/<label>/...; prints one summary line each.
# usage: bash bench/compare_checkpoints.sh OLD.pt NEW.pt OUT
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -eq 3 ] || { echo "usage: $0 OLD.pt NEW.pt OUT" >&2; exit 2; }
py=.venv/bin/python; mhc=.venv/bin/mhc
for label in old new; do
  ck=$1; [ $label = new ] && ck=$2
  out=$3/$label; mkdir -p "$out"
  $mhc eval stage1 --checkpoint "$ck" --out "$out/stage1.json" > /dev/null
  $py bench/stay_up.py --checkpoint "$ck" --seeds 0,1,2,10,11,12,20,21,22 | tail -1 > "$out/stay_up.json"
  for suite in imitation catchup combine; do
    $mhc eval $suite --checkpoint "$ck" --no-progress --out "$out/eval" > /dev/null
  done
  $py bench/getup_trials.py "$ck" --seeds 0,1,2,3 --n 16 | tail -1 > "$out/getup_trials.json"
  for s in 0 100 200 300; do
    $mhc fsm run tasks/a1_slash_walk_fall.fsm.yaml --random-goal 5,10 --episodes 20 --seed $s --no-video \
      --checkpoint "$ck" --out "$out/a1_$s" > /dev/null
  done
  for s in 0 100 200 300 400 500; do
    $mhc fsm run tasks/a2_crouch_walk_backwards.fsm.yaml --random-goal 5,10 --episodes 20 --seed $s --no-video \
      --checkpoint "$ck" --out "$out/a2_$s" > /dev/null
  done
  for s in 0 100; do
    $mhc fsm run tasks/get_up_and_stand.fsm.yaml --episodes 20 --seed $s --no-video --checkpoint "$ck" --out "$out/get_up_$s" > /dev/null
  done
  $py - "$out" "$ck" <<'PY'
import json, pathlib, sys
out = pathlib.Path(sys.argv[1])
def fsm(prefix):
    runs = sorted(out.glob(prefix + "_*"), key=lambda p: int(p.name.rsplit("_", 1)[1]))
    eps = [e for p in runs for e in json.loads((p / "summary.json").read_text())["episodes"]]
    return {"seed_sets": [p.name for p in runs], "success": sum(e["success"] for e in eps), "episodes": len(eps),
            "within_60s": sum(e["success"] and e["end_time"] <= 60 for e in eps)}
s1 = json.loads((out / "stage1.json").read_text())
ev = {k: json.loads((out / "eval" / f"{k}.json").read_text()) for k in ("imitation", "catchup", "combine")}
print(json.dumps({"checkpoint": sys.argv[2], "velocity_error_m_s": round(s1["walk_run"]["mean_velocity_error_m_s"], 3),
                  "stay_up_20s": s1["stay_up_20s"]["stay_up_rate"], "clips": s1["clips"]["success"],
                  "getup": s1["getup"]["got_up_rate"], "stay_up_nine_seeds": json.loads((out / "stay_up.json").read_text())["stayed_up"],
                  "getup_trials": json.loads((out / "getup_trials.json").read_text())["got_up"],
                  **{f"{k}_mpjpe_mm": round(v["mpjpe_mm"], 1) for k, v in ev.items()},
                  **{f"{k}_success": round(v["success"], 3) for k, v in ev.items()},
                  "a1": fsm("a1"), "a2": fsm("a2"), "get_up": fsm("get_up")}))
PY
done
