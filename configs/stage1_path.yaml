# Curriculum step 5 (warm start from step 4, runs/stage1_joystick/policy.pt at 3.93M samples).
# Under a walk's root-only directive steps 3 and 4 stood still: WalkForward01 masked to `root`
# moved the pelvis 0.14 m in 3.9 s where the clip walks 2.5 m (`mhc eval stage1`, root_follow;
# tests/test_env.py test_a_velocity_only_directive_drifts_when_its_path_is_left_behind has the rule). Standing
# kept height and facing, 0.55 of a perfect step's tracking reward, and nothing ended the episode.
# This step ends a velocity-only episode once the pelvis is env.max_path_error (1 m) from the path
# its velocities integrate to; everything else as step 4.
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
  clip_weight_scale: {RunForward: 3, RunBackward: 3, RunLeft: 3, RunRight: 3, WalkForward01: 2, WalkForward02: 2,
                      WalkLeft01: 2, WalkLeft02: 2, WalkRight01: 2, WalkRight02: 2}
  episode:
    mplus_prob: 0.3
    mask_presets: [full, full, root, root, root, root, root, joystick_upper, joystick_upper, joystick_upper, proprio,
                   proprio_fk, keypoints]
network: {log_std: -2.9}
ppo: {steps_per_env: 32, epochs: 5, minibatch: 1024, lr: 0.0002, desired_kl: 0.01}
run: {name: stage1_path, max_wall_s: 9000, save_every: 10, eval_every: 10, eval_clips: 16, eval_steps: 150,
      torch_threads: 2, init_from: runs/stage1_joystick/policy.pt}  # step 4 at 3.93M samples
