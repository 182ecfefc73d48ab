# Curriculum step 83, session 32: step 82's control on the same CPU kind and seed, its labels unweighted
# (step 81's recipe for step 82's 100 iterations): whether weighting the narrow clips' labels 4x is what
# moves their clip-check passes (step 82: Atk_SlashDown in 18 of 20 snapshots checked, Taunt_Roar in 6).
# Session 32 ran it to iteration 70 (results/training/stage1_distill_two_falls_fit_unweighted*).
extends: stage1_distill_two_falls_fit_slashdown.yaml
run: {name: stage1_distill_two_falls_fit_unweighted, seed: 7, snapshot_every: 5, max_samples: 409600, max_wall_s: 3000}
