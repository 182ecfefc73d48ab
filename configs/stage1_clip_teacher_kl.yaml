# Curriculum step 24b, session 16: step 24 (configs/stage1_clip_teacher.yaml) went on from its
# snapshot 675 with a larger step and shorter episodes. In step 24 the adaptive learning rate sat at
# its 4e-6-9e-6 floor for the whole run: with the fixed action std exp(-2.9) = 0.055 a KL of 0.01
# is a mean change of about 0.008 in one action, and every episode ended early (~55 steps), where
# 12 short clips concatenated to 300 steps jump from one clip's last pose to the next's first. Here
# desired_kl 0.05 and 120-step episodes (mostly one clip); they too ended at ~55 steps.
env:
  n_envs: 128
  nthread: 2
  bank_size: 512
  fallen_init_prob: 0.05
  getup_grace_steps: 150
  rewards: {w_upright: 0.3, track_when_down: false}
  clips: [Atk_SlashRight, Atk_SlashLeft, Atk_SlashDown, Atk_SlashUp, Taunt_Roar, Taunt_PoundChest,
          Taunt_ShieldKnock, Fall_Backward, Fall_Left, Fall_Right, Idle_Ready, Idle_Battle]
  episode:
    length: 120
    mplus_prob: 0.0
    mask_presets: [full]
    joint_mask_prob: 0.0
network: {log_std: -2.9}
ppo: {steps_per_env: 32, epochs: 5, minibatch: 4096, lr: 0.00005, desired_kl: 0.05, lr_min: 0.000001, lr_max: 0.0003}
run: {name: stage1_clip_teacher_kl, max_wall_s: 2400, save_every: 10, eval_every: 10, eval_clips: 12, eval_steps: 150,
      snapshot_every: 25, torch_threads: 2, init_from: runs/stage1_clip_teacher/snapshots/policy_000675.pt}
