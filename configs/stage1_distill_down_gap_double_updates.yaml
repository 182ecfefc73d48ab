# Curriculum step 66, session 28: step 62 (configs/stage1_distill_down_gap.yaml) with twice the
# minibatch steps per iteration (distill.updates 64 instead of 32). Step 65 halved them and learnt
# less per wall-clock second from 1.76x the samples (clips mean 3.0 of 7 against 3.3-3.55, rise
# under a full Idle_Ready 4.9 of 16 against 6.0-6.5): the regression, not the samples, bounds it.
# Here the other side of the curve: more regression per labelled state, fewer new states.
extends: stage1_distill_down_gap.yaml
distill: {updates: 64}
run: {name: stage1_distill_down_gap_double_updates}
