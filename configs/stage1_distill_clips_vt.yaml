# Curriculum step 36, session 20: step 35 (configs/stage1_distill_clips_focus.yaml) from its
# snapshot 150 with the student's actions as the clip teacher's (actions.velocity_target: the PD
# target leads the directive's joint angle by its velocity). Translated into the residual mapping,
# 4.8% of the clip teacher's label entries were clipped at +-1 (10-20% on the sword arm's dofs; 0.13%
# in its own mapping): the student could not act as it did. Under the velocity target the clip
# teacher's labels are its own actions, a joystick episode's the same as before (no joint angles
# given: no velocity term), and 1.6% of the shipped checkpoint's labels elsewhere are clipped.
# runs/checkpoint_cc83ab4.pt: the checkpoint shipped in sessions 12-21 (`git show
# cc83ab4:checkpoints/mhc_policy.pt > runs/checkpoint_cc83ab4.pt`).
env:
  n_envs: 128
  nthread: 2
  bank_size: 512
  fallen_init_prob: 0.15
  rising_start_prob: 0.5
  getup_grace_steps: 150
  rewards: {w_upright: 0.3, track_when_down: false}
  max_path_error: 1.0
  max_body_error: 1.0
  actions: {velocity_target: true}
  clips: [WalkForward01, WalkForward02, WalkBackward01, WalkBackward02, WalkLeft01, WalkLeft02, WalkRight01, WalkRight02,
          RunForward, RunBackward, RunLeft, RunRight, TurnLeft90, TurnLeft180, TurnRight90, TurnRight180,
          Idle_Ready, Idle_Alert, Idle_Battle, "Idle_Ready(0)", "Idle_Alert(0)", "Idle_Battle(0)", Standoff_Circle,
          Standoff_Swing, Atk_SlashRight, Atk_SlashLeft, Atk_SlashDown, Atk_SlashUp, Taunt_Roar, Taunt_PoundChest,
          Taunt_ShieldKnock, Shield_BlockCrouch, Sword_ParryCrouch, Fall_Backward, Fall_Left, Fall_Right]
  clip_weight_scale: {Atk_SlashRight: 20, Atk_SlashLeft: 20, Atk_SlashDown: 20, Atk_SlashUp: 20, Standoff_Swing: 4,
                      Taunt_Roar: 20, Taunt_PoundChest: 20, Taunt_ShieldKnock: 20, Fall_Backward: 2, Fall_Left: 2,
                      Fall_Right: 2}
  episode:
    mplus_prob: 0.3
    joint_mask_prob: 0.15
    mask_presets: [full, full, full, full, full, full, full, full, root, proprio, proprio_fk, keypoints]
    joystick: {prob: 0.25, masks: [root, joystick_upper, joystick_sword_arm, joystick_sword_arm],
               direction_probs: [0.35, 0.45, 0.1, 0.1], crouch_prob: 0.4}
network: {log_std: -2.9}
ppo: {steps_per_env: 32}  # the rollout's length; no PPO update runs
distill: {walk_teacher: runs/checkpoint_cc83ab4.pt,
          clip_teachers: {checkpoints/clip_teacher.pt: [Atk_SlashRight, Atk_SlashLeft, Atk_SlashDown, Atk_SlashUp,
                                                        Taunt_Roar, Taunt_PoundChest, Taunt_ShieldKnock, Idle_Ready,
                                                        Idle_Battle]},
          lr: 0.0001, buffer: 131072, minibatch: 4096, updates: 16}
run: {name: stage1_distill_clips_vt, max_wall_s: 4200, save_every: 10, eval_every: 10, eval_clips: 16, eval_steps: 150,
      snapshot_every: 25, torch_threads: 2, init_from: runs/stage1_distill_clips_focus/snapshots/policy_000150.pt}
