# Curriculum step 79, session 31 (a probe, not for shipping): step 77 from its snapshot 137 (the
# checkpoint shipped in session 31; runs/s77_137.pt = `git show d331535:checkpoints/mhc_policy.pt`)
# with four times the DAgger updates an iteration (128) at lr 1e-4: does the student come closer to
# its teachers on the clip check's rollouts (`python bench/student_gap.py`: 0.06-0.13 RMS per action
# there, while the loss over all states is ~0.025 per action)?
extends: stage1_distill_two_falls_polish.yaml
distill: {lr: 0.0001, updates: 128}
run: {name: stage1_distill_two_falls_fit, init_from: runs/s77_137.pt, seed: 4, snapshot_every: 10, max_wall_s: 840}
