# Curriculum step 26, session 17: step 25 (configs/stage1_clip_teacher_std.yaml) from the same
# start (step 24b's snapshot 600) with the same exploration std exp(-2.0), for the same 40
# minutes, and episodes as DeepMimic's: each one clip from any frame leaving at least 30
# (episode.any_start_min_frames), ending where the clip does (episode.one_segment, truncated, so
# bootstrapped). Under 24b's episodes a clip's later frames were reached only through its earlier
# ones: a fall clip's segment started in its first ~60 frames and drifted 10-41 steps in (session
# 17, bench/episode_ends.py), so its way back up was hardly trained; and 15% of the episodes ended
# at a jump between clips, which a full-directive teacher has no reason to learn to follow.
env:
  n_envs: 128
  nthread: 2
  bank_size: 512
  fallen_init_prob: 0.05
  getup_grace_steps: 150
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
run: {name: stage1_clip_teacher_rsi, max_wall_s: 2400, save_every: 10, eval_every: 10, eval_clips: 12, eval_steps: 150,
      snapshot_every: 25, torch_threads: 2, init_from: runs/stage1_clip_teacher_kl/snapshots/policy_000600.pt}
