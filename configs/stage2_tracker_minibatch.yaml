# Curriculum step 92, session 34: step 89's end (runs/stage2_tracker_long copied, wall 7,400 s) to 8,800 s,
# as step 91 (configs/stage2_tracker_long2.yaml) but each of PPO's five epochs in four 1,024-sample
# minibatches instead of one of 4,096: 20 gradient steps an iteration for the same compute. Step 90 (two
# epochs instead of five: 1.65x the samples an hour) trailed step 89 at equal wall (333.8 mm / 0.172
# against 324.5 / 0.207 at 6,250 s), so here the samples stay and the steps grow.
extends: stage2_tracker_long.yaml
ppo: {minibatch: 1024}
run: {name: stage2_tracker_minibatch, max_wall_s: 8800}
