# Curriculum step 56, session 25: step 54 continued from its shipped snapshot 150 (runs/checkpoint_c5f9913.pt:
# `git show c5f9913:checkpoints/mhc_policy.pt`), with step 55's PPO SlashDown teacher
# (checkpoints/clip_teacher_slashdown.pt) labelling Atk_SlashDown; the other teachers are step 54's.
# Shorter (16 minutes): the session's last minutes.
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
          clip_teachers: {checkpoints/clip_teacher.pt: [Atk_SlashRight, Atk_SlashUp, Taunt_ShieldKnock, Idle_Ready,
                                                        Idle_Battle],
                          checkpoints/clip_teacher_taunts.pt: [Taunt_PoundChest],
                          checkpoints/clip_teacher_slashdown.pt: [Atk_SlashDown],
                          checkpoints/clip_teacher_roar.pt: [Taunt_Roar],
                          checkpoints/clip_teacher_slashleft.pt: [Atk_SlashLeft]},
          lr: 0.0003, buffer: 131072, minibatch: 4096, updates: 32}
run: {name: stage1_distill_slashdown, max_wall_s: 960, save_every: 10, eval_every: 10, eval_clips: 16, eval_steps: 150,
      snapshot_every: 25, torch_threads: 2, init_from: runs/checkpoint_c5f9913.pt}
