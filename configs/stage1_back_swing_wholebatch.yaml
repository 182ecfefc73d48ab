# Curriculum step 12b: step 12 (configs/stage1_back_swing.yaml) with whole-rollout minibatches
# (5 steps an iteration instead of 20) and the KL target back on, which at 4,096 samples a step
# holds the lr near 2e-5 (bench/ppo_start_kl.py: approx_kl 0.013, clip fraction 0.17 there; 1,024-
# sample minibatches at 2e-5: 0.031 and 0.36). Same warm start and episode mix as step 12.
# runs/checkpoint_7528316.pt: the checkpoint shipped in sessions 8-10 (`git show
# 7528316:checkpoints/mhc_policy.pt > runs/checkpoint_7528316.pt`).
env:
  n_envs: 128
  nthread: 2
  bank_size: 512
  fallen_init_prob: 0.05
  max_path_error: 1.0
  clips: [WalkForward01, WalkForward02, WalkBackward01, WalkBackward02, WalkLeft01, WalkLeft02, WalkRight01, WalkRight02,
          RunForward, RunBackward, RunLeft, RunRight, TurnLeft90, TurnLeft180, TurnRight90, TurnRight180,
          Idle_Ready, Idle_Alert, Idle_Battle, "Idle_Ready(0)", "Idle_Alert(0)", "Idle_Battle(0)", Standoff_Circle,
          Standoff_Swing, Atk_SlashRight, Atk_SlashLeft, Atk_SlashDown, Atk_SlashUp, Taunt_Roar, Taunt_PoundChest,
          Taunt_ShieldKnock, Shield_BlockCrouch, Sword_ParryCrouch, Fall_Backward, Fall_Left, Fall_Right]
  clip_weight_scale: {Atk_SlashRight: 2, Atk_SlashLeft: 2, Atk_SlashDown: 2, Atk_SlashUp: 2, Standoff_Swing: 3,
                      Taunt_Roar: 2, Taunt_PoundChest: 2, Taunt_ShieldKnock: 2, Fall_Backward: 2, Fall_Left: 2,
                      Fall_Right: 2}
  episode:
    mplus_prob: 0.3
    mask_presets: [full, full, root, joystick_upper, joystick_upper, joystick_upper, joystick_upper, proprio, proprio_fk, keypoints]
    joystick: {prob: 0.5, direction_probs: [0.4, 0.4, 0.1, 0.1], crouch_prob: 0.35}
network: {log_std: -2.9}
ppo: {steps_per_env: 32, epochs: 5, minibatch: 4096, lr: 0.00002, desired_kl: 0.01, lr_min: 0.000001, lr_max: 0.0002}
run: {name: stage1_back_swing_wholebatch, max_wall_s: 5400, save_every: 10, eval_every: 10, eval_clips: 16, eval_steps: 150,
      snapshot_every: 50, torch_threads: 2, init_from: runs/checkpoint_7528316.pt}
