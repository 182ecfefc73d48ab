# Curriculum step 58, session 26: step 57 (configs/stage1_distill_down_view.yaml: the get-up teacher sees
# the directives of the states down through their root channels) with the student's actions read in
# ASE's absolute mapping while it is down (actions.absolute_when_down), from the same start
# (runs/checkpoint_c5f9913.pt). Step 57's labels for those states, read in the residual mapping
# around a standing directive's angles, lie beyond +-1 in 23% of their entries under Idle_Ready, and
# the get-up teacher acting through them raises none of 16; read in the absolute mapping, 11 of 16
# (`python bench/teacher_rise.py configs/stage1_distill_down_view.yaml --presets full --clips Idle_Ready
# --n 16 [--absolute-when-down]`, view root). Step 57 was stopped by hand at iteration 126 for this.
extends: stage1_distill_down_view.yaml
env:
  actions: {absolute_when_down: true}
run: {name: stage1_distill_down_absolute}  # ran as runs/stage1_distill_rise_absolute
