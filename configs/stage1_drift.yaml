# Curriculum step 3 (warm start from the shipped checkpoint, step 2 at 10.96M samples). Step 2's
# tracking reward stayed flat at ~0.22 for 11M samples: standing still scored nearly as well as
# following the directive. This step adds early termination on drifting from the directive's
# positions (env.max_body_error / max_root_error), a sharper root-velocity term (rewards.py), and
# 20 PPO minibatch updates per iteration instead of 5 with rsl_rl's KL-adaptive step.
# The clips: step 2's locomotion set plus the actions and falls the FSM tasks direct.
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
  episode:
    mplus_prob: 0.3
    # joystick_upper (added at 4M samples, on resume): what an FSM's combine(clip, joystick) gives
    mask_presets: [full, full, root, root, root, root, joystick_upper, joystick_upper, proprio, proprio_fk, keypoints]
# network.log_std -2.0 -> -2.9 (the paper's value; added at 8.7M samples, on resume): joints the
# directive does not give use ASE's absolute mapping (scale up to pi), where exp(-2) explored with
# 0.42 rad of noise: under a joystick directive the policy shuffled instead of walking.
network: {log_std: -2.9}
ppo: {steps_per_env: 32, epochs: 5, minibatch: 1024, lr: 0.0002, desired_kl: 0.01}
run: {name: stage1_drift, max_wall_s: 9000, save_every: 10, eval_every: 10, eval_clips: 16, eval_steps: 150,
      torch_threads: 2, init_from: runs/stage1_locomotion/policy.pt}  # step 2 (it was shipped then, as checkpoints/mhc_policy.pt)
