# Curriculum step 57, session 26: step 54 (configs/stage1_distill_roar_slashleft.yaml) continued from
# its shipped snapshot 150 (runs/checkpoint_c5f9913.pt: `git show c5f9913:checkpoints/mhc_policy.pt`),
# one change: the get-up teacher sees the directives of the states down through their root channels
# alone (distill.down_view). From a fallen pose under a pose-bearing directive the shipped checkpoint
# lies still: `python bench/getup_trials.py checkpoints/mhc_policy.pt --clip Idle_Ready --masks
# full,proprio,root --seeds 0 --n 16` gives 0, 0 and 13 of 16 up within 5 s. The get-up teacher
# driving this env, its actions read in the student's mapping, raises more seen through the root
# channels than through the full directive (`python bench/teacher_rise.py configs/stage1_distill_down_view.yaml`).
# Ran as runs/stage1_distill_rise (renamed after: session 22 has a config of that name).
extends: stage1_distill_roar_slashleft.yaml
distill: {down_view: root}
run: {name: stage1_distill_down_view, init_from: runs/checkpoint_c5f9913.pt}
