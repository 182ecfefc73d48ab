# Curriculum step 87, session 33: step 85 (configs/stage2_tracker.yaml) from its state at wall 2,121 s
# (iteration 680), with PPO's adaptive step aiming at a KL of 0.01 a step instead of 0.05, to wall
# 3,600 s (step 86's budget). Step 85 clipped 0.40-0.49 of its samples' ratios at every update (the
# trust region saturated at lr 1.3e-4-2e-4, approx_kl 0.05-0.07): its updates may be mostly noise on
# 87 clips, where the one-clip teachers trained with 0.05 had one motion's gradients.
extends: stage2_tracker.yaml
ppo: {desired_kl: 0.01}
run: {name: stage2_tracker_kl, max_wall_s: 3600}
