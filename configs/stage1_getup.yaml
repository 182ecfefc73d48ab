# Curriculum step 13: real get-ups. A pose folded over on all fours (pelvis at standing height,
# head below it, propped on the sword and shield) passed the fall test, so fallen starts learnt to
# stop there: all 8 of the shipped checkpoint's `mhc eval stage1` get-ups end so. With the
# head-over-pelvis rule (env.HEAD_OVER_PELVIS) such a pose is down and ends the episode after the
# get-up grace. Warm start from the shipped checkpoint with step 11's episode mix, fallen starts
# at 0.3 (step 11: 0.05; the paper: 0.1), and step 12b's whole-rollout minibatches with the KL target.
# runs/checkpoint_7528316.pt: the checkpoint shipped in sessions 8-10 (`git show
# 7528316:checkpoints/mhc_policy.pt > runs/checkpoint_7528316.pt`).
env:
  n_envs: 128
  nthread: 2
  bank_size: 512
  fallen_init_prob: 0.3
  max_path_error: 1.0
  clips: [WalkForward01, WalkForward02, WalkBackward01, WalkBackward02, WalkLeft01, WalkLeft02, WalkRight01, WalkRight02,
          RunForward, RunBackward, RunLeft, RunRight, TurnLeft90, TurnLeft180, TurnRight90, TurnRight180,
          Idle_Ready, Idle_Alert, Idle_Battle, "Idle_Ready(0)", "Idle_Alert(0)", "Idle_Battle(0)", Standoff_Circle,
          Standoff_Swing, Atk_SlashRight, Atk_SlashLeft, Atk_SlashDown, Atk_SlashUp, Taunt_Roar, Taunt_PoundChest,
          Taunt_ShieldKnock, Shield_BlockCrouch, Sword_ParryCrouch, Fall_Backward, Fall_Left, Fall_Right]
  clip_weight_scale: {Atk_SlashRight: 2, Atk_SlashLeft: 2, Atk_SlashDown: 2, Atk_SlashUp: 2, Standoff_Swing: 2,
                      Taunt_Roar: 2, Taunt_PoundChest: 2, Taunt_ShieldKnock: 2, Fall_Backward: 2, Fall_Left: 2,
                      Fall_Right: 2}
  episode:
    mplus_prob: 0.3
    mask_presets: [full, full, full, root, root, joystick_upper, joystick_upper, proprio, proprio_fk, keypoints]
    joystick: {prob: 0.45, direction_probs: [0.5, 0.3, 0.1, 0.1], crouch_prob: 0.25}
network: {log_std: -2.9}
ppo: {steps_per_env: 32, epochs: 5, minibatch: 4096, lr: 0.00002, desired_kl: 0.01, lr_min: 0.000001, lr_max: 0.0002}
run: {name: stage1_getup, max_wall_s: 3900, save_every: 10, eval_every: 10, eval_clips: 16, eval_steps: 150,
      snapshot_every: 50, torch_threads: 2, init_from: runs/checkpoint_7528316.pt}
