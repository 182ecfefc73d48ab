# Curriculum step 6 (warm start from step 5 continued to 15.2M samples, runs/stage1_path/policy.pt).
# Steps 3-5 learnt the joystick only from the clips' own root motion, whose velocity and height
# oscillate with every stride and whose heading follows the walk; driven by constant joystick
# commands, step 5 moved at 0.4-0.6 of the commanded speed, and under combine(slash, joystick)
# turned late (README, A1). Here 4 in 10 episodes are joystick command sequences
# (env.episode.joystick, mhc_core/directives/joystick_episodes.py): a new command every 1.5-3 s in
# any heading, forward 0.3-1.6 m/s or backward/sideways 0.3-1.2 m/s, 15% standing, 15% crouched at
# 0.5-0.65 m, masked to the root (the joystick) or the root plus a clip's upper body (a slash while
# walking). The velocity-path termination (1 m) makes them follow. The other 6 in 10 are clip
# episodes as before, with the slashes, taunts and falls sampled twice as often as ASE's weights
# (Stage 1's clip check) instead of the runs and walks, and more of them fully specified.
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
    joystick: {prob: 0.4}
network: {log_std: -2.9}
ppo: {steps_per_env: 32, epochs: 5, minibatch: 1024, lr: 0.0002, desired_kl: 0.01}
run: {name: stage1_command, max_wall_s: 9000, save_every: 10, eval_every: 10, eval_clips: 16, eval_steps: 150,
      torch_threads: 2, init_from: runs/stage1_path/policy.pt}  # step 5 at 15.2M samples
