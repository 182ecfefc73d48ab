# Curriculum step 29, session 18: step 27 (configs/stage1_clip_teacher_loose.yaml: one clip per
# episode from any frame, std exp(-2.0), the drift rule at 1.0 m, the paper's gated reward) from the
# same start for the same 40 minutes, with the PD damping toward the clip's joint velocities
# (actions.velocity_target). With the root held on the clip and zero actions, damping toward zero
# velocity leaves the slashes' bodies 62-84 mm off and their sword tips over 1 m off in 3-6 frames;
# toward the clip's velocities 27-30 mm and none (`python bench/held_root.py [--velocity-target]`).
# Step 28 (the ungated reward) did not move the clip check in its 40 minutes. Piloted with max_wall_s
# 2400, then resumed (--resume) with 6000 and stopped by hand at 4,714 s (4.69M samples): the clip
# check had not moved (docs/model_card.md, 'Session 18').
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
          Taunt_ShieldKnock, Fall_Backward, Fall_Left, Fall_Right, Idle_Ready, Idle_Battle]
  episode:
    length: 120
    mplus_prob: 0.0
    mask_presets: [full]
    joint_mask_prob: 0.0
    any_start_min_frames: 30
    one_segment: true
network: {log_std: -2.0}
ppo: {steps_per_env: 32, epochs: 5, minibatch: 4096, lr: 0.00005, desired_kl: 0.05, lr_min: 0.000001, lr_max: 0.0003}
run: {name: stage1_clip_teacher_veltarget, max_wall_s: 6000, save_every: 10, eval_every: 10, eval_clips: 12, eval_steps: 150,
      snapshot_every: 25, torch_threads: 2, init_from: runs/stage1_clip_teacher_kl/snapshots/policy_000600.pt}
