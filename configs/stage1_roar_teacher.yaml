# Curriculum step 50, session 24 (a pilot): step 46's snapshot 75 (checkpoints/clip_teacher_taunts.pt)
# continued by PPO on Taunt_Roar alone. Its deterministic rollout passes the Stage-1 check's Roar,
# but with Gaussian noise of sigma 0.02 on its action means it passes 1 of 4 rollouts, at 0.05 none
# (Taunt_PoundChest 3 of 4 at both), and no DAgger student has passed it (their actions stay within
# 0.013-0.040 of its labels until they fall). Here every episode is Roar: its PPO episodes, sampled
# at std exp(-2) = 0.135, are the noisy rollouts to get through. Starts anywhere leaving 30 frames.
env:
  n_envs: 128
  nthread: 2
  bank_size: 512
  fallen_init_prob: 0.0
  max_body_error: 1.0
  actions: {velocity_target: true}
  rewards: {w_upright: 0.3, track_when_down: false}
  clips: [Taunt_Roar]
  episode:
    length: 240
    mplus_prob: 0.0
    mask_presets: [full]
    joint_mask_prob: 0.0
    any_start_min_frames: 30
    one_segment: true
network: {log_std: -2.0}
ppo: {steps_per_env: 32, epochs: 5, minibatch: 4096, lr: 0.00005, desired_kl: 0.05, lr_min: 0.000001, lr_max: 0.0003}
run: {name: stage1_roar_teacher, max_wall_s: 1500, save_every: 10, eval_every: 10, eval_clips: 1, eval_steps: 200,
      snapshot_every: 25, torch_threads: 2, init_from: checkpoints/clip_teacher_taunts.pt}
