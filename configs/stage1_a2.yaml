# Curriculum step 8 (warm start from the shipped step 6, checkpoints/mhc_policy.pt at 11.8M).
# Step 6 cannot walk backward under an upper-body directive: told to back up at 0.6 m/s facing
# away while a sword clip drives the upper body it covers -0.54..+0.54 m in 4 s, -0.09 of the
# distance on average (`mhc eval stage1`, backward_upper; results/eval/stage1.json). Step 7 made
# backward-crouched-with-upper-body commands 1.5% of episodes (0.4 joystick x 0.25 backward x 0.3
# crouched x 1/2 joystick_upper) and learnt nothing of it in 6M samples. Here it is ~7% (0.6 x 0.4
# x 0.45 x 2/3) and backward-with-upper-body ~16%; the sword clips that drive the upper body are
# drawn 3x as often. Forward stays 40% of commands; clip episodes (slashes, taunts, falls) 40%.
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
  clip_weight_scale: {Atk_SlashRight: 3, Atk_SlashLeft: 3, Atk_SlashDown: 3, Atk_SlashUp: 3, Standoff_Swing: 3,
                      Sword_ParryCrouch: 3, Taunt_Roar: 2, Taunt_PoundChest: 2, Taunt_ShieldKnock: 2,
                      Fall_Backward: 2, Fall_Left: 2, Fall_Right: 2}
  episode:
    mplus_prob: 0.3
    mask_presets: [full, full, full, root, root, joystick_upper, joystick_upper, proprio, proprio_fk, keypoints]
    joystick: {prob: 0.6, masks: [root, joystick_upper, joystick_upper], direction_probs: [0.4, 0.4, 0.1, 0.1],
               crouch_prob: 0.45}
network: {log_std: -2.9}
ppo: {steps_per_env: 32, epochs: 5, minibatch: 1024, lr: 0.0002, desired_kl: 0.01}
run: {name: stage1_a2, max_wall_s: 9000, save_every: 10, eval_every: 10, eval_clips: 16, eval_steps: 150,
      snapshot_every: 150, torch_threads: 2, init_from: runs/checkpoint_efd500a.pt}  # step 6 at 11.8M samples
