#!/usr/bin/env bash
# One checkpoint measured by every command the README's figures come from: the Stage-1 suite, the
# nine stay-up seeds, the three 87-clip suites, bench/getup_trials.py, and the FSM tasks over the
# seed sets the README reports. Writes OUT/...; prints one JSON summary line. A seeded rollout
# repeats exactly only on one CPU kind: compare lines measured on the same machine
# (bench/compare_checkpoints.sh does both).
# usage: bash bench/measure_checkpoint.sh CHECKPOINT.pt OUT
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -eq 2 ] || { echo "usage: $0 CHECKPOINT.pt OUT" >&2; exit 2; }
py=.venv/bin/python; mhc=.venv/bin/mhc
ck=$1; out=$2; mkdir -p "$out"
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
$py bench/checkpoint_summary.py "$out" "$ck"
