# Curriculum step 70, session 30: a teacher for Fall_Backward's way back up, by PPO from the shipped
# checkpoint (checkpoints/trajectory_base.pt: the same file). The student learns the clip's drop from
# a trajectory teacher (step 68) but no teacher so far rises on the clip's clock: placed at the clip's
# own lying pose (frames 60-100, `Fall_Backward@F` in the executor) the shipped controller tries to
# rise, falls back and fails 67-84 of the remaining frames (10% of 180 allowed). Step 47 trained the
# fall clips from starts anywhere, the drop included, which no physical humanoid follows (it outruns
# free fall), and every such start on the ground was thrown up: the clips' lying frames are 10-25 cm
# into the floor (sim/floor.py). Here the starts are Fall_Backward's frames 70-95 only (lying; the
# clip rises from ~95 to ~125), lifted onto the floor (env.start_clearance), one segment to the
# clip's end; the env and action mapping are the shipped checkpoint's, so its labels need no
# translation.
env:
  n_envs: 128
  nthread: 2
  bank_size: 512
  fallen_init_prob: 0.0
  start_clearance: 0.01
  max_body_error: 0.7
  actions: {velocity_target: true, residual_scale: 1.0}
  rewards: {w_upright: 0.3, track_when_down: false}
  clips: [Fall_Backward]
  episode:
    length: 240
    mplus_prob: 0.0
    mask_presets: [full]
    joint_mask_prob: 0.0
    any_start_min_frames: 86
    any_start_from: 70
    one_segment: true
network: {log_std: -2.0}
ppo: {steps_per_env: 32, epochs: 5, minibatch: 4096, lr: 0.00005, desired_kl: 0.05, lr_min: 0.000001, lr_max: 0.0003}
run: {name: stage1_fall_rise_teacher, max_wall_s: 1680, save_every: 10, eval_every: 10, eval_clips: 1, eval_steps: 200,
      snapshot_every: 10, torch_threads: 2, init_from: checkpoints/trajectory_base.pt}
