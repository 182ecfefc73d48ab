# The long run: all 87 clips, the paper's episodes (section 4.1) and masks, residual PD targets
# (picked by the pilots, results/training/pilot_*.csv), tracking reward only (style: see the model card).
# The mask list weights the joystick ('root') and full-pose cases that planning and the demos use most.
env:
  n_envs: 128
  nthread: 2
  bank_size: 512
  episode:
    mask_presets: [full, full, root, root, root, proprio, keypoints, sparse_keypoints, proprio_fk, root_local_key, root_upper]
ppo: {steps_per_env: 32, epochs: 5, minibatch: 4096, lr: 0.0002}
run: {name: stage1, max_wall_s: 7200, save_every: 10, eval_every: 10, eval_clips: 16, eval_steps: 150, torch_threads: 2}
