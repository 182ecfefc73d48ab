# Curriculum step 31, session 19: a teacher for the stay-up check's episodes. The shipped checkpoint
# stays up in 17 of 20 20-s episodes (target 19); over 60 (`python bench/stay_up.py --seeds 0,1,2`)
# 52, and 7 of its 8 falls came after a new heading 1.75-2.55 rad off the last one. PPO from the
# shipped checkpoint on joystick episodes under the root-only mask alone (the check's directives),
# commands every 1.5-2.5 s, mostly forward; a few fallen starts keep the get-up in use. Meant to
# label those episodes alone (distill.label_teachers "joystick:root") in a DAgger run whose other
# teacher is the shipped checkpoint. Stopped at 1.27M samples (16 minutes): its snapshots 100, 200, 250, 300 stayed
# up in 52-55 of 60 episodes on seeds 10-12 against the shipped checkpoint's 55, with the adaptive
# learning rate at 8.9e-6-1.3e-5 (approx_kl median 0.015, 5-95% 0.012-0.023, against the 0.01 asked);
# the DAgger step was not run.
# runs/checkpoint_cc83ab4.pt: the checkpoint shipped in sessions 12-21 (`git show
# cc83ab4:checkpoints/mhc_policy.pt > runs/checkpoint_cc83ab4.pt`).
env:
  n_envs: 128
  nthread: 2
  bank_size: 512
  fallen_init_prob: 0.1
  rising_start_prob: 0.0  # rising starts are frames of the fall clips, not among these
  getup_grace_steps: 150
  rewards: {w_upright: 0.3, track_when_down: false}
  max_path_error: 1.0
  clips: [WalkForward01, WalkForward02, WalkBackward01, WalkLeft01, WalkRight01, RunForward, TurnLeft90, TurnLeft180,
          TurnRight90, TurnRight180, Idle_Ready, Idle_Alert, Idle_Battle]
  episode:
    mplus_prob: 0.0
    mask_presets: [root]
    joint_mask_prob: 0.0
    joystick: {prob: 1.0, masks: [root], command_seconds: [1.5, 2.5], stand_prob: 0.1,
               direction_probs: [0.7, 0.1, 0.1, 0.1], crouch_prob: 0.15}
network: {log_std: -2.9}
ppo: {steps_per_env: 32, epochs: 5, minibatch: 4096, lr: 0.00002, desired_kl: 0.01, lr_min: 0.000001, lr_max: 0.0001}
run: {name: stage1_stayup, max_wall_s: 3000, save_every: 10, eval_every: 1000000, eval_clips: 4, eval_steps: 60,
      snapshot_every: 25, torch_threads: 2, init_from: runs/checkpoint_cc83ab4.pt}
