# Curriculum step 45, session 23: from the checkpoint shipped in session 22 (step 40's snapshot 175)
# as step 43, with step 44's PPO get-up teacher (configs/stage1_getup_teacher.yaml, committed as
# checkpoints/getup_teacher.pt) labelling the states down (env.down: on the ground, or a fallen start
# not up yet) instead of raised walking-teacher labels. It stands under the check's plain directive
# (its snapshot 425, committed: 62 of 64 within 5 s; the walking teacher 27). Most fallen starts are under the
# standing joystick the teacher was trained on (fallen_stand_prob 0.7); the rest keep their
# episode's directive, as the FSMs' get-ups under `idle` and the rise joystick are near it.
# runs/checkpoint_cc83ab4.pt: the checkpoint shipped in sessions 12-21 (`git show
# cc83ab4:checkpoints/mhc_policy.pt > runs/checkpoint_cc83ab4.pt`).
env:
  n_envs: 128
  nthread: 2
  bank_size: 512
  fallen_init_prob: 0.3
  fallen_stand_prob: 0.7
  rising_start_prob: 0.5
  getup_grace_steps: 150
  rewards: {w_upright: 0.3, track_when_down: false}
  max_path_error: 1.0
  max_body_error: 1.0
  actions: {velocity_target: true, residual_scale: 1.0}
  clips: [WalkForward01, WalkForward02, WalkBackward01, WalkBackward02, WalkLeft01, WalkLeft02, WalkRight01, WalkRight02,
          RunForward, RunBackward, RunLeft, RunRight, TurnLeft90, TurnLeft180, TurnRight90, TurnRight180,
          Idle_Ready, Idle_Alert, Idle_Battle, "Idle_Ready(0)", "Idle_Alert(0)", "Idle_Battle(0)", Standoff_Circle,
          Standoff_Swing, Atk_SlashRight, Atk_SlashLeft, Atk_SlashDown, Atk_SlashUp, Taunt_Roar, Taunt_PoundChest,
          Taunt_ShieldKnock, Shield_BlockCrouch, Sword_ParryCrouch, Fall_Backward, Fall_Left, Fall_Right]
  clip_weight_scale: {Atk_SlashRight: 20, Atk_SlashLeft: 20, Atk_SlashDown: 20, Atk_SlashUp: 20, Standoff_Swing: 4,
                      Taunt_Roar: 20, Taunt_PoundChest: 20, Taunt_ShieldKnock: 20, Fall_Backward: 2, Fall_Left: 2,
                      Fall_Right: 2}
  episode:
    mplus_prob: 0.3
    one_segment_prob: 0.35
    joint_mask_prob: 0.15
    mask_presets: [full, full, full, full, full, full, full, full, root, proprio, proprio_fk, keypoints]
    joystick: {prob: 0.55, masks: [root, joystick_upper, joystick_sword_arm, joystick_sword_arm],
               direction_probs: [0.35, 0.45, 0.1, 0.1], crouch_prob: 0.4}
network: {log_std: -2.9}
ppo: {steps_per_env: 32}  # the rollout's length; no PPO update runs
distill: {walk_teacher: runs/checkpoint_cc83ab4.pt, getup_teacher: checkpoints/getup_teacher.pt,
          clip_teachers: {checkpoints/clip_teacher.pt: [Atk_SlashRight, Atk_SlashLeft, Atk_SlashDown, Atk_SlashUp,
                                                        Taunt_Roar, Taunt_PoundChest, Taunt_ShieldKnock, Idle_Ready,
                                                        Idle_Battle]},
          lr: 0.0003, buffer: 131072, minibatch: 4096, updates: 32}
run: {name: stage1_distill_getup, max_wall_s: 1680, save_every: 10, eval_every: 10, eval_clips: 16, eval_steps: 150,
      snapshot_every: 25, torch_threads: 2, init_from: runs/stage1_distill_clips_range/snapshots/policy_000175.pt}
