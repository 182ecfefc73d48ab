# Curriculum step 77, session 31: step 76 continued from its snapshot 155 (runs/s76_155.pt, not
# committed: the first to pass all 7 clips of the clip check, Fall_Left with 0 failed frames, but
# walking 2.51 m in issue 4's 5 s test where the shipped checkpoint walks 2.74, and FSM A1 18 of 20
# against 20) at a third of its learning rate, a snapshot every iteration: of step 76's 44 snapshots
# checked (every 5th) Fall_Left passed in 6, Atk_SlashDown in 15, Taunt_Roar in 25, all 7 in one.
extends: stage1_distill_two_falls.yaml
distill: {lr: 0.00003}
run: {name: stage1_distill_two_falls_polish, init_from: runs/s76_155.pt, seed: 3, snapshot_every: 1, max_wall_s: 1200}
