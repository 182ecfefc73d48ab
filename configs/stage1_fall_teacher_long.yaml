# Curriculum step 47b, session 24: step 47 (configs/stage1_fall_teacher.yaml) with the episodes let
# run. In step 47 the episodes lasted 29-39 steps (of up to 240) through 0.94M samples; per
# iteration 62-97% of those ending ended 0.7 m off (the drift rule; 0-7% more by the fall rule), and
# the quick evaluation stayed at 0 of 3 (383-492 mm). Here an episode ends only 1.5 m off on
# average, and a humanoid down while its clip is up has 45 steps (1.5 s) to rise, scored by the
# upright term alone meanwhile (no tracking reward while down), as the get-up teacher (step 44) was.
env:
  n_envs: 128
  nthread: 2
  bank_size: 512
  fallen_init_prob: 0.0
  max_body_error: 1.5
  max_fallen_steps: 45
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
run: {name: stage1_fall_teacher_long, max_wall_s: 1680, save_every: 10, eval_every: 10, eval_clips: 3, eval_steps: 200,
      snapshot_every: 25, torch_threads: 2, init_from: checkpoints/clip_teacher.pt}
