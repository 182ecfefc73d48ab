# Curriculum step 78, session 31: step 75's recipe for Fall_Right, from step 75's snapshot 700
# (checkpoints/clip_teacher_fall_left.pt, the Fall_Left teacher): Fall_Right alone, full directive,
# starts at any frame up to 109 (leaving 86 of its 195), lifted onto the floor (its lying frames reach
# 30 cm into it). A teacher for a later student's imitation of the 87 clips (Fall_Right is not in the
# Stage-1 clip check).
extends: stage1_fall_teacher_whole.yaml
env:
  clips: [Fall_Right]
run: {name: stage1_fall_right_teacher_whole, init_from: checkpoints/clip_teacher_fall_left.pt}
