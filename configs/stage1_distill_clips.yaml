# Curriculum step 34, session 20: the shipped student learns whole-clip tracking from the clip
# teacher (checkpoints/clip_teacher.pt, step 33's snapshot 350: 3 of 7 on the Stage-1 clip check
# against the shipped checkpoint's 0) by DAgger, and keeps the rest from itself. The clip teacher
# (actions.velocity_target, its labels translated to the student's PD targets) labels the states of
# fully specified episodes (mask "full", no joints masked: all it was trained on) on its 9 clips,
# not down; everything else, the joystick and the get-up included, keeps the shipped checkpoint's
# own action (self-labelling: it anchors what the student does already). The shipped checkpoint's
# episode mix, with more whole directives ("full" 7 of 13 presets, joint masks 0.3, joystick
# episodes 0.4) and the slashes and taunts at 10x. The clip teacher labelled 2.5% of the states
# (own_teacher_frac, 0.2-6.4%): step 35 (stage1_distill_clips_focus.yaml) gives it more.
# runs/checkpoint_cc83ab4.pt: the checkpoint shipped in sessions 12-21 (`git show
# cc83ab4:checkpoints/mhc_policy.pt > runs/checkpoint_cc83ab4.pt`).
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
  clip_weight_scale: {Atk_SlashRight: 10, Atk_SlashLeft: 10, Atk_SlashDown: 10, Atk_SlashUp: 10, Standoff_Swing: 4,
                      Taunt_Roar: 10, Taunt_PoundChest: 10, Taunt_ShieldKnock: 10, Fall_Backward: 2, Fall_Left: 2,
                      Fall_Right: 2}
  episode:
    mplus_prob: 0.3
    joint_mask_prob: 0.3
    mask_presets: [full, full, full, full, full, full, full, root, root, joystick_upper, proprio, proprio_fk, keypoints]
    joystick: {prob: 0.4, masks: [root, joystick_upper, joystick_sword_arm, joystick_sword_arm],
               direction_probs: [0.35, 0.45, 0.1, 0.1], crouch_prob: 0.4}
network: {log_std: -2.9}
ppo: {steps_per_env: 32}  # the rollout's length; no PPO update runs
distill: {walk_teacher: runs/checkpoint_cc83ab4.pt,
          clip_teachers: {checkpoints/clip_teacher.pt: [Atk_SlashRight, Atk_SlashLeft, Atk_SlashDown, Atk_SlashUp,
                                                        Taunt_Roar, Taunt_PoundChest, Taunt_ShieldKnock, Idle_Ready,
                                                        Idle_Battle]},
          lr: 0.0001, buffer: 65536, minibatch: 4096, updates: 16}
run: {name: stage1_distill_clips, max_wall_s: 5400, save_every: 10, eval_every: 10, eval_clips: 16, eval_steps: 150,
      snapshot_every: 25, torch_threads: 2, init_from: runs/checkpoint_cc83ab4.pt}
