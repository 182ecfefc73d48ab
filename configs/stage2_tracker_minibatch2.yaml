# Curriculum step 93, session 34: step 92 (configs/stage2_tracker_minibatch.yaml: four 1,024-sample
# minibatches an epoch) from its end at wall 8,800 s (runs/stage2_tracker_minibatch copied) on, unchanged,
# in the background across sessions: resume with --resume; 20,000 s is a bound, not a plan.
extends: stage2_tracker_minibatch.yaml
run: {name: stage2_tracker_minibatch2, max_wall_s: 20000}
