# Curriculum step 27, session 17: step 26 (configs/stage1_clip_teacher_rsi.yaml: one clip per
# episode from any frame, std exp(-2.0)) from the same start for the same 40 minutes, with the drift
# rule at a mean body error of 1.0 m instead of 0.5. Under 26's snapshot 750 the fall clips still
# drifted 14-26 steps in, and acting by its mean it did no better on them than a zero action (PD
# targets at the clip's angles): median 26, 30, 20 steps on Fall_Right, Fall_Left, Fall_Backward
# against 25, 26, 21 (`python bench/episode_ends.py --config configs/stage1_clip_teacher_rsi.yaml
# --checkpoint runs/stage1_clip_teacher_rsi/snapshots/policy_000750.pt --actions mean|zero --clips
# Fall_Right,Fall_Left,Fall_Backward,Taunt_Roar --n-envs 64 --steps 150`): the episodes end before
# the falls can teach anything.
env:
  n_envs: 128
  nthread: 2
  bank_size: 512
  fallen_init_prob: 0.05
  getup_grace_steps: 150
  max_body_error: 1.0
  rewards: {w_upright: 0.3, track_when_down: false}
  clips: [Atk_SlashRight, Atk_SlashLeft, Atk_SlashDown, Atk_SlashUp, Taunt_Roar, Taunt_PoundChest,
          Taunt_ShieldKnock, Fall_Backward, Fall_Left, Fall_Right, Idle_Ready, Idle_Battle]
  episode:
    length: 120
    mplus_prob: 0.0
    mask_presets: [full]
    joint_mask_prob: 0.0
    any_start_min_frames: 30
    one_segment: true
network: {log_std: -2.0}
ppo: {steps_per_env: 32, epochs: 5, minibatch: 4096, lr: 0.00005, desired_kl: 0.05, lr_min: 0.000001, lr_max: 0.0003}
run: {name: stage1_clip_teacher_loose, max_wall_s: 2400, save_every: 10, eval_every: 10, eval_clips: 12, eval_steps: 150,
      snapshot_every: 25, torch_threads: 2, init_from: runs/stage1_clip_teacher_kl/snapshots/policy_000600.pt}
