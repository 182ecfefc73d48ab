# Curriculum step 51, session 25: step 48's DAgger mix continued from its shipped snapshot 50
# (runs/checkpoint_f66c810.pt: `git show f66c810:checkpoints/mhc_policy.pt`), with step 50's PPO
# Roar teacher labelling Taunt_Roar: its snapshot 450 passed Roar in 1 of 1 deterministic and 8 of 8
# noisy rollouts (bench/clip_noise.py, sigma 0.02 and 0.05), where the taunts teacher passed 1 of 8.
# That snapshot was lost with the machine before it was committed; step 50 rerun gave the teacher this
# config now names (checkpoints/clip_teacher_roar.pt), so a rerun of this config differs from the
# measured run in that teacher. The other teachers are step 48's.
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
          clip_teachers: {checkpoints/clip_teacher.pt: [Atk_SlashRight, Atk_SlashLeft, Atk_SlashUp, Taunt_ShieldKnock,
                                                        Idle_Ready, Idle_Battle],
                          checkpoints/clip_teacher_taunts.pt: [Atk_SlashDown, Taunt_PoundChest],
                          checkpoints/clip_teacher_roar.pt: [Taunt_Roar]},
          lr: 0.0003, buffer: 131072, minibatch: 4096, updates: 32}
run: {name: stage1_distill_roar_teacher, max_wall_s: 1680, save_every: 10, eval_every: 10, eval_clips: 16, eval_steps: 150,
      snapshot_every: 25, torch_threads: 2, init_from: runs/checkpoint_f66c810.pt}
