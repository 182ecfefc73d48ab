# Curriculum step 28, session 18: step 27 (configs/stage1_clip_teacher_loose.yaml: one clip per
# episode from any frame, std exp(-2.0), the drift rule at 1.0 m) from the same start for the same
# 40 minutes, with the tracking reward ungated (rewards.gated false: every given term counts, as in
# DeepMimic and MaskedMimic's full-directive teacher). Rolling out step 27's snapshot 750 on these
# clips, the cascade's root terms (height, facing, root velocity, angular velocity) all passed on 4%
# of steps on the slashes, 13% on the falls and 15% on the taunts (`python bench/reward_gates.py
# --config configs/stage1_clip_teacher_loose.yaml --checkpoint
# runs/stage1_clip_teacher_loose/snapshots/policy_000750.pt`): the hinge-angle and body-position
# terms, the sword's among them, paid almost nothing. The Stage-1 clip check failed the slashes on
# the sword's global error (1.2-1.6 m mid-slash, 0.74 m out from the hand) with the root within 0.3 m.
env:
  n_envs: 128
  nthread: 2
  bank_size: 512
  fallen_init_prob: 0.05
  getup_grace_steps: 150
  max_body_error: 1.0
  rewards: {w_upright: 0.3, track_when_down: false, gated: false}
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
run: {name: stage1_clip_teacher_ungated, max_wall_s: 2400, save_every: 10, eval_every: 10, eval_clips: 12, eval_steps: 150,
      snapshot_every: 25, torch_threads: 2, init_from: runs/stage1_clip_teacher_kl/snapshots/policy_000600.pt}
