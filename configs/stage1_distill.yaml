# Curriculum step 20b: distillation (DAgger, mhc_core/training/distill.py) instead of PPO. The
# shipped checkpoint walks (velocity error 0.14 m/s, staying up 17 of 20) and does not get up;
# step 18's snapshot 750 gets up (34 of 64 trials) and walks worse (0.29, 12 of 20), and PPO (step
# 19) and blends did not give one policy both. Here the student acts; the shipped checkpoint labels
# its states, except a fallen start's until it is up again, which step 18 labels (the rule of the
# time; step 20c's env.down, which the code now uses, adds a humanoid on the ground now). The
# student starts as step 18. Step 20a, the same from the shipped checkpoint (init_from:
# checkpoints/mhc_policy.pt), kept its walk and got up in 4-5 of 32 trials at 0.4-0.8M samples.
# Fallen starts at 0.3 (half from the fall clips' rising frames) so that a fifth or so of the
# labels are get-up ones; otherwise step 19's episodes. The reward is only logged.
# runs/checkpoint_7528316.pt: the checkpoint shipped in sessions 8-10 (`git show
# 7528316:checkpoints/mhc_policy.pt > runs/checkpoint_7528316.pt`).
env:
  n_envs: 128
  nthread: 2
  bank_size: 512
  fallen_init_prob: 0.3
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
ppo: {steps_per_env: 32}  # the rollout's length; no PPO update runs
distill: {walk_teacher: runs/checkpoint_7528316.pt, getup_teacher: runs/stage1_getup_sharpen/snapshots/policy_000750.pt,
          lr: 0.0001, buffer: 65536, minibatch: 4096, updates: 8}
run: {name: stage1_distill_b, max_wall_s: 3600, save_every: 10, eval_every: 10, eval_clips: 16, eval_steps: 150,
      snapshot_every: 25, torch_threads: 2, init_from: runs/stage1_getup_sharpen/snapshots/policy_000750.pt}
