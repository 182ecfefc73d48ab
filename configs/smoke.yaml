# A tiny run for the tests: one short clip, few envs, small networks; finishes in well under a minute.
env:
  n_envs: 32
  nthread: 1
  clips: [Idle_Ready]
  bank_size: 8
  fallen_init_prob: 0.0
  episode: {length: 90, mask_presets: [full], joint_mask_prob: 0.0, mplus_prob: 0.0}
network: {encoder: [64], actor: [128, 64], critic: [128, 64], bf16: false}
ppo: {steps_per_env: 32, epochs: 4, minibatch: 512, lr: 0.001}
run: {name: smoke, max_samples: 40960, save_every: 5, eval_every: 10, eval_clips: 1, eval_steps: 60, torch_threads: 1, tensorboard: false}
