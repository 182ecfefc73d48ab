# Curriculum step 7 (warm start from the shipped step 6, checkpoints/mhc_policy.pt at 11.8M).
# Step 6 walks, runs, crouch-walks forward and walks while slashing under joystick commands, but
# told to back up toward a goal crouched while swinging (FSM A2) it walks forward, away from it:
# backward-and-crouched commands were 2% of step 6's (14% backward x 15% crouched). Here a
# quarter of the commands go backward and 3 in 10 are crouched (7.5% both); the rest as step 6.
# runs/checkpoint_efd500a.pt: step 6 at 11.8M, the checkpoint shipped then (`git show
# efd500a:checkpoints/mhc_policy.pt > runs/checkpoint_efd500a.pt`).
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
  clip_weight_scale: {Atk_SlashRight: 2, Atk_SlashLeft: 2, Atk_SlashDown: 2, Atk_SlashUp: 2, Taunt_Roar: 2,
                      Taunt_PoundChest: 2, Taunt_ShieldKnock: 2, Fall_Backward: 2, Fall_Left: 2, Fall_Right: 2}
  episode:
    mplus_prob: 0.3
    mask_presets: [full, full, full, root, root, joystick_upper, joystick_upper, proprio, proprio_fk, keypoints]
    joystick: {prob: 0.4, direction_probs: [0.45, 0.25, 0.15, 0.15], crouch_prob: 0.3}
network: {log_std: -2.9}
ppo: {steps_per_env: 32, epochs: 5, minibatch: 1024, lr: 0.0002, desired_kl: 0.01}
run: {name: stage1_backward, max_wall_s: 9000, save_every: 10, eval_every: 10, eval_clips: 16, eval_steps: 150,
      torch_threads: 2, init_from: runs/checkpoint_efd500a.pt}  # step 6 at 11.8M samples
