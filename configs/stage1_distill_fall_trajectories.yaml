# Curriculum step 68, session 29: DAgger from the shipped checkpoint (step 54's snapshot 150, kept as
# checkpoints/trajectory_base.pt) with step 54's teachers, plus a trajectory teacher for Fall_Backward
# (distill.trajectory_teachers): the same controller with the action offsets a sampling search found
# for each clip frame, ranked over four rollouts each with N(0, 0.02) on the action means (`python
# bench/sampling_search.py Fall_Backward --checkpoint checkpoints/trajectory_base.pt --n 128 --set
# lookahead=45 sigma=0.6 elites=8 retries=3 passes=2 replicates=4 noise=0.02`): 90 failed frames
# without noise, a median of 79 over 128 noisy rollouts, against the controller's own 101 and 112.
# Searched without noise, offsets fail only 10 frames (the rule allows 17) but 151 under that noise:
# a knife's edge a student cannot follow. Fall_Left's robust search (110 failed, noisy median 133)
# gained nothing over the controller (128, 132), so it has none here. Step 68 ran before fallen
# starts were kept from trajectory teachers (Teachers.route's pool_start): its Fall_Backward
# episodes begun from the fallen pool and not made to stand still (0.3 x 0.3 = 9% of them by
# fallen_init_prob and fallen_stand_prob, not counted) were labelled by the offsets too. Fall_Backward is drawn 6x as
# often as in step 54 (2x there); 64 updates an iteration (step 66: as good as 32 or better per second);
# a snapshot every 10 iterations, as the host took a third of the CPU that day (~180 samples/s).
extends: stage1_distill_roar_slashleft.yaml
env:
  clip_weight_scale: {Atk_SlashRight: 20, Atk_SlashLeft: 20, Atk_SlashDown: 20, Atk_SlashUp: 20, Standoff_Swing: 4,
                      Taunt_Roar: 20, Taunt_PoundChest: 20, Taunt_ShieldKnock: 20, Fall_Backward: 6, Fall_Left: 2,
                      Fall_Right: 2}
distill:
  trajectory_teachers: [checkpoints/trajectory_fall_backward.npz]
  updates: 64
run: {name: stage1_distill_fall_trajectories, init_from: checkpoints/trajectory_base.pt, snapshot_every: 10}
