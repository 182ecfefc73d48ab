# Curriculum step 46, session 23 (a pilot left running for the next session): the committed clip
# teacher (checkpoints/clip_teacher.pt, step 33: 3 of 7 on the Stage-1 clip check) continued by PPO
# with its failures weighted up: in the check the taunts fall (the pelvis down to 0.08 m where the
# clips' lowest is 0.69-0.70 m) and Atk_SlashDown stoops to 0.32 m (the clip's 0.55 m). Step 44's get-up
# teacher came from episodes that were all the situation its check tests; here Taunt_Roar and
# Atk_SlashDown draw 4 times their ASE weight and Taunt_PoundChest twice. Otherwise step 33.
env:
  n_envs: 128
  nthread: 2
  bank_size: 512
  fallen_init_prob: 0.05
  getup_grace_steps: 150
  max_body_error: 1.0
  actions: {velocity_target: true}
  rewards: {w_upright: 0.3, track_when_down: false}
  clips: [Atk_SlashRight, Atk_SlashLeft, Atk_SlashDown, Atk_SlashUp, Taunt_Roar, Taunt_PoundChest,
          Taunt_ShieldKnock, Idle_Ready, Idle_Battle]
  clip_weight_scale: {Taunt_Roar: 4, Atk_SlashDown: 4, Taunt_PoundChest: 2}
  episode:
    length: 240
    mplus_prob: 0.0
    mask_presets: [full]
    joint_mask_prob: 0.0
    any_start_min_frames: 30
    one_segment: true
network: {log_std: -2.0}
ppo: {steps_per_env: 32, epochs: 5, minibatch: 4096, lr: 0.00005, desired_kl: 0.05, lr_min: 0.000001, lr_max: 0.0003}
run: {name: stage1_clip_teacher_taunts, max_wall_s: 2640, save_every: 10, eval_every: 10, eval_clips: 9, eval_steps: 240,
      snapshot_every: 25, torch_threads: 2, init_from: checkpoints/clip_teacher.pt}
