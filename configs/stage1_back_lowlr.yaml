# Curriculum step 11 (warm start from step 6 at 11.8M samples, step6.pt below). Steps 8b-10
# learnt to back up under an upper body but each lost some of A1 (17, 17, 15, 18, 16 of 20 against
# step 6's 19). Here: step 6's episode mix with backward commands at 0.3 of joystick episodes (step 6:
# 0.14) and a crouch at 0.25 (step 6: 0.15), Standoff_Swing (A2's swing) as often as the slashes.
# The KL target is halved, but it changes nothing: PPO's approx_kl (median 0.027 over step 6, 0.030
# over step 10) keeps the adaptive step at lr_min, 1e-5, in every step since step 6. What keeps the
# weights near step 6's is interpolating its weights with these snapshots' (mhc blend): the shipped
# checkpoint is 0.5 x step 6 + 0.5 x snapshot 1350. step6.pt: step 6 at 11.8M, the checkpoint shipped
# before it (`git show efd500a:checkpoints/mhc_policy.pt > step6.pt`, or runs/stage1_command/policy.pt).
env:
  n_envs: 128
  nthread: 2
  bank_size: 512
  fallen_init_prob: 0.05
  max_path_error: 1.0
  clips: [WalkForward01, WalkForward02, WalkBackward01, WalkBackward02, WalkLeft01, WalkLeft02, WalkRight01, WalkRight02,
          RunForward, RunBackward, RunLeft, RunRight, TurnLeft90, TurnLeft180, TurnRight90, TurnRight180,
          Idle_Ready, Idle_Alert, Idle_Battle, "Idle_Ready(0)", "Idle_Alert(0)", "Idle_Battle(0)", Standoff_Circle,
          Standoff_Swing, Atk_SlashRight, Atk_SlashLeft, Atk_SlashDown, Atk_SlashUp, Taunt_Roar, Taunt_PoundChest,
          Taunt_ShieldKnock, Shield_BlockCrouch, Sword_ParryCrouch, Fall_Backward, Fall_Left, Fall_Right]
  clip_weight_scale: {Atk_SlashRight: 2, Atk_SlashLeft: 2, Atk_SlashDown: 2, Atk_SlashUp: 2, Standoff_Swing: 2,
                      Taunt_Roar: 2, Taunt_PoundChest: 2, Taunt_ShieldKnock: 2, Fall_Backward: 2, Fall_Left: 2,
                      Fall_Right: 2}
  episode:
    mplus_prob: 0.3
    mask_presets: [full, full, full, root, root, joystick_upper, joystick_upper, proprio, proprio_fk, keypoints]
    joystick: {prob: 0.45, direction_probs: [0.5, 0.3, 0.1, 0.1], crouch_prob: 0.25}
network: {log_std: -2.9}
ppo: {steps_per_env: 32, epochs: 5, minibatch: 1024, lr: 0.0001, desired_kl: 0.005, lr_max: 0.0002}
run: {name: stage1_back_lowlr, max_wall_s: 6600, save_every: 10, eval_every: 10, eval_clips: 16, eval_steps: 150,
      snapshot_every: 50, torch_threads: 2, init_from: step6.pt}
