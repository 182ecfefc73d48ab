# A tiny run for the tests: one short clip, few envs, small networks; finishes in well under a minute.
env:
  n_envs: 16
  clips: [Idle_Ready]
  bank_size: 8
  fallen_init_prob: 0.0
  episode: {length: 60, mask_presets: [full], joint_mask_prob: 0.0, mplus_prob: 0.0}
network: {encoder: [64], actor: [64, 64], critic: [64, 64]}
ppo: {steps_per_env: 16, epochs: 2, minibatch: 256}
run: {name: smoke, max_samples: 5120, save_every: 5, eval_every: 5, eval_clips: 1, eval_steps: 30, torch_threads: 1, tensorboard: false}
