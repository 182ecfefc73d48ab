# Curriculum step 63, session 27: step 62 (configs/stage1_distill_down_gap.yaml) at a third of its
# learning rate, for half its wall budget. Steps 60-62 swing the clip check by 1-3 of 7 between
# snapshots 25 iterations apart, losing clips the start tracked (step 62: 3-5 of 7 against the
# start's 5): whether a slower DAgger keeps them while the way up under a pose-bearing directive
# is learnt.
extends: stage1_distill_down_gap.yaml
distill: {lr: 0.0001}
run: {name: stage1_distill_down_gap_slow, max_wall_s: 900}
