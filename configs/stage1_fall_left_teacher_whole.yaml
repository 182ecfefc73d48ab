# Curriculum step 75, session 30: step 72's recipe for Fall_Left, from step 72's snapshot 250
# (checkpoints/clip_teacher_fall_backward.pt, the Fall_Backward teacher): Fall_Left alone, full
# directive, starts at any frame up to 103 (leaving 86 of its 189), lifted onto the floor (its lying
# frames reach 25 cm into it).
extends: stage1_fall_teacher_whole.yaml
env:
  clips: [Fall_Left]
run: {name: stage1_fall_left_teacher_whole, init_from: checkpoints/clip_teacher_fall_backward.pt}
