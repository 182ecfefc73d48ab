# Curriculum step 72, session 30: step 70's rise teacher continued on the whole of Fall_Backward: starts
# at any frame up to 95 (the hop, the drop, lying and the way up; DeepMimic's reference state
# initialisation), lifted onto the floor. Step 47 trained the fall clips so from an older clip teacher
# and did not move, but its starts on the ground were thrown up (sim/floor.py); a drop that outruns
# free fall is followed only within the check's 1 m, and a closed-loop teacher of it is what a student
# can be taught (the sampling search's open-loop drop holds under no noise).
extends: stage1_fall_rise_teacher.yaml
env:
  episode: {any_start_min_frames: 86, any_start_from: 0}
# runs/s70_250.pt: step 70's snapshot 250 (from Fall_Backward@75: 0 failed frames, 0-1 under N(0, 0.02)).
run: {name: stage1_fall_teacher_whole, max_wall_s: 1200, init_from: runs/s70_250.pt}
