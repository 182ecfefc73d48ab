# Curriculum step 67, session 28: step 62 (configs/stage1_distill_down_gap.yaml) with four times the
# minibatch steps per iteration (distill.updates 128). Steps 65 (16), 62 (32) and 66 (64) ranked by
# regression per wall-clock second: 64 reached the lowest loss and a little more of the clips and
# the rise from the fewest samples. Whether the curve goes on past 64 or the states go stale.
extends: stage1_distill_down_gap.yaml
distill: {updates: 128}
run: {name: stage1_distill_down_gap_quad_updates}
