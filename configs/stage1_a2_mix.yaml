# Curriculum step 9 (warm start from step 8b's snapshot 1800 at 7.4M samples:
# runs/stage1_a2_focus/snapshots/policy_001800.pt). Step 8b learnt to back up (joystick alone 1.03
# of the command, under an upper body 0.25-0.5) but trained on it forgot how to stay up under
# changing forward commands (stay-up 18/20, 16/20, 6/20 at snapshots 1800/2100/2400). Here the
# forward commands come back to half (step 6 had 0.6) with backward at 0.3 and joystick episodes
# at half, two thirds of them with an upper body. Started at the end of session 6, not evaluated.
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
    joystick: {prob: 0.5, masks: [root, joystick_upper, joystick_upper],
               direction_probs: [0.5, 0.3, 0.1, 0.1], side_speed: [0.3, 1.0], crouch_prob: 0.3}
network: {log_std: -2.9}
ppo: {steps_per_env: 32, epochs: 5, minibatch: 1024, lr: 0.0002, desired_kl: 0.01}
run: {name: stage1_a2_mix, max_wall_s: 9000, save_every: 10, eval_every: 10, eval_clips: 16, eval_steps: 150,
      snapshot_every: 150, torch_threads: 2, init_from: runs/stage1_a2_focus/snapshots/policy_001800.pt}
