# Curriculum step 10 (warm start from step 9's snapshot 1200 at 4.9M samples:
# runs/stage1_a2_mix/snapshots/policy_001200.pt). Steps 8b and 9 learnt to back up under an upper
# body (mhc eval stage1's backward_upper 0.37-0.67, shipped -0.09) but lost the stay-up check
# (random forward commands up to 1.5 m/s, a new heading every 2 s: 0.80-0.90 over step 9's
# snapshots 1200-2100, target 0.95). Step 9 had half of step 6's standing root-only forward
# commands (0.06 of episodes against 0.10); here they come back to 0.12 (joystick 0.55, half of it
# root-only, 0.55 forward, 0.2 crouched), backward with an upper body at 0.07 (step 9: 0.10).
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
  clip_weight_scale: {Atk_SlashRight: 3, Atk_SlashLeft: 3, Atk_SlashDown: 3, Atk_SlashUp: 3, Standoff_Swing: 3,
                      Sword_ParryCrouch: 3, Taunt_Roar: 2, Taunt_PoundChest: 2, Taunt_ShieldKnock: 2,
                      Fall_Backward: 2, Fall_Left: 2, Fall_Right: 2}
  episode:
    mplus_prob: 0.3
    mask_presets: [full, full, full, root, root, joystick_upper, joystick_upper, proprio, proprio_fk, keypoints]
    joystick: {prob: 0.55, masks: [root, joystick_upper], direction_probs: [0.55, 0.25, 0.1, 0.1],
               side_speed: [0.3, 1.0], crouch_prob: 0.2}
network: {log_std: -2.9}
ppo: {steps_per_env: 32, epochs: 5, minibatch: 1024, lr: 0.0002, desired_kl: 0.01}
run: {name: stage1_a2_balance, max_wall_s: 9000, save_every: 10, eval_every: 10, eval_clips: 16, eval_steps: 150,
      snapshot_every: 100, torch_threads: 2, init_from: runs/stage1_a2_mix/snapshots/policy_001200.pt}
