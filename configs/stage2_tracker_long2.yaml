# Curriculum step 91, session 34: step 89 (configs/stage2_tracker_long.yaml) from its end at wall 7,400 s
# (runs/stage2_tracker_long copied) to 8,800 s, unchanged: the baseline of step 92
# (configs/stage2_tracker_minibatch.yaml), which runs from the same state to the same wall.
extends: stage2_tracker_long.yaml
run: {name: stage2_tracker_long2, max_wall_s: 8800}
