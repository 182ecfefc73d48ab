# Curriculum step 55, session 25: step 50's recipe for Atk_SlashDown, which the shipped checkpoint
# (step 54's snapshot 150) passes in 3 of 9 rollouts with noise on the action means
# (bench/clip_noise.py) and which checkpoints/clip_teacher_taunts.pt labels in its DAgger mix. That
# teacher continued by PPO on Atk_SlashDown alone, full directive, its episodes sampled at std
# exp(-2) = 0.135 (the noisy rollouts to get through); starts anywhere leaving 30 frames.
env:
  n_envs: 128
  nthread: 2
  bank_size: 512
  fallen_init_prob: 0.0
  max_body_error: 1.0
  actions: {velocity_target: true}
  rewards: {w_upright: 0.3, track_when_down: false}
  clips: [Atk_SlashDown]
  episode:
    length: 240
    mplus_prob: 0.0
    mask_presets: [full]
    joint_mask_prob: 0.0
    any_start_min_frames: 30
    one_segment: true
network: {log_std: -2.0}
ppo: {steps_per_env: 32, epochs: 5, minibatch: 4096, lr: 0.00005, desired_kl: 0.05, lr_min: 0.000001, lr_max: 0.0003}
run: {name: stage1_slashdown_teacher, max_wall_s: 720, save_every: 10, eval_every: 10, eval_clips: 1, eval_steps: 200,
      snapshot_every: 25, torch_threads: 2, init_from: checkpoints/clip_teacher_taunts.pt}
