# Curriculum step 12 (warm start from the shipped checkpoint: 0.5 x step 6 + 0.5 x step 11's
# snapshot 1350). What FSM A2 asks for, more often than step 11 gave it: joystick episodes at 0.5
# (step 11: 0.45), backward commands at 0.4 of them (0.3), a crouch at 0.35 (0.25), joystick_upper
# masks (a clip's upper body over joystick commands) at 4 of 10 presets (2). A fixed lr of 2e-5
# (ASE's) in place of the KL target: bench/ppo_start_kl.py measures ~3e-7 of KL before the first
# step, so the 0.027 that held the adaptive step at lr_min (1e-5) is the updates' own, with the
# policy's small fixed std (exp(-2.9) = 0.055: a 0.0023 shift of each of 31 action means gives 0.027).
# Blend its snapshots with the warm start (mhc blend) to keep what the warm start had.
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
ppo: {steps_per_env: 32, epochs: 5, minibatch: 1024, lr: 0.00002}
run: {name: stage1_back_swing, max_wall_s: 5400, save_every: 10, eval_every: 10, eval_clips: 16, eval_steps: 150,
      snapshot_every: 50, torch_threads: 2, init_from: runs/checkpoint_7528316.pt}
