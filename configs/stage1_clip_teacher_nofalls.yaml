# Curriculum step 30, session 19: step 29 (configs/stage1_clip_teacher_veltarget.yaml: one clip per
# episode from any frame, std exp(-2.0), the drift rule at 1.0 m, the gated reward, the PD damping
# toward the clip's joint velocities) continued from its snapshot 650 (the lowest whole-clip mean so
# far, 293 mm) without the three fall clips. Over steps 25-29 the falls took a third of the samples
# and the policy did next to nothing there (session 17: a zero action drifts as late as the mean
# action); the slashes' failures are the root lagging the clip's lunge (0.34-0.38 m at 1 s) and the
# taunts' a fall at 2-3 s with the clip standing. Here those samples go to the slashes and taunts.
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
  episode:
    length: 120
    mplus_prob: 0.0
    mask_presets: [full]
    joint_mask_prob: 0.0
    any_start_min_frames: 30
    one_segment: true
network: {log_std: -2.0}
ppo: {steps_per_env: 32, epochs: 5, minibatch: 4096, lr: 0.00005, desired_kl: 0.05, lr_min: 0.000001, lr_max: 0.0003}
run: {name: stage1_clip_teacher_nofalls, max_wall_s: 6000, save_every: 10, eval_every: 10, eval_clips: 9, eval_steps: 150,
      snapshot_every: 25, torch_threads: 2, init_from: runs/stage1_clip_teacher_veltarget/snapshots/policy_000650.pt}
