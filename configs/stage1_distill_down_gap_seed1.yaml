# Curriculum step 64, session 28: step 62 (configs/stage1_distill_down_gap.yaml) again with another
# run.seed (the env's episodes, the student's sampling, the minibatches): how much of step 62's outcome
# (rise 2-11 of 16 under a full Idle_Ready, clip check 2-5 of 7, one snapshot that came close to the
# shipped checkpoint on every check) is the run and how much the draw. Same start and wall budget.
extends: stage1_distill_down_gap.yaml
run: {name: stage1_distill_down_gap_seed1, seed: 1}
