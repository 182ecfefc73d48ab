# Curriculum step 74, session 30: step 73 again from its snapshot 25 (runs/s73_25.pt, not committed:
# the clip check's Atk_SlashRight, Atk_SlashDown, Atk_SlashLeft, Taunt_Roar and Fall_Backward passed,
# Taunt_PoundChest, which passed in 20 of step 71's 22 snapshots, did not), another seed. Its snapshot
# 65 passes 6 of 7 (all but Fall_Left): docs/model_card.md, "Session 30".
extends: stage1_distill_fall_teacher_polish.yaml
run: {name: stage1_distill_fall_teacher_polish2, init_from: runs/s73_25.pt, seed: 1, max_wall_s: 840}
