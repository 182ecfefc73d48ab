# Curriculum step 76, session 31: DAgger from session 30's shipped checkpoint (step 74's snapshot 65: 6 of 7 in
# the clip check, all but Fall_Left) at step 73's learning rate, with step 75's PPO teacher of the
# whole of Fall_Left (checkpoints/clip_teacher_fall_left.pt: 0 failed frames from the clip's first
# pose, 6 of 6 noisy rollouts within the rule) labelling that clip's full episodes beside step 72's
# Fall_Backward teacher, and Fall_Left drawn as often as Fall_Backward (3x step 54's weight). The start
# is session 30's checkpoint, no longer checkpoints/mhc_policy.pt: `git show
# d243acb:checkpoints/mhc_policy.pt > runs/s74_65.pt`.
extends: stage1_distill_fall_teacher_polish.yaml
env:
  clip_weight_scale: {Atk_SlashRight: 20, Atk_SlashLeft: 20, Atk_SlashDown: 20, Atk_SlashUp: 20, Standoff_Swing: 4,
                      Taunt_Roar: 20, Taunt_PoundChest: 20, Taunt_ShieldKnock: 20, Fall_Backward: 6, Fall_Left: 6,
                      Fall_Right: 2}
distill:
  frame_teachers: {checkpoints/clip_teacher_fall_backward.pt: {Fall_Backward: 0},
                   checkpoints/clip_teacher_fall_left.pt: {Fall_Left: 0}}
run: {name: stage1_distill_two_falls, init_from: runs/s74_65.pt, seed: 2, max_wall_s: 1500}
