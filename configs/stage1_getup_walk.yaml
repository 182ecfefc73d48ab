# Curriculum step 19: step 18 (configs/stage1_getup_sharpen.yaml) with the walking back in the mix.
# Step 18's snapshot 750 got up in 34 of 64 trials and ended up in 56, but its velocity error was 0.29
# m/s (shipped 0.14), it stayed up in 12 of 20 joystick episodes (17) and reached 9 of 20 A1 goals (20),
# falling walking under a slash. Its episodes started fallen 4 times in 10; the shipped checkpoint's
# steps 6 and 11 trained at 1 in 20. Here: fallen starts at 0.15 (rising frames still half of them),
# joystick episodes (walking, and walking under a slash with joystick_upper) at 0.55 instead of 0.45.
# Does the walk come back while the get-up stays? Warm start from step 18's snapshot 750.
env:
  n_envs: 128
  nthread: 2
  bank_size: 512
  fallen_init_prob: 0.15
  rising_start_prob: 0.5
  getup_grace_steps: 150
  rewards: {w_upright: 0.3, track_when_down: false}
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
    joystick: {prob: 0.55, direction_probs: [0.5, 0.3, 0.1, 0.1], crouch_prob: 0.25}
network: {log_std: -2.9}
ppo: {steps_per_env: 32, epochs: 5, minibatch: 4096, lr: 0.00002, desired_kl: 0.01, lr_min: 0.000001, lr_max: 0.0002}
run: {name: stage1_getup_walk, max_wall_s: 4200, save_every: 10, eval_every: 10, eval_clips: 16, eval_steps: 150,
      snapshot_every: 50, torch_threads: 2, init_from: runs/stage1_getup_sharpen/snapshots/policy_000750.pt}
