# Curriculum step 62, session 27: step 60 (configs/stage1_distill_down_up.yaml, which ran at commit
# 2a09483) with two changes to which humanoids down count as rising (read by
# actions.absolute_when_down and distill.down_view): the directive's own body positions, where
# given, must not make a pose down (poses.directive_pose_down in actions.rising_rows: Atk_SlashDown's
# frames 29-31 put a hand at the ground), and the humanoid's pelvis must lie more than 0.05 m below
# its directive's (actions.rise_gap). Step 60's snapshot 200 read one of Atk_SlashDown's brushes
# with the ground in the absolute mapping and leapt: 37 of 69 frames failed (`python
# bench/clip_errors.py --checkpoint runs/s60_200.pt Atk_SlashDown`); under these rules, untrained
# for them, 7. The get-up teacher acting through its labels read in the student's mapping still
# rises under a full Idle_Ready (root view) in 11 of 16 (`python bench/teacher_rise.py CONFIG
# --presets full --views root --clips Idle_Ready --n 16`; gaps 0.1, 0.2: 9 and 2). Step 61 (config
# not kept: a wait of 5 steps down instead of the gap, history the policy does not observe; its
# curve results/training/stage1_distill_down_hold.csv) held 2-4 of 7 clips. Same start and wall
# budget as step 60.
extends: stage1_distill_down_up.yaml
env:
  actions: {rise_gap: 0.05}
run: {name: stage1_distill_down_gap}
