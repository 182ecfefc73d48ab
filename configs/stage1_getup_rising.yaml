# Curriculum step 15: getting up under an ungated upright term and from rising frames. Steps 13-14
# (fallen starts at 0.3; step 14 with the facing term's k at 0.5) never got up more often than
# their warm start. Folded over on feet, sword and shield the pelvis is at the standing joystick
# directive's 0.73 m: the height term scores 1, the facing term ~0 gates off the rest, and a way up
# that first lowers the pelvis loses reward (the height term halves 17 cm off).
# `env.rewards.w_upright` adds, ungated, 0.2 x upright(): the head's height over the pelvis and
# above the ground, 1 for any standing clip frame, ~0.2 folded over or lying. Half the fallen starts
# begin on the way back up, in a fall clip's frame with the pelvis at 0.15-0.6 m
# (`rising_start_prob`, a reverse curriculum; the other half are the dropped poses). Fallen starts
# get 5 s before a fall ends them (the Stage-1 check's window; 3 s before). Otherwise step 13: warm
# start from the shipped checkpoint, step 11's mix, whole-rollout minibatches with the KL target.
# runs/checkpoint_7528316.pt: the checkpoint shipped in sessions 8-10 (`git show
# 7528316:checkpoints/mhc_policy.pt > runs/checkpoint_7528316.pt`).
env:
  n_envs: 128
  nthread: 2
  bank_size: 512
  fallen_init_prob: 0.3
  rising_start_prob: 0.5
  getup_grace_steps: 150
  rewards: {w_upright: 0.2}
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
run: {name: stage1_getup_rising, max_wall_s: 5400, save_every: 10, eval_every: 10, eval_clips: 16, eval_steps: 150,
      snapshot_every: 50, torch_threads: 2, init_from: runs/checkpoint_7528316.pt}
