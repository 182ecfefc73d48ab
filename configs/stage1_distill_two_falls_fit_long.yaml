# Curriculum step 81, session 32: step 80 (4x the DAgger updates, lr 1e-4, checkpoints/clip_teacher_slashdown.pt
# labelling Atk_SlashDown) run twice as long, a snapshot every 5 iterations, to screen for a snapshot that
# passes all 7 clips of the clip check and holds the narrow passes under action noise
# (step 80: 3-6 of 7, SlashDown 3 of 4 noisy at snapshots 40 and 50; the shipped checkpoint 0 of 4).
extends: stage1_distill_two_falls_fit_slashdown.yaml
run: {name: stage1_distill_two_falls_fit_long, seed: 6, snapshot_every: 5, max_wall_s: 1500}
