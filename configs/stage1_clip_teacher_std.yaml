# Curriculum step 25, session 17: step 24b (configs/stage1_clip_teacher_kl.yaml) went on from its
# snapshot 600 with a larger exploration noise, the one lever changed. Under the residual action
# mapping (0.5 rad per unit action) the fixed std exp(-2.9) = 0.055 is 0.027 rad per joint, a sixth
# of ASE's at the same std (its absolute mapping scales ~pi per unit); and PPO's KL bound allows a
# mean change proportional to the std. exp(-2.0) = 0.135 is 0.068 rad. Evaluation uses the mean.
# Why 24b's episodes ended at ~55 steps (session 17, `python bench/episode_ends.py --config
# configs/stage1_clip_teacher_kl.yaml --checkpoint runs/stage1_clip_teacher_kl/snapshots/policy_000600.pt`:
# 128 humanoids, 200 steps): 408 of 431 by the 0.5 m drift rule, none by the fall rule, 61 within 5
# steps of a jump between clips; the fall clips drifted first (median 10-41 steps: the policy stays
# up while the clip falls), then the taunts (31-49), the slashes near their ends (42-68).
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
network: {log_std: -2.0}
ppo: {steps_per_env: 32, epochs: 5, minibatch: 4096, lr: 0.00005, desired_kl: 0.05, lr_min: 0.000001, lr_max: 0.0003}
run: {name: stage1_clip_teacher_std, max_wall_s: 2400, save_every: 10, eval_every: 10, eval_clips: 12, eval_steps: 150,
      snapshot_every: 25, torch_threads: 2, init_from: runs/stage1_clip_teacher_kl/snapshots/policy_000600.pt}
