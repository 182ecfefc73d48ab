# Curriculum step 71, session 30: step 68 (DAgger from the shipped checkpoint with step 54's teachers,
# Fall_Backward drawn 6x as often, 64 updates an iteration) with step 72's PPO teacher of the whole of
# Fall_Backward (configs/stage1_fall_teacher_whole.yaml; its snapshot 250, committed as
# checkpoints/clip_teacher_fall_backward.pt, run as runs/s72_250.pt, the same file: 13 failed frames
# from the clip's first pose, 8-20 over 6 rollouts under N(0, 0.02), 5 of them within the rule;
# `python bench/clip_noise.py SNAPSHOT --clips Fall_Backward --reps 6`) in place of the trajectory
# teacher: it labels that clip's full episodes at every frame, down or not (distill.frame_teachers),
# except humanoids begun from the fallen pool. Starts lifted onto the floor (env.start_clearance):
# step 54's rising starts (fall clip frames on the way up, env.rising_start_prob) were up to 18 cm into
# it (median 9).
extends: stage1_distill_fall_trajectories.yaml
env:
  start_clearance: 0.01
distill:
  trajectory_teachers: null
  frame_teachers: {checkpoints/clip_teacher_fall_backward.pt: {Fall_Backward: 0}}
run: {name: stage1_distill_fall_teacher}
