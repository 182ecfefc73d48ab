# Curriculum step 47, session 24: a fall-clip teacher for DAgger (distill.clip_teachers), by PPO
# from the committed clip teacher (checkpoints/clip_teacher.pt, step 33), every episode one of the
# three fall clips under its full directive. The Stage-1 clip check's Fall_Backward and Fall_Left
# fail in every student and teacher so far (56-82% failed frames): the humanoid falls later and
# farther than the clip (the pelvis 0.4-1.9 m off in the plane) and stays down where the clip gets
# back up (its pelvis from 0.04 to 0.7 m in about a second). With them failing the check tops out at
# 5 of 7 (0.71 < 0.8). Step 44's get-up teacher came from episodes that were all its check's
# situation; here the starts are anywhere leaving 30 frames (DeepMimic's reference state
# initialisation: the way back up is trained without first following the fall), one segment to the
# clip's end, and an episode ends where the bodies are 0.7 m off on average (the check fails a frame
# whose worst body is 1 m off; the clip teachers' 1.0 m mean let a fall 1.9 m away go on).
env:
  n_envs: 128
  nthread: 2
  bank_size: 512
  fallen_init_prob: 0.0
  max_body_error: 0.7
  actions: {velocity_target: true}
  rewards: {w_upright: 0.3, track_when_down: false}
  clips: [Fall_Backward, Fall_Left, Fall_Right]
  episode:
    length: 240
    mplus_prob: 0.0
    mask_presets: [full]
    joint_mask_prob: 0.0
    any_start_min_frames: 30
    one_segment: true
network: {log_std: -2.0}
ppo: {steps_per_env: 32, epochs: 5, minibatch: 4096, lr: 0.00005, desired_kl: 0.05, lr_min: 0.000001, lr_max: 0.0003}
run: {name: stage1_fall_teacher, max_wall_s: 1680, save_every: 10, eval_every: 10, eval_clips: 3, eval_steps: 200,
      snapshot_every: 25, torch_threads: 2, init_from: checkpoints/clip_teacher.pt}
