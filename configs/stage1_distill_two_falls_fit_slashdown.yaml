# Curriculum step 80, session 31 (a probe, not for shipping): step 79 (4x the DAgger updates, from the
# checkpoint shipped in session 31) with step 55's SlashDown teacher (checkpoints/clip_teacher_slashdown.pt:
# 17 of 17 noisy rollouts pass) labelling Atk_SlashDown in place of checkpoints/clip_teacher_taunts.pt,
# from which step 79's student came no closer on that clip (`python bench/student_gap.py`).
extends: stage1_distill_two_falls_fit.yaml
distill:
  clip_teachers: {checkpoints/clip_teacher_taunts.pt: [Taunt_PoundChest],
                  checkpoints/clip_teacher_slashdown.pt: [Atk_SlashDown]}
run: {name: stage1_distill_two_falls_fit_slashdown, seed: 5, max_wall_s: 840}
