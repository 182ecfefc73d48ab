#!/usr/bin/env bash
# Regenerates every committed result from the shipped checkpoint, in the order the README cites
# them. Run after `bash scripts/setup.sh`; 15.5 minutes on the 2-core AVX2 EPYC in session 22 (8.6
# in session 8; 30-40 on the AMX Xeons before, in bf16).
set -euo pipefail
cd "$(dirname "$0")/.."
export MUJOCO_GL="${MUJOCO_GL:-egl}"
mhc=.venv/bin/mhc
CK=checkpoints/mhc_policy.pt
mkdir -p results/bench results/fsm results/plan
$mhc bench env --json > results/bench/env.json                       # README: Performance
$mhc eval all --checkpoint "$CK" --no-progress                         # results/eval/*.json
$mhc eval all --baseline pd --checkpoint "$CK" --no-progress         # results/eval/*-pd.json
$mhc eval report --video-seconds 4                                     # results/eval/REPORT.md
$mhc eval stage1 --checkpoint "$CK" --out results/eval/stage1.json     # model card: Stage 1
for task in a1_slash_walk_fall a2_crouch_walk_backwards; do            # README: FSM success rates
  $mhc fsm run tasks/$task.fsm.yaml --random-goal 5,10 --episodes 20 --seed 0 --no-video \
    --checkpoint "$CK" --out results/fsm/$task
done
$mhc fsm run tasks/get_up_and_stand.fsm.yaml --episodes 20 --seed 0 --no-video \
  --checkpoint "$CK" --out results/fsm/get_up_and_stand                # README: the sub-machine on its own
rm -f results/plan/data.npz  # collected with the checkpoint: a new one needs new data (plan refuses a mismatch)
for task in b1_reach_goal b2_avoid_goal b3_discount_low b3_discount_high c1_swing_now c2_goal_first; do   # README: planning
  # one collected data set for all six (created by the first, reused zero-shot by the others)
  $mhc plan tasks/$task.plan.yaml --out results/plan/$task --data results/plan/data.npz --checkpoint "$CK" --no-progress
done
.venv/bin/python tasks/modality_demos.py --out results/modalities --checkpoint "$CK"   # one video per modality
$mhc bench executor --json > results/bench/executor.json             # README: Performance
$mhc demo --out out/demo                                              # the main demo
