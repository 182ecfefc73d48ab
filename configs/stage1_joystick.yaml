# Curriculum step 4 (warm start from step 3, the checkpoint shipped at 18.6M samples). Step 3's
# joystick walk topped out at ~0.5 m/s whatever the command (`mhc eval stage1`: 2.0 m in 4 s at
# 1.5 m/s): runs were ~5% of episodes under a root-only directive (run clips 14% of the sampling
# weight x root masks 6/11). This step triples the runs' weight, doubles the walks' forward and
# sideways, and gives 8 of 13 episodes a root-only directive (plain joystick, or with the clip's
# upper body as an FSM's combine gives), everything else as step 3.
env:
  n_envs: 128
  nthread: 2
  bank_size: 512
  fallen_init_prob: 0.05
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
run: {name: stage1_joystick, max_wall_s: 9000, save_every: 10, eval_every: 10, eval_clips: 16, eval_steps: 150,
      torch_threads: 2, init_from: runs/stage1_drift/policy.pt}  # step 3 (shipped then as checkpoints/mhc_policy.pt)
