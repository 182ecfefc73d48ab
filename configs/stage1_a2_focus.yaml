# Curriculum step 8b (warm start from step 8 at 6.76M samples: runs/stage1_a2/snapshots/policy_001650.pt).
# After 6.8M samples of step 8 the policy backed up under a root-only command at 0.66 of the
# commanded speed, but with a clip driving the upper body at 0.1-0.2 (`python
# bench/backward_per_clip.py --checkpoint runs/stage1_a2/snapshots/policy_001500.pt`: all 36
# clips' upper bodies 0.13 on average, WalkBackward01's own 0.11), flat over the last 2.5M samples.
# Is it the share of such commands or something the share cannot fix? Here most joystick
# episodes carry an upper body and most commands go backward, at walking speeds (0.3-0.9 m/s,
# the data's backward walks; step 8 asked up to 1.2 m/s backward and sideways).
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
    joystick: {prob: 0.7, masks: [root, joystick_upper, joystick_upper, joystick_upper],
               direction_probs: [0.25, 0.55, 0.1, 0.1], side_speed: [0.3, 0.9], crouch_prob: 0.4}
network: {log_std: -2.9}
ppo: {steps_per_env: 32, epochs: 5, minibatch: 1024, lr: 0.0002, desired_kl: 0.01}
run: {name: stage1_a2_focus, max_wall_s: 9000, save_every: 10, eval_every: 10, eval_clips: 16, eval_steps: 150,
      snapshot_every: 150, torch_threads: 2, init_from: runs/stage1_a2/snapshots/policy_001650.pt}
