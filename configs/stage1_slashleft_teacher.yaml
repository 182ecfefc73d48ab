# Curriculum step 52, session 25: step 50's recipe for Atk_SlashLeft, the one slash no committed
# teacher passes on the Stage-1 clip check (checkpoints/clip_teacher.pt, which labels it in the
# DAgger mixes: 260 mm). The committed clip teacher continued by PPO on Atk_SlashLeft alone, full
# directive, its episodes sampled at std exp(-2) = 0.135 (the noisy rollouts to get through). The
# clip is 46 frames: starts anywhere leaving 30.
env:
  n_envs: 128
  nthread: 2
  bank_size: 512
  fallen_init_prob: 0.0
  max_body_error: 1.0
  actions: {velocity_target: true}
  rewards: {w_upright: 0.3, track_when_down: false}
  clips: [Atk_SlashLeft]
  episode:
    length: 240
    mplus_prob: 0.0
    mask_presets: [full]
    joint_mask_prob: 0.0
    any_start_min_frames: 30
    one_segment: true
network: {log_std: -2.0}
ppo: {steps_per_env: 32, epochs: 5, minibatch: 4096, lr: 0.00005, desired_kl: 0.05, lr_min: 0.000001, lr_max: 0.0003}
run: {name: stage1_slashleft_teacher, max_wall_s: 1500, save_every: 10, eval_every: 10, eval_clips: 1, eval_steps: 200,
      snapshot_every: 25, torch_threads: 2, init_from: checkpoints/clip_teacher.pt}
