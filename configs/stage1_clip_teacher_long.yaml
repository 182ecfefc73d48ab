# Curriculum step 33, session 19: step 30 (configs/stage1_clip_teacher_nofalls.yaml) continued from its
# snapshot 800 with episodes up to 240 steps instead of 120. Step 30 passed the three slashes of the
# clip check (46-70 frames) but the two taunts (169 and 215 frames) fell at 3.5-4.5 s of the check's
# whole-clip rollout from the first frame, after 0.2-0.4 m of root drift: with one segment per episode
# of at most 120 steps (4 s) the policy never met the states 4 s of tracking leads to. Segments now
# run 120-240 frames from any frame leaving 30 (each clip's whole from its first frame included); the
# quick evaluation scores each clip over up to 240 steps (its whole).
env:
  n_envs: 128
  nthread: 2
  bank_size: 512
  fallen_init_prob: 0.05
  getup_grace_steps: 150
  max_body_error: 1.0
  actions: {velocity_target: true}
  rewards: {w_upright: 0.3, track_when_down: false}
  clips: [Atk_SlashRight, Atk_SlashLeft, Atk_SlashDown, Atk_SlashUp, Taunt_Roar, Taunt_PoundChest,
          Taunt_ShieldKnock, Idle_Ready, Idle_Battle]
  episode:
    length: 240
    mplus_prob: 0.0
    mask_presets: [full]
    joint_mask_prob: 0.0
    any_start_min_frames: 30
    one_segment: true
network: {log_std: -2.0}
ppo: {steps_per_env: 32, epochs: 5, minibatch: 4096, lr: 0.00005, desired_kl: 0.05, lr_min: 0.000001, lr_max: 0.0003}
run: {name: stage1_clip_teacher_long, max_wall_s: 6000, save_every: 10, eval_every: 10, eval_clips: 9, eval_steps: 240,
      snapshot_every: 25, torch_threads: 2, init_from: runs/stage1_clip_teacher_nofalls/snapshots/policy_000800.pt}
