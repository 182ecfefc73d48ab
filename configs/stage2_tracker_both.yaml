# Curriculum step 88, session 33: step 87 (configs/stage2_tracker_kl.yaml: PPO at desired KL 0.01) from its
# end at wall 3,600 s (runs/stage2_tracker_kl copied) with step 86's lever too (env.clip_priority 0.5), to
# 5,000 s: both levers of the equal-budget comparison together, on the way to a tracker of the 87 clips.
extends: stage2_tracker_kl.yaml
env:
  clip_priority: 0.5
run: {name: stage2_tracker_both, max_wall_s: 5000}
