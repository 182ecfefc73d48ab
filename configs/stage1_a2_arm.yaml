# Curriculum step 21: what FSM A2 asks, with the sword arm alone from the clip. Under
# combine(clip(Standoff_Swing, mask=sword_arm), crouched backward joystick) the shipped checkpoint
# (step 20c) backs up at ~0.2 m/s but falls ~8 times a 60-s episode (A2: 1/20); with its whole upper
# body from the clip it covers 0.14 of the commanded distance (0/20). In its training mix a crouched
# backward command under an upper body was ~2% of the commands. Here: joystick episodes 0.6, half of
# them under the sword arm alone (joystick_sword_arm), backward 0.45 of the commands, crouched 0.4,
# Standoff_Swing drawn 4x; fallen starts as in step 19 (0.15). PPO from the checkpoint shipped in
# session 11 (`git show 17d7ebf:checkpoints/mhc_policy.pt > runs/checkpoint_17d7ebf.pt`).
env:
  n_envs: 128
  nthread: 2
  bank_size: 512
  fallen_init_prob: 0.15
  rising_start_prob: 0.5
  getup_grace_steps: 150
  rewards: {w_upright: 0.3, track_when_down: false}
  max_path_error: 1.0
  clips: [WalkForward01, WalkForward02, WalkBackward01, WalkBackward02, WalkLeft01, WalkLeft02, WalkRight01, WalkRight02,
          RunForward, RunBackward, RunLeft, RunRight, TurnLeft90, TurnLeft180, TurnRight90, TurnRight180,
          Idle_Ready, Idle_Alert, Idle_Battle, "Idle_Ready(0)", "Idle_Alert(0)", "Idle_Battle(0)", Standoff_Circle,
          Standoff_Swing, Atk_SlashRight, Atk_SlashLeft, Atk_SlashDown, Atk_SlashUp, Taunt_Roar, Taunt_PoundChest,
          Taunt_ShieldKnock, Shield_BlockCrouch, Sword_ParryCrouch, Fall_Backward, Fall_Left, Fall_Right]
  clip_weight_scale: {Atk_SlashRight: 2, Atk_SlashLeft: 2, Atk_SlashDown: 2, Atk_SlashUp: 2, Standoff_Swing: 4,
                      Taunt_Roar: 2, Taunt_PoundChest: 2, Taunt_ShieldKnock: 2, Fall_Backward: 2, Fall_Left: 2,
                      Fall_Right: 2}
  episode:
    mplus_prob: 0.3
    mask_presets: [full, full, full, root, root, joystick_upper, joystick_upper, proprio, proprio_fk, keypoints]
    joystick: {prob: 0.6, masks: [root, joystick_upper, joystick_sword_arm, joystick_sword_arm],
               direction_probs: [0.35, 0.45, 0.1, 0.1], crouch_prob: 0.4}
network: {log_std: -2.9}
ppo: {steps_per_env: 32, epochs: 5, minibatch: 4096, lr: 0.00002, desired_kl: 0.01, lr_min: 0.000001, lr_max: 0.0002}
run: {name: stage1_a2_arm, max_wall_s: 5400, save_every: 10, eval_every: 10, eval_clips: 16, eval_steps: 150,
      snapshot_every: 50, torch_threads: 2, init_from: runs/checkpoint_17d7ebf.pt}
