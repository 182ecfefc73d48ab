# Curriculum step 82, session 32: step 81 (step 80's recipe: 4x the DAgger updates, lr 1e-4, the robust
# SlashDown teacher) with the labels of the four clips whose clip-check passes are narrow weighted 4x in
# the loss (distill.clip_weights): only 4-10% of the rows are a clip or fall teacher's, and there the
# student's action means stay 0.07-0.13 from its teachers' per action (`python bench/student_gap.py`).
extends: stage1_distill_two_falls_fit_slashdown.yaml
distill:
  clip_weights: {Atk_SlashDown: 4, Taunt_Roar: 4, Fall_Backward: 4, Fall_Left: 4}
run: {name: stage1_distill_two_falls_fit_weighted, seed: 7, snapshot_every: 5, max_samples: 409600, max_wall_s: 3000}
