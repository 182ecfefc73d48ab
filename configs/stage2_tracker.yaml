# Curriculum step 85, session 33: a first Stage-2 teacher. Issue 4's Stage 2 is the paper's Table 1 on
# all 87 clips; the shipped student falls in most of them under a full directive (imitation success
# 0.138, fallen in 0.6-0.8 of the frames of every walk and run) and so does the nine-clip PPO tracker
# it was distilled from (checkpoints/clip_teacher.pt: 0.149 over the 87). This is that tracker's
# recipe (configs/stage1_clip_teacher_long.yaml: full directive, one segment of 120-240 frames from
# any frame leaving 30, drift termination at 1 m) on all 87 clips, from it, with the fall clips'
# lying starts lifted onto the floor (sim/floor.py) and no fallen-pose starts (the imitation suite
# starts every clip at its first frame). Stopped at wall 2,121 s (iteration 680) and resumed to 3,600: steps 86
# (stage2_tracker_priority.yaml: prioritised clips) and 87 (stage2_tracker_kl.yaml: a smaller PPO step) run
# from the same state to the same wall.
env:
  n_envs: 128
  nthread: 2
  bank_size: 512
  fallen_init_prob: 0.0
  start_clearance: 0.01
  max_body_error: 1.0
  actions: {velocity_target: true}
  rewards: {w_upright: 0.3, track_when_down: false}
  episode:
    length: 240
    mplus_prob: 0.0
    mask_presets: [full]
    joint_mask_prob: 0.0
    any_start_min_frames: 30
    one_segment: true
network: {log_std: -2.0}
ppo: {steps_per_env: 32, epochs: 5, minibatch: 4096, lr: 0.00005, desired_kl: 0.05, lr_min: 0.000001, lr_max: 0.0003}
run: {name: stage2_tracker, max_wall_s: 3600, save_every: 10, eval_every: 20, eval_clips: 29, eval_steps: 240,
      snapshot_every: 25, torch_threads: 2, init_from: checkpoints/clip_teacher.pt}
