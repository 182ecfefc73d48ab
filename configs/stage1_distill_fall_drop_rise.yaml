# Curriculum step 69, session 29: step 68's drop with step 62's rise. Step 68's student learnt the
# robust Fall_Backward teacher's drop (no failed frame in 37-55 in 4 of 10 snapshots) but not a rise,
# which the teacher does not hold under noise either. Here the trajectory teacher covers only the
# clip's first 70 frames (the hop, the drop and the landing: checkpoints/trajectory_fall_backward_drop.npz,
# the first 70 rows of checkpoints/trajectory_fall_backward.npz), and the rest is step 62's
# (configs/stage1_distill_down_gap.yaml): the get-up teacher seen through the root view with the
# absolute mapping while down under a directive that is up, which rose under a full Idle_Ready in
# 2-11 of 16 (step 62's snapshots). Fall_Backward drawn 6x as often as in step 54, 64 updates an
# iteration, a snapshot every 10 iterations.
extends: stage1_distill_down_gap.yaml
env:
  clip_weight_scale: {Atk_SlashRight: 20, Atk_SlashLeft: 20, Atk_SlashDown: 20, Atk_SlashUp: 20, Standoff_Swing: 4,
                      Taunt_Roar: 20, Taunt_PoundChest: 20, Taunt_ShieldKnock: 20, Fall_Backward: 6, Fall_Left: 2,
                      Fall_Right: 2}
distill:
  trajectory_teachers: [checkpoints/trajectory_fall_backward_drop.npz]
  updates: 64
run: {name: stage1_distill_fall_drop_rise, init_from: checkpoints/trajectory_base.pt, snapshot_every: 10}
