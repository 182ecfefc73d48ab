# Curriculum step 56, session 25: step 54 continued from its shipped snapshot 150 (runs/checkpoint_c5f9913.pt:
# `git show c5f9913:checkpoints/mhc_policy.pt`), with step 55's PPO SlashDown teacher
# (checkpoints/clip_teacher_slashdown.pt) labelling Atk_SlashDown; the other teachers are step 54's.
# Shorter (16 minutes): the session's last minutes.
extends: stage1_distill_roar_slashleft.yaml
distill:
  clip_teachers: {checkpoints/clip_teacher_taunts.pt: [Taunt_PoundChest],
                  checkpoints/clip_teacher_slashdown.pt: [Atk_SlashDown]}
run: {name: stage1_distill_slashdown, max_wall_s: 960, init_from: runs/checkpoint_c5f9913.pt}
