# Curriculum step 22: step 20c's DAgger with a third teacher for FSM A2's episodes. Step 21
# (configs/stage1_a2_arm.yaml, PPO from the shipped checkpoint on A2's mix under the sword arm)
# reaches A2's goal in 14/20 at snapshot 600 (the shipped checkpoint: 1/20) but A1's in 11/20 (19/20),
# falling under the slash-walk and not getting up. Here the shipped student (20c snapshot 200, `git show 17d7ebf:checkpoints/mhc_policy.pt
# > runs/checkpoint_17d7ebf.pt`) goes on learning from step 20c's two teachers, and from step 21's
# snapshot in the joystick episodes under the sword arm (label "joystick:joystick_sword_arm...")
# while they are not down; step 21's joystick mix, 20c's fallen starts (0.3).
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
ppo: {steps_per_env: 32}  # the rollout's length; no PPO update runs
distill: {walk_teacher: runs/checkpoint_7528316.pt, getup_teacher: runs/stage1_getup_sharpen/snapshots/policy_000750.pt,
          label_teachers: {"joystick:joystick_sword_arm": runs/stage1_a2_arm/snapshots/policy_000600.pt},
          lr: 0.0003, buffer: 65536, minibatch: 4096, updates: 24}
run: {name: stage1_distill_a2, max_wall_s: 3000, save_every: 10, eval_every: 10, eval_clips: 16, eval_steps: 150,
      snapshot_every: 25, torch_threads: 2, init_from: runs/checkpoint_17d7ebf.pt}
