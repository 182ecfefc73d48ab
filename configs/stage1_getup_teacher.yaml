# Curriculum step 44, session 23: a get-up teacher for DAgger's states down (distill.getup_teacher),
# by PPO from the walking teacher, every episode the Stage-1 get-up check's: a fallen start (a
# dropped pose, or a third of them a fall clip's frame on the way back up) under the standing
# joystick facing the pelvis (env.fallen_stand_prob 1), 5 s before a fall ends it. Steps 41-43 taught
# the student to stand from the crouch it settles in with the walking teacher's labels for a raised
# directive; it came within 0.09 of them and stood in 25-33 of 64 within 5 s (48 within 10 s at best):
# a teacher that stands under the plain directive is the other lever. It labels only states down,
# so what PPO costs its walking does not reach the student (session 14's PPO from a DAgger student
# lost the get-up on A2's mix, where fallen starts were 0.3 and scored nothing for rising).
# runs/checkpoint_cc83ab4.pt: the checkpoint shipped in sessions 12-21 (`git show
# cc83ab4:checkpoints/mhc_policy.pt > runs/checkpoint_cc83ab4.pt`).
env:
  n_envs: 128
  nthread: 2
  bank_size: 512
  fallen_init_prob: 1.0
  fallen_stand_prob: 1.0
  rising_start_prob: 0.3
  getup_grace_steps: 150
  rewards: {w_upright: 0.3, track_when_down: false}
  max_path_error: 1.0
  clips: [WalkForward01, WalkForward02, WalkBackward01, WalkBackward02, WalkLeft01, WalkLeft02, WalkRight01, WalkRight02,
          RunForward, RunBackward, RunLeft, RunRight, TurnLeft90, TurnLeft180, TurnRight90, TurnRight180,
          Idle_Ready, Idle_Alert, Idle_Battle, "Idle_Ready(0)", "Idle_Alert(0)", "Idle_Battle(0)", Standoff_Circle,
          Standoff_Swing, Atk_SlashRight, Atk_SlashLeft, Atk_SlashDown, Atk_SlashUp, Taunt_Roar, Taunt_PoundChest,
          Taunt_ShieldKnock, Shield_BlockCrouch, Sword_ParryCrouch, Fall_Backward, Fall_Left, Fall_Right]
  episode:
    mplus_prob: 0.3
    mask_presets: [full, full, full, root, root, joystick_upper, joystick_upper, proprio, proprio_fk, keypoints]
    joystick: {prob: 0.6, masks: [root, joystick_upper, joystick_sword_arm, joystick_sword_arm],
               direction_probs: [0.35, 0.45, 0.1, 0.1], crouch_prob: 0.4}
network: {log_std: -2.9}
ppo: {steps_per_env: 32, epochs: 5, minibatch: 4096, lr: 0.00002, desired_kl: 0.01, lr_min: 0.000001, lr_max: 0.0002}
run: {name: stage1_getup_teacher, max_wall_s: 1620, save_every: 10, eval_every: 50, eval_clips: 8, eval_steps: 150,
      snapshot_every: 25, torch_threads: 2, init_from: runs/checkpoint_cc83ab4.pt}
