# Curriculum step 16: step 15 (configs/stage1_getup_rising.yaml) with no tracking reward while down.
# In 2.1M samples step 15 got up no more often than its warm start (1-3 of 32 fallen poses at
# snapshots 100-400; from 24 rising frames under a standing joystick 5 ended up, as the warm start).
# Its reward still favoured the folded pose: 0.125 from the height term plus 0.2 x upright()'s 0.22,
# against kneeling's ~0.1-0.15 on the fall clips' way up (upright() 0.45-0.7, the height term near 0).
# With `track_when_down: false` a humanoid down while its directive stands scores upright() alone
# (x 0.3 here): folded 0.07, kneeling 0.13-0.21, standing 0.3 + 0.5 x track. Fallen starts 0.4 (0.3),
# half of them from rising frames, 5 s of grace.
# runs/checkpoint_7528316.pt: the checkpoint shipped in sessions 8-10 (`git show
# 7528316:checkpoints/mhc_policy.pt > runs/checkpoint_7528316.pt`).
env:
  n_envs: 128
  nthread: 2
  bank_size: 512
  fallen_init_prob: 0.4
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
    joystick: {prob: 0.45, direction_probs: [0.5, 0.3, 0.1, 0.1], crouch_prob: 0.25}
network: {log_std: -2.9}
ppo: {steps_per_env: 32, epochs: 5, minibatch: 4096, lr: 0.00002, desired_kl: 0.01, lr_min: 0.000001, lr_max: 0.0002}
run: {name: stage1_getup_down, max_wall_s: 5400, save_every: 10, eval_every: 10, eval_clips: 16, eval_steps: 150,
      snapshot_every: 50, torch_threads: 2, init_from: runs/checkpoint_7528316.pt}
