# Curriculum step 24, sessions 15-16: a teacher for fully specified clips. The shipped student tracks
# none of Stage 1's clip checks (slashes, taunts, falls: success 0.00 in `mhc eval stage1`; it
# falls during the taunts, pelvis 0.07 m). Here PPO from it sees only those clips' kind, every
# episode fully specified (mask `full`, no joint masks, no joystick, no M+), with early
# termination on drifting from the clip (0.5 m). MaskedMimic's split: this tracker would be one
# of the teachers a DAgger student learns the fully specified episodes from.
# runs/checkpoint_cc83ab4.pt: the checkpoint shipped in sessions 12-21 (`git show
# cc83ab4:checkpoints/mhc_policy.pt > runs/checkpoint_cc83ab4.pt`).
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
    mplus_prob: 0.0
    mask_presets: [full]
    joint_mask_prob: 0.0
network: {log_std: -2.9}
ppo: {steps_per_env: 32, epochs: 5, minibatch: 4096, lr: 0.00002, desired_kl: 0.01, lr_min: 0.000001, lr_max: 0.0002}
run: {name: stage1_clip_teacher, max_wall_s: 3600, save_every: 10, eval_every: 10, eval_clips: 12, eval_steps: 150,
      snapshot_every: 25, torch_threads: 2, init_from: runs/checkpoint_cc83ab4.pt}
