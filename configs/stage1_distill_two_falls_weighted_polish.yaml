# Curriculum step 84, session 32: step 82 continued from its snapshot 75 (runs/s82_75.pt, not committed:
# the most robust of its snapshots under N(0, 0.02) on the action means, 94 of 112 noisy clip passes
# against the shipped checkpoint's 74 on the AVX2 EPYC, but failing Fall_Backward in the deterministic
# clip check, 6 of 7) at a third of its learning rate, a snapshot every iteration, as step 77 polished
# step 76's snapshot 155: to find a snapshot near it that passes all 7 and keeps the margins.
extends: stage1_distill_two_falls_fit_weighted.yaml
distill: {lr: 0.00003}
run: {name: stage1_distill_two_falls_weighted_polish, init_from: runs/s82_75.pt, seed: 8, snapshot_every: 1,
      max_samples: 245760, max_wall_s: 1800}
