# Curriculum step 23: step 21's PPO on A2's mix (the sword arm alone from the clip, crouched
# backward joystick commands), now from the checkpoint shipped in session 12 (step 22, a DAgger
# student of step 21 among others: `git show cc83ab4:checkpoints/mhc_policy.pt >
# runs/checkpoint_cc83ab4.pt`), with step 22's share of fallen starts (0.3): in FSM A2, 169 of the 260
# set-offs after a get-up in 120 runs fell within 2 s (tasks/a2_crouch_walk_backwards.fsm.yaml).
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
run: {name: stage1_a2_ppo, max_wall_s: 3300, save_every: 10, eval_every: 10, eval_clips: 16, eval_steps: 150,
      snapshot_every: 25, torch_threads: 2, init_from: runs/checkpoint_cc83ab4.pt}
