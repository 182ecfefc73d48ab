# Curriculum step 73, session 30: step 71 continued from its snapshot 120 (runs/s71_120.pt, not
# committed: the clip check's Fall_Backward passed with 5 failed frames, Taunt_Roar failed with 89)
# at a third of its learning rate, a snapshot every 5 iterations: step 71's snapshots passed
# Fall_Backward in 6 of 22, Taunt_Roar in 4 and Atk_SlashDown in 7, each pass-or-fail by far
# (Fall_Backward 5 against 49-66 failed frames), none all three.
extends: stage1_distill_fall_teacher.yaml
distill: {lr: 0.0001}
run: {name: stage1_distill_fall_teacher_polish, init_from: runs/s71_120.pt, snapshot_every: 5, max_wall_s: 900}
