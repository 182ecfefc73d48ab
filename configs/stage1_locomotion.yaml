# Curriculum step 2 (warm start from the all-clip run's weights, runs/stage1 at 3.9M samples):
# after 30 minutes on all 87 clips the policy balanced but neither walked under a joystick
# directive nor tracked a walk. With the time left in the session, this run narrows the data to
# locomotion, idles and the few actions the FSM tasks use, and weights the joystick mask.
env:
  n_envs: 128
  nthread: 2
  bank_size: 512
  fallen_init_prob: 0.05
  clips: [WalkForward01, WalkForward02, WalkBackward01, WalkBackward02, WalkLeft01, WalkLeft02, WalkRight01, WalkRight02,
          RunForward, RunBackward, RunLeft, RunRight, TurnLeft90, TurnLeft180, TurnRight90, TurnRight180,
          Idle_Ready, Idle_Alert, Idle_Battle, "Idle_Ready(0)", "Idle_Alert(0)", "Idle_Battle(0)", Standoff_Circle,
          Standoff_Swing, Atk_SlashRight, Atk_SlashDown, Taunt_Roar, Taunt_PoundChest, Shield_BlockCrouch]
  episode:
    mplus_prob: 0.3
    mask_presets: [full, full, root, root, root, root, proprio, proprio_fk, keypoints]
ppo: {steps_per_env: 32, epochs: 5, minibatch: 4096, lr: 0.0002}
run: {name: stage1_locomotion, max_wall_s: 5000, save_every: 10, eval_every: 10, eval_clips: 16, eval_steps: 150,
      torch_threads: 2, init_from: runs/stage1/policy.pt}
