# Curriculum step 86, session 33: step 85 (configs/stage2_tracker.yaml) from its state at wall 2,121 s
# (iteration 680; runs/stage2_tracker copied), with prioritised clip sampling (env.clip_priority 0.5:
# half the draws uniform over the bank, half in proportion to each clip's running share of falls and
# drifts, PHC's hard-motion mining), to wall 3,600 s: compared with step 85's own snapshot there, the
# same budget from the same state.
extends: stage2_tracker.yaml
env:
  clip_priority: 0.5
run: {name: stage2_tracker_priority, max_wall_s: 3600}
