# Curriculum step 20c: step 20b (configs/stage1_distill.yaml) fitting its labels harder. 20b's get-up
# loss (squared action error summed over actions, on the get-up teacher's labels) sat at 0.20-0.25
# from 0.3M samples on, and its get-up stayed at 4-8 of 32 trials (the teacher: 17 of 32). Offline on
# 20b's last label buffer, 300 more minibatch steps took the held-out get-up loss from 0.216 to 0.141
# at lr 1e-4 and to 0.108 at 4e-4 (scratch): the fit is short of steps, not of capacity. Here: lr 3e-4,
# 24 minibatch steps an iteration (8), and env.down as the routing rule: the get-up teacher labels
# a humanoid on the ground now as well (before, one that got up and fell again got the walking
# teacher's labels). Warm start from 20b at 2.05M samples.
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
          lr: 0.0003, buffer: 65536, minibatch: 4096, updates: 24}
run: {name: stage1_distill_fit, max_wall_s: 2400, save_every: 10, eval_every: 10, eval_clips: 16, eval_steps: 150,
      snapshot_every: 25, torch_threads: 2, init_from: runs/stage1_distill_b/policy.pt}
