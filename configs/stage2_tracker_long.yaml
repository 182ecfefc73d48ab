# Curriculum step 89, session 34: step 88 (configs/stage2_tracker_both.yaml: desired KL 0.01 and
# env.clip_priority 0.5) from its end at wall 5,000 s (runs/stage2_tracker_both copied) to 7,400 s,
# unchanged: the baseline of step 90 (configs/stage2_tracker_epochs2.yaml), which runs from the same state
# to the same wall with two PPO epochs instead of five.
extends: stage2_tracker_both.yaml
run: {name: stage2_tracker_long, max_wall_s: 7400}
